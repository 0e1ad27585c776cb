#!/usr/bin/env python3
"""PyTorch peer of tests/bench/speaker_bench.cpp: the same EnvDrop speaker as policy::Speaker (a
BiLSTM over the feature rows of the actions taken, soft-dot attention with each of its outputs over
that step's 36-view panorama, a BiLSTM over the attended views; a decoder of word embedding, LSTM,
soft-dot attention over the encoded route and projection onto the vocabulary), the same sizes,
dropouts and batch, and the same training step (teacher-forced cross-entropy, ignore_index 0, mean
over the tokens; Adam at 1e-3, gradient norm clipped at 40) and greedy generation (<UNK>, <PAD> and
<BOS> banned, until every route said <EOS> or the word limit; <EOS> is pushed out of reach as in the
C++ bench, so that every batch runs --words decoder steps).

Inputs have the C++ bench's shapes: 449 feature columns (321 visual + 128 angle), routes of 5-7
steps (--length-weights, the C++ bench's measured mix), instructions of 24-32 random words plus
<BOS> and <EOS> over 919 tokens. Every training batch is gathered with numpy from a store of random
panoramas (the panorama and the taken candidate's row per step, angle features of the heading), as
EnvDrop's speaker reads its environment's features; the C++ side also sweeps each viewpoint's
candidates (its BM_SpeakerObserveRoutes measures that part alone). The sizes default to
speaker_bench's; the paper's (as paper_size_bench) are --visual 2048 --hidden 512 --embedding 256
--batch 64 --viewpoints 280. Prints the peak resident memory of the process after each rate.

Usage: OMP_NUM_THREADS=1 /usr/bin/python3 tests/bench/python/speaker_reference.py [--seconds 5]
       [--only train,network,generate] [--visual 321 --hidden 256 --embedding 128 --batch 16 --threads 1]
"""
import argparse
import math
import resource
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

PAD, UNK, EOS = 0, 1, 2


class SoftDotAttention(nn.Module):
    def __init__(self, q, c):
        super().__init__()
        self.linear_in = nn.Linear(q, c, bias=False)
        self.linear_out = nn.Linear(q + c, q, bias=False)

    def forward(self, h, context):
        attn = torch.bmm(context, self.linear_in(h).unsqueeze(2)).squeeze(2)
        alpha = F.softmax(attn, 1)
        m = torch.bmm(alpha.unsqueeze(1), context).squeeze(1)
        return torch.tanh(self.linear_out(torch.cat((m, h), 1)))


class Speaker(nn.Module):
    def __init__(self, vocab, feat, angle, emb, hidden, p, featdrop):
        super().__init__()
        self.visual, self.featdrop = feat - angle, featdrop
        lstm = lambda i, o, bi: nn.LSTM(i, o, batch_first=True, bidirectional=bi)
        self.action_lstm = lstm(feat, hidden // 2, True)
        self.view_att = SoftDotAttention(hidden, feat)
        self.view_lstm = lstm(hidden, hidden // 2, True)
        self.embedding = nn.Embedding(vocab, emb, padding_idx=0)
        self.decoder_lstm = lstm(emb, hidden, False)
        self.route_att = SoftDotAttention(hidden, hidden)
        self.projection = nn.Linear(hidden, vocab)
        self.drop = nn.Dropout(p)

    def fdrop(self, x):
        if not self.training or self.featdrop <= 0:
            return x
        return torch.cat((F.dropout(x[..., :self.visual], self.featdrop, True), x[..., self.visual:]), -1)

    @staticmethod
    def bilstm(lstm, x, lengths):
        packed = nn.utils.rnn.pack_padded_sequence(x, lengths, batch_first=True, enforce_sorted=False)
        out, _ = lstm(packed)
        return nn.utils.rnn.pad_packed_sequence(out, batch_first=True, total_length=x.size(1))[0]

    def encode(self, actions, panoramas, lengths):
        b, s, f = actions.shape
        ctx1 = self.drop(self.bilstm(self.action_lstm, self.fdrop(actions), lengths))
        h = ctx1.size(2)
        views = self.view_att(ctx1.reshape(b * s, h), self.fdrop(panoramas).reshape(b * s, 36, f))
        ctx = self.drop(self.bilstm(self.view_lstm, self.drop(views.reshape(b, s, h)), lengths))
        return ctx, torch.arange(s).unsqueeze(0) >= lengths.unsqueeze(1)

    def decode(self, ctx, mask, tokens, state=None):
        h, state = self.decoder_lstm(self.drop(self.embedding(tokens)), state)
        query = self.drop(h)
        scores = torch.bmm(self.route_att.linear_in(query), ctx.transpose(1, 2))
        scores = scores.masked_fill(mask.unsqueeze(1), -float("inf"))
        attended = torch.bmm(F.softmax(scores, 2), ctx)
        tilde = torch.tanh(self.route_att.linear_out(torch.cat((attended, query), 2)))
        return self.projection(self.drop(tilde)), state


def angle_feature(heading, elevation, size):
    return np.tile(np.array([math.sin(heading), math.cos(heading), math.sin(elevation), math.cos(elevation)],
                            np.float32), size // 4)


class Routes:
    """Routes over a store of random panoramas, gathered into padded batches with numpy."""

    def __init__(self, rng, stored, visual, angle, lengths, weights, vocab):
        self.store = rng.random((stored, 36, visual), dtype=np.float32)
        self.visual, self.angle, self.feat = visual, angle, visual + angle
        self.rng, self.lengths, self.weights, self.vocab = rng, lengths, weights, vocab
        # The panorama's angle features for each of the 12 agent headings (EnvDrop precomputes these).
        self.view_angles = np.zeros((12, 36, angle), np.float32)
        for base in range(12):
            for v in range(36):
                self.view_angles[base, v] = angle_feature((v % 12 - base) * math.pi / 6, (v // 12 - 1) * math.pi / 6,
                                                          angle)

    def batch(self, b):
        lengths = self.rng.choice(self.lengths, b, p=self.weights)
        s = int(lengths.max())
        actions = np.zeros((b, s, self.feat), np.float32)
        panoramas = np.zeros((b, s, 36, self.feat), np.float32)
        for i in range(b):
            heading = int(self.rng.integers(12))
            for t in range(lengths[i]):
                v = self.store[self.rng.integers(len(self.store))]
                panoramas[i, t, :, :self.visual] = v
                panoramas[i, t, :, self.visual:] = self.view_angles[heading]
                if t + 1 < lengths[i]:
                    point = int(self.rng.integers(36))
                    actions[i, t, :self.visual] = v[point]
                    actions[i, t, self.visual:] = angle_feature((point % 12 - heading) * math.pi / 6,
                                                                (point // 12 - 1) * math.pi / 6, self.angle)
                    heading = point % 12
        words = self.rng.integers(24, 33, b)
        tokens = np.zeros((b, int(words.max()) + 2), np.int64)
        for i in range(b):
            tokens[i, 0] = self.vocab - 1  # <BOS>
            tokens[i, 1:words[i] + 1] = self.rng.integers(3, self.vocab - 1, words[i])
            tokens[i, words[i] + 1] = EOS
        return (torch.from_numpy(actions), torch.from_numpy(panoramas), torch.from_numpy(lengths.astype(np.int64)),
                torch.from_numpy(tokens))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--length-weights", default="246,213,141",
                    help="relative frequencies of routes of 5, 6, 7 steps (the C++ bench's training routes)")
    ap.add_argument("--vocab", type=int, default=919)
    ap.add_argument("--words", type=int, default=30, help="words per greedy instruction at most")
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--only", default="train,network,generate", help="which of the three rates to measure")
    ap.add_argument("--visual", type=int, default=321, help="visual feature columns (before the 128 angle ones)")
    ap.add_argument("--hidden", type=int, default=256)
    ap.add_argument("--embedding", type=int, default=128, help="word embedding")
    ap.add_argument("--batch", type=int, default=16, help="training batch (generation runs 64 routes)")
    ap.add_argument("--viewpoints", type=int, default=400, help="panoramas in the in-memory feature store")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(1)
    rng = np.random.default_rng(1)
    hidden, emb, angle, visual, batch, generate_batch = args.hidden, args.embedding, 128, args.visual, args.batch, 64
    weights = np.array([float(w) for w in args.length_weights.split(",")])
    routes = Routes(rng, args.viewpoints, visual, angle, np.array([5, 6, 7]), weights / weights.sum(), args.vocab)
    model = Speaker(args.vocab, visual + angle, angle, emb, hidden, 0.5, 0.3)
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    bos = args.vocab - 1

    def train_on(tensors):
        model.train()
        actions, panoramas, lengths, tokens = tensors
        ctx, mask = model.encode(actions, panoramas, lengths)
        logits, _ = model.decode(ctx, mask, tokens[:, :-1])
        loss = F.cross_entropy(logits.reshape(-1, logits.size(2)), tokens[:, 1:].reshape(-1), ignore_index=PAD)
        opt.zero_grad()
        loss.backward()
        nn.utils.clip_grad_norm_(model.parameters(), 40.0)
        opt.step()
        return loss.item()

    only = args.only.split(",")
    # Gathered once, and only when measured (64 routes at 2,176 columns are 140 MB): the network's part alone.
    fixed_batches = [routes.batch(batch) for _ in range(8)] if "network" in only else []
    taken = [0]

    def train_network():
        taken[0] += 1
        return train_on(fixed_batches[taken[0] % len(fixed_batches)])

    fixed = routes.batch(generate_batch)[:3] if "generate" in only else None  # observed once, outside the timing
    spoken = [0, 0]

    with torch.no_grad():
        model.projection.bias[EOS] = -1e4  # an untrained argmax may say <EOS> for every route at once

    def generate():
        model.eval()
        with torch.no_grad():
            ctx, mask = model.encode(*fixed)
            b = ctx.size(0)
            state = (torch.zeros(1, b, hidden), torch.zeros(1, b, hidden))
            previous = torch.full((b, 1), bos, dtype=torch.long)
            ended = np.zeros(b, bool)
            words = np.zeros(b, np.int64)
            for _ in range(args.words):
                logits, state = model.decode(ctx, mask, previous, state)
                logits = logits.squeeze(1)
                logits[:, [UNK, PAD, bos]] = -float("inf")
                chosen = logits.argmax(1).numpy()
                words += ~ended & (chosen != EOS)
                ended |= chosen == EOS
                if ended.all():
                    break
                previous = torch.from_numpy(chosen).unsqueeze(1)
            spoken[0] += int(words.sum())
            spoken[1] += b

    def rate(fn):
        fn()
        n, start = 0, time.process_time()
        while time.process_time() - start < args.seconds:
            fn()
            n += 1
        return n / (time.process_time() - start)

    parameters = sum(p.numel() for p in model.parameters())
    mean_steps = float((np.array([5, 6, 7]) * weights).sum() / weights.sum())
    print(f"pytorch {torch.__version__}, {args.threads} thread(s), batch {batch}, hidden {hidden}, word embedding {emb}, "
          f"features {visual + angle}, vocabulary {args.vocab}, {mean_steps:.2f} steps/route, {parameters} parameters")
    if "train" in only:
        print(f"train:         {rate(lambda: train_on(routes.batch(batch))):.3g} it/s, {peak_rss()}")
    if "network" in only:
        print(f"train network: {rate(train_network):.3g} it/s (batches gathered beforehand), {peak_rss()}")
    if "generate" in only:
        generated = rate(generate)
        print(f"generate:      {generate_batch * generated:.1f} instructions/s (batch {generate_batch}, "
              f"{spoken[0] / spoken[1]:.1f} words/instruction), {peak_rss()}")


def peak_rss():
    """The process's peak resident memory so far (ru_maxrss, KiB on Linux)."""
    return f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB"


if __name__ == "__main__":
    main()
