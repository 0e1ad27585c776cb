#!/usr/bin/env python3
"""PyTorch peer of `avln train follower --nproc N`: follower_reference.py's EnvDrop follower trained by
imitation in N processes with torch.distributed (Gloo over loopback), each rank on its batch / N
episodes of every global batch, the gradients averaged by one all-reduce of a flat buffer before each
clipped Adam step (as avln does). Prints the wall-clock iterations per second of rank 0 (the ranks run
in step), after a warm-up, for N = 1 and each N given.

Usage: python3 tests/bench/python/data_parallel_reference.py [--nproc 1,2] [--batch 16 --threads 1]
       [--seconds 20] [the sizes of follower_reference.py]
"""
import argparse
import os
import socket
import sys
import time

import numpy as np
import torch
import torch.distributed as dist
import torch.multiprocessing as mp
import torch.nn as nn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from follower_reference import Decoder, Encoder, Env, add_size_arguments, rollout  # noqa: E402


def worker(rank, world, port, args, out):
    torch.set_num_threads(args.threads)
    if world > 1:
        dist.init_process_group("gloo", init_method=f"tcp://127.0.0.1:{port}", rank=rank, world_size=world)
    torch.manual_seed(1)  # the same initial replicas
    rng = np.random.default_rng(1 + rank)
    feat = args.visual + 128
    enc = Encoder(args.vocab, args.embedding, args.hidden, 0.5)
    dec = Decoder(args.hidden, 64, feat, 128, 0.5, 0.4)
    critic = nn.Sequential(nn.Linear(args.hidden, args.hidden), nn.ReLU(), nn.Dropout(0.5), nn.Linear(args.hidden, 1))
    params = list(enc.parameters()) + list(dec.parameters()) + list(critic.parameters())
    opt = torch.optim.Adam(params, lr=1e-4)
    env = Env(rng, args.viewpoints, feat, 128, args.steps, args.candidates, args.vocab)
    local = args.batch // world + (1 if rank < args.batch % world else 0)

    def step():
        for m in (enc, dec, critic):
            m.train()
        loss = rollout(enc, dec, critic, env, env.batch(local), "teacher", True)
        opt.zero_grad()
        loss.backward()
        if world > 1:
            grads = [p.grad if p.grad is not None else torch.zeros_like(p) for p in params]
            flat = torch.cat([g.reshape(-1) for g in grads]) * local
            dist.all_reduce(flat)
            flat /= args.batch
            at = 0
            for p in params:
                n = p.numel()
                p.grad = flat[at:at + n].view_as(p).clone()
                at += n
        for m in (enc, dec, critic):
            nn.utils.clip_grad_norm_(m.parameters(), 40.0)
        opt.step()

    for _ in range(3):
        step()
    # Every rank runs the same number of iterations: rank 0 decides it from its own clock.
    n, start = 0, time.perf_counter()
    while True:
        go = torch.tensor([1 if time.perf_counter() - start < args.seconds else 0])
        if world > 1:
            dist.broadcast(go, 0)
        if not go.item():
            break
        step()
        n += 1
    if rank == 0:
        out.put(n / (time.perf_counter() - start))
    if world > 1:
        dist.destroy_process_group()


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nproc", default="1,2", help="process counts to measure")
    ap.add_argument("--steps", type=float, default=5.3)
    ap.add_argument("--candidates", type=float, default=4.0)
    ap.add_argument("--vocab", type=int, default=150)
    ap.add_argument("--seconds", type=float, default=20.0)
    add_size_arguments(ap)
    args = ap.parse_args()
    print(f"pytorch {torch.__version__}, batch {args.batch} (global), hidden {args.hidden}, "
          f"features {args.visual + 128}, {args.threads} thread(s) per process")
    ctx = mp.get_context("spawn")
    for world in [int(x) for x in args.nproc.split(",")]:
        out = ctx.Queue()
        port = free_port()
        procs = [ctx.Process(target=worker, args=(r, world, port, args, out)) for r in range(world)]
        for p in procs:
            p.start()
        rate = out.get()
        for p in procs:
            p.join()
        print(f"train teacher, {world} process(es): {rate:.3g} it/s")


if __name__ == "__main__":
    main()
