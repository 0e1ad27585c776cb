#!/usr/bin/env python3
"""PyTorch peer of the active agent's exploration training iteration (avln train active, imitation):
the follower of follower_reference.py plus the paper's explorer as policy::ActiveAgent builds it
(where-to-explore attention and query over the candidates, LSTM^ep over [h^nv; att(Y_{s-1}); a^ep],
LSTM^kw over att(Y_s, h^ep), the step query over [h^kw; h^ep], the residual W^o h^kw on the visual
columns, the exploration critic), one teacher-forced rollout per iteration: at every navigation step
the teacher's direction is explored along the teacher's path for up to S viewpoints, its knowledge
folded into the candidate row, the navigation logits rescored, then the second where-decision (STOP).
Losses: navigation cross-entropy on the logits after exploration, where-to-explore and exploration
cross-entropy on the teacher's actions (the paper's imitation targets). The batch is processed in
lock-step as in the C++ trainer; episode lengths and candidate counts follow --steps/--candidates.
Sizes as follower_reference.py's (--visual --hidden --embedding --batch --viewpoints --threads) and
--knowledge; the paper's, as paper_size_bench: --visual 2048 --hidden 512 --embedding 256 --batch 64
--knowledge 512 --viewpoints 280.

Usage: OMP_NUM_THREADS=1 /usr/bin/python3 tests/bench/python/active_reference.py [--steps 5.8 --explore 4]
"""
import argparse
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

from follower_reference import Decoder, Encoder, Env, SoftDotAttention, add_size_arguments, peak_rss


class Explorer(nn.Module):
    def __init__(self, hidden, feat, angle, knowledge):
        super().__init__()
        self.where_attention = SoftDotAttention(hidden, feat)
        self.where_query = nn.Linear(feat + hidden, feat, bias=False)
        self.history_attention = SoftDotAttention(hidden, feat)
        self.explorer = nn.LSTMCell(hidden + 2 * feat, hidden)
        self.knowledge_attention = SoftDotAttention(hidden, feat)
        self.knowledge = nn.LSTMCell(feat, knowledge)
        self.step_query = nn.Linear(knowledge + hidden, feat, bias=False)
        self.residual = nn.Linear(knowledge, feat - angle, bias=False)
        self.critic = nn.Sequential(nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, 1))

    def where(self, h_nv, v, mask):
        summary = self.where_attention(h_nv, v, mask, tilde=False)
        q = self.where_query(torch.cat((summary, h_nv), 1))
        return torch.bmm(v, q.unsqueeze(2)).squeeze(2).masked_fill(mask, -float("inf"))

    def step(self, h_nv, history, history_mask, action, y, y_mask, state, knowledge):
        x = self.history_attention(state[0], history, history_mask, tilde=False)
        h, c = self.explorer(torch.cat((h_nv, x, action), 1), state)
        gathered = self.knowledge_attention(h, y, y_mask, tilde=False)
        k, kc = self.knowledge(gathered, knowledge)
        q = self.step_query(torch.cat((k, h), 1))
        return torch.bmm(y, q.unsqueeze(2)).squeeze(2).masked_fill(y_mask, -float("inf")), (h, c), (k, kc)


def attention_mask(cmask):
    """Attention covers the real candidates: the STOP row (the first unmasked-by-padding zero row) too is
    left out, as ActiveAgent does."""
    m = cmask.clone()
    stop = (~cmask).sum(1) - 1
    m[torch.arange(m.size(0)), stop] = True
    return m


def il_iteration(enc, dec, exp, env, batch, max_explore, knowledge_size):
    lengths, cands, vps, toks, tl = batch
    b = len(lengths)
    ctx, h_t, c_t = enc(toks, tl)
    lang_mask = toks[:, :ctx.size(1)] == 0
    ended = np.zeros(b, bool)
    loss = 0.0
    for t in range(35):
        if ended.all():
            break
        angle, pano, cand, cmask = env.observe(t, vps, cands, ended)
        h1, c_t, h_t, _ = dec(angle, pano, cand, h_t, c_t, ctx, lang_mask)
        query = dec.candidate_query(dec.drop(h_t))
        seen = dec.fdrop(cand)
        final = np.array([t + 1 >= lengths[i] for i in range(b)])
        nav_target = torch.tensor([cands[i][t] if final[i] else 0 for i in range(b)])
        nav_target[torch.from_numpy(ended)] = -100
        amask = attention_mask(cmask)
        # Round 0: where to explore; the teacher's direction (0) unless at the goal (STOP).
        where = exp.where(h_t, cand, cmask)
        loss = loss + F.cross_entropy(where, nav_target, ignore_index=-100, reduction="sum")
        exploring = np.array([not ended[i] and not final[i] for i in range(b)])
        if exploring.any():
            idx = torch.from_numpy(np.flatnonzero(exploring))
            n = len(idx)
            state = (h_t[idx], torch.zeros_like(h_t[idx]))
            know = (torch.zeros(n, knowledge_size), torch.zeros(n, knowledge_size))
            history, history_mask, action = cand[idx], amask[idx], cand[idx, 0]
            active = np.ones(n, bool)
            for s in range(1, max_explore + 1):
                # The explorer observes the viewpoint t + s of the teacher's path.
                ts = min(t + s, 34)
                _, _, y, ymask = env.observe(ts, vps[idx.numpy()], [cands[i] for i in idx.numpy()], ended[idx.numpy()])
                logits, state, know = exp.step(h_t[idx], history, history_mask, action, y, attention_mask(ymask),
                                               state, know)
                at_goal = np.array([t + s + 1 >= lengths[i] for i in idx.numpy()])
                target = torch.tensor([cands[i][ts] if g else 0 for i, g in zip(idx.numpy(), at_goal)])
                target[torch.from_numpy(~active)] = -100
                loss = loss + F.cross_entropy(logits, target, ignore_index=-100, reduction="sum")
                history, history_mask, action = y, attention_mask(ymask), y[:, 0]
                active = active & ~at_goal
                if not active.any():
                    break
            residual = exp.residual(know[0])
            delta = torch.zeros_like(seen)
            delta[idx, 0, :residual.size(1)] = residual
            seen = seen + delta
            # Round 1: where, with the explored direction masked: STOP.
            explored = cmask.clone()
            explored[idx, 0] = True
            where2 = exp.where(h_t[idx], (cand + delta)[idx], cmask[idx]).masked_fill(explored[idx], -float("inf"))
            stop = torch.tensor([cands[i][t] for i in idx.numpy()])
            loss = loss + F.cross_entropy(where2, stop, reduction="sum")
        logits = torch.bmm(seen, query.unsqueeze(2)).squeeze(2).masked_fill(cmask, -float("inf"))
        loss = loss + F.cross_entropy(logits, nav_target, ignore_index=-100, reduction="sum")
        ended = ended | final
    return loss / b


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=float, default=5.8)
    ap.add_argument("--candidates", type=float, default=4.2)
    ap.add_argument("--explore", type=int, default=4, help="S: exploration viewpoints per direction")
    ap.add_argument("--vocab", type=int, default=150)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--knowledge", type=int, default=256, help="size of the knowledge state")
    add_size_arguments(ap)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(1)
    rng = np.random.default_rng(1)
    hidden, emb, aemb, angle, visual, batch = args.hidden, args.embedding, 64, 128, args.visual, args.batch
    knowledge = args.knowledge
    feat = visual + angle
    enc = Encoder(args.vocab, emb, hidden, 0.5)
    dec = Decoder(hidden, aemb, feat, angle, 0.5, 0.4)
    exp = Explorer(hidden, feat, angle, knowledge)
    modules = (enc, dec, exp)
    opt = torch.optim.Adam([p for m in modules for p in m.parameters()], lr=1e-4)
    env = Env(rng, args.viewpoints, feat, angle, args.steps, args.candidates, args.vocab)

    def train_step():
        for m in modules:
            m.train()
        loss = il_iteration(enc, dec, exp, env, env.batch(batch), args.explore, knowledge)
        opt.zero_grad()
        loss.backward()
        for m in modules:
            nn.utils.clip_grad_norm_(m.parameters(), 40.0)
        opt.step()

    train_step()
    n, start = 0, time.process_time()
    while time.process_time() - start < args.seconds:
        train_step()
        n += 1
    rate = n / (time.process_time() - start)
    print(f"pytorch {torch.__version__}, {args.threads} thread(s), batch {batch}, hidden {hidden}, "
          f"word embedding {emb}, knowledge {knowledge}, features {feat}, {args.steps} steps/episode, "
          f"{args.candidates} candidates/step, S = {args.explore}, "
          f"{sum(p.numel() for m in modules for p in m.parameters())} parameters")
    print(f"train active imitation: {rate:.3g} it/s, {peak_rss()}")


if __name__ == "__main__":
    main()
