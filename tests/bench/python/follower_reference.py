#!/usr/bin/env python3
"""PyTorch peer of tests/bench/follower_bench.cpp: the same EnvDrop follower (BiLSTM encoder with
max-pooled init and c0 [bwd; fwd], SoftDotAttention, panorama attention, LSTMCell fed
[action embedding; attended feature] with h~ as the recurrent hidden, instruction attention,
candidate logits, critic), the same sizes and batch, EnvDrop's batched rollout loop (every item in
the batch each step, ended items masked), and per-step numpy feature gathering as EnvDrop's
_candidate_variable does. Episode lengths and candidate counts follow the C++ bench's measured
rollout shape (--steps, --candidates). The sizes default to follower_bench's; the paper's (as
paper_size_bench) are --visual 2048 --hidden 512 --embedding 256 --batch 64 --viewpoints 280.
Prints the peak resident memory of the process after each rate.

Usage: OMP_NUM_THREADS=1 python3 tests/bench/python/follower_reference.py [--steps 5.3 --candidates 4.1]
       [--visual 256 --hidden 256 --embedding 128 --batch 16 --threads 1 --only teacher,mix,inference]
"""
import argparse
import math
import resource
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F


class SoftDotAttention(nn.Module):
    def __init__(self, q, c):
        super().__init__()
        self.linear_in = nn.Linear(q, c, bias=False)
        self.linear_out = nn.Linear(q + c, q, bias=False)

    def forward(self, h, context, mask=None, tilde=True):
        attn = torch.bmm(context, self.linear_in(h).unsqueeze(2)).squeeze(2)
        if mask is not None:
            attn = attn.masked_fill(mask, -float("inf"))
        alpha = F.softmax(attn, 1)
        m = torch.bmm(alpha.unsqueeze(1), context).squeeze(1)
        return torch.tanh(self.linear_out(torch.cat((m, h), 1))) if tilde else m


class Encoder(nn.Module):
    def __init__(self, vocab, emb, hidden, p):
        super().__init__()
        self.embedding = nn.Embedding(vocab, emb, padding_idx=0)
        self.drop = nn.Dropout(p)
        self.lstm = nn.LSTM(emb, hidden // 2, batch_first=True, bidirectional=True)
        self.encoder2decoder = nn.Linear(hidden, hidden)

    def forward(self, tokens, lengths):
        e = self.drop(self.embedding(tokens))
        packed = nn.utils.rnn.pack_padded_sequence(e, lengths, batch_first=True, enforce_sorted=False)
        out, (h, c) = self.lstm(packed)
        ctx, _ = nn.utils.rnn.pad_packed_sequence(out, batch_first=True, total_length=tokens.size(1))
        c0 = torch.cat((c[1], c[0]), 1)
        h0 = torch.tanh(self.encoder2decoder(ctx.max(1)[0]))
        return self.drop(ctx), h0, c0


class Decoder(nn.Module):
    def __init__(self, hidden, aemb, feat, angle, p, featdrop):
        super().__init__()
        self.visual = feat - angle
        self.embedding = nn.Sequential(nn.Linear(angle, aemb), nn.Tanh())
        self.drop = nn.Dropout(p)
        self.drop_env = nn.Dropout(featdrop)
        self.lstm = nn.LSTMCell(aemb + feat, hidden)
        self.feat_att = SoftDotAttention(hidden, feat)
        self.lang_att = SoftDotAttention(hidden, hidden)
        self.candidate_query = nn.Linear(hidden, feat, bias=False)

    def fdrop(self, x):
        if not self.training:  # dropout is the identity: no copy (as the C++ decoder)
            return x
        return torch.cat((self.drop_env(x[..., :self.visual]), x[..., self.visual:]), -1)

    def forward(self, action, pano, cand, h_t, c_t, ctx, mask):
        e = self.drop(self.embedding(action))
        x = self.feat_att(self.drop(h_t), self.fdrop(pano), tilde=False)
        h1, c1 = self.lstm(torch.cat((e, x), 1), (h_t, c_t))
        h_tilde = self.lang_att(self.drop(h1), ctx, mask)
        q = self.candidate_query(self.drop(h_tilde))
        return h1, c1, h_tilde, torch.bmm(self.fdrop(cand), q.unsqueeze(2)).squeeze(2)


class Env:
    """Episodes of given lengths over a random feature store, gathered per step with numpy."""

    def __init__(self, rng, viewpoints, feat, angle, steps, candidates, vocab):
        self.feat, self.angle = feat, angle
        self.store = rng.random((viewpoints, 36, feat - angle), dtype=np.float32)
        self.rng, self.steps, self.candidates, self.vocab = rng, steps, candidates, vocab
        self.viewpoints = viewpoints

    def batch(self, b):
        lengths = np.clip(self.rng.poisson(self.steps - 1, b) + 1, 1, 35)
        cands = [[int(np.clip(self.rng.poisson(self.candidates - 1) + 1, 1, 12)) for _ in range(35)] for _ in range(b)]
        vps = self.rng.integers(0, self.viewpoints, (b, 36))
        toks = np.zeros((b, 40), np.int64)
        tl = self.rng.integers(20, 40, b)
        for i in range(b):
            toks[i, :tl[i]] = self.rng.integers(3, self.vocab, tl[i])
        return lengths, cands, vps, torch.from_numpy(toks), torch.from_numpy(tl)

    def observe(self, t, vps, cands, ended):
        b = len(cands)
        angle = np.zeros((b, self.angle), np.float32)
        pano = np.zeros((b, 36, self.feat), np.float32)
        width = max(cands[i][t] for i in range(b)) + 1
        cand = np.zeros((b, width, self.feat), np.float32)
        for i in range(b):
            v = self.store[vps[i, t]]
            pano[i, :, :self.feat - self.angle] = v
            hd = np.arange(36) % 12 * math.pi / 6
            el = (np.arange(36) // 12 - 1) * math.pi / 6
            pano[i, :, self.feat - self.angle:] = np.tile(np.stack([np.sin(hd), np.cos(hd), np.sin(el), np.cos(el)], 1), self.angle // 4)
            for k in range(cands[i][t]):
                cand[i, k, :self.feat - self.angle] = v[(k * 5) % 36]
                cand[i, k, self.feat - self.angle:] = np.tile([math.sin(k), math.cos(k), 0.0, 1.0], self.angle // 4)
        mask = np.ones((b, width), bool)
        for i in range(b):
            mask[i, :cands[i][t] + 1] = False
        return (torch.from_numpy(angle), torch.from_numpy(pano), torch.from_numpy(cand), torch.from_numpy(mask))


def rollout(enc, dec, critic, env, batch, feedback, train):
    lengths, cands, vps, toks, tl = batch
    b = len(lengths)
    ctx, h_t, c_t = enc(toks, tl)
    lang_mask = toks[:, :ctx.size(1)] == 0
    ended = np.zeros(b, bool)
    ml, logps, ents, values, rewards, masks = 0.0, [], [], [], [], []
    for t in range(35):
        if ended.all():
            break
        angle, pano, cand, cmask = env.observe(t, vps, cands, ended)
        h1, c_t, h_t, logit = dec(angle, pano, cand, h_t, c_t, ctx, lang_mask)
        logit = logit.masked_fill(cmask, -float("inf"))
        target = torch.tensor([cands[i][t] if t + 1 >= lengths[i] else 0 for i in range(b)])
        target[torch.from_numpy(ended)] = -100
        if feedback == "teacher":
            ml = ml + F.cross_entropy(logit, target, ignore_index=-100, reduction="sum")
            a = target
        elif feedback == "sample":
            probs = F.softmax(logit, 1)
            dist = torch.distributions.Categorical(probs)
            a = dist.sample()
            logps.append(dist.log_prob(a))
            ents.append(dist.entropy())
            values.append(critic(h1).squeeze(1))
            rewards.append(np.where(ended, 0.0, 1.0))
            masks.append(1.0 - ended)
        else:
            a = logit.argmax(1)
        for i in range(b):
            if not ended[i] and t + 1 >= lengths[i]:
                ended[i] = True
    if feedback == "teacher":
        return ml / b
    if feedback == "sample":
        r = np.zeros(b, np.float32)
        loss, total = 0.0, 0.0
        for t in range(len(rewards) - 1, -1, -1):
            r = r * 0.9 + rewards[t]
            m = torch.from_numpy(masks[t]).float()
            rt = torch.from_numpy(r).float()
            adv = (rt - values[t]).detach()
            loss = loss + (-logps[t] * adv * m).sum() + 0.5 * (((rt - values[t]) ** 2) * m).sum() - 0.01 * (ents[t] * m).sum()
            total += masks[t].sum()
        return loss / max(total, 1)
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=float, default=5.3)
    ap.add_argument("--candidates", type=float, default=4.0)
    ap.add_argument("--vocab", type=int, default=150)
    ap.add_argument("--seconds", type=float, default=5.0)
    add_size_arguments(ap)
    ap.add_argument("--only", default="teacher,mix,inference", help="which of the three rates to measure")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(1)
    rng = np.random.default_rng(1)
    hidden, emb, aemb, angle, visual, batch = args.hidden, args.embedding, 64, 128, args.visual, args.batch
    feat = visual + angle
    enc = Encoder(args.vocab, emb, hidden, 0.5)
    dec = Decoder(hidden, aemb, feat, angle, 0.5, 0.4)
    critic = nn.Sequential(nn.Linear(hidden, hidden), nn.ReLU(), nn.Dropout(0.5), nn.Linear(hidden, 1))
    params = list(enc.parameters()) + list(dec.parameters()) + list(critic.parameters())
    opt = torch.optim.Adam(params, lr=1e-4)
    env = Env(rng, args.viewpoints, feat, angle, args.steps, args.candidates, args.vocab)

    def train_step(mix):
        for m in (enc, dec, critic):
            m.train()
        loss = rollout(enc, dec, critic, env, env.batch(batch), "teacher", True)
        if mix:
            loss = 0.2 * loss + rollout(enc, dec, critic, env, env.batch(batch), "sample", True)
        opt.zero_grad()
        loss.backward()
        for m in (enc, dec, critic):
            nn.utils.clip_grad_norm_(m.parameters(), 40.0)
        opt.step()

    def infer():
        for m in (enc, dec, critic):
            m.eval()
        with torch.no_grad():
            rollout(enc, dec, critic, env, env.batch(64), "argmax", False)

    def rate(fn):
        fn()
        n, start = 0, time.process_time()
        while time.process_time() - start < args.seconds:
            fn()
            n += 1
        return n / (time.process_time() - start)

    print(f"pytorch {torch.__version__}, {args.threads} thread(s), batch {batch}, hidden {hidden}, word embedding {emb}, "
          f"features {feat}, {args.steps} steps/episode, {args.candidates} candidates/step, "
          f"{sum(p.numel() for p in params)} parameters")
    only = args.only.split(",")
    if "teacher" in only:
        print(f"train teacher: {rate(lambda: train_step(False)):.3g} it/s, {peak_rss()}")
    if "mix" in only:
        print(f"train mix:     {rate(lambda: train_step(True)):.3g} it/s, {peak_rss()}")
    if "inference" in only:
        print(f"inference:     {64 * rate(infer):.4g} episodes/s, {peak_rss()}")


def add_size_arguments(ap):
    """The model sizes and the feature store shared by the follower's and the active agent's peers."""
    ap.add_argument("--visual", type=int, default=256, help="visual feature columns (before the 128 angle ones)")
    ap.add_argument("--hidden", type=int, default=256)
    ap.add_argument("--embedding", type=int, default=128, help="word embedding")
    ap.add_argument("--batch", type=int, default=16, help="training batch (inference runs 64 episodes)")
    ap.add_argument("--viewpoints", type=int, default=400, help="panoramas in the in-memory feature store")
    ap.add_argument("--threads", type=int, default=1)


def peak_rss():
    """The process's peak resident memory so far (ru_maxrss, KiB on Linux)."""
    return f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB"


if __name__ == "__main__":
    main()
