#!/usr/bin/env python3
"""The Python peer of avln's graph core: the R2R utilities' graph build (networkx, docs/conventions.md 1.2)
and all-pairs Dijkstra, timed step by step; optionally dumps every distance and next hop for avln's tests.

Usage: graph_reference.py CONNECTIVITY_DIR [--dump OUT.bin] [--repeat 3]
       graph_reference.py CONNECTIVITY_DIR --plain   (once, untimed: read the files, build the graphs,
                                                      all-pairs lengths; the whole-process peer of
                                                      `avln graph stats`)
Dump layout, per scan in scans.txt order: n x n float64 distances then n x n int32 next hops, both in
connectivity-file index order (inf / -1 where networkx has no entry).
"""
import argparse
import json
import math
import os
import struct
import sys
import time

import networkx as nx


def distance(pose1, pose2):
    return ((pose1['pose'][3] - pose2['pose'][3]) ** 2 + (pose1['pose'][7] - pose2['pose'][7]) ** 2 +
            (pose1['pose'][11] - pose2['pose'][11]) ** 2) ** 0.5


def load_nav_graphs(directory, scans):
    """The R2R utilities' graph build: {scan: nx.Graph}, {scan: image ids in file order}."""
    graphs, items = {}, {}
    for scan in scans:
        with open(os.path.join(directory, '%s_connectivity.json' % scan)) as f:
            G = nx.Graph()
            data = json.load(f)
            for i, item in enumerate(data):
                if item['included']:
                    for j, conn in enumerate(item['unobstructed']):
                        if conn and data[j]['included']:
                            assert data[j]['unobstructed'][i], 'Graph should be undirected'
                            G.add_edge(item['image_id'], data[j]['image_id'], weight=distance(item, data[j]))
            graphs[scan] = G
            items[scan] = [it['image_id'] for it in data]
    return graphs, items


def timed(label, fn, repeat):
    """Runs fn repeat times, prints the median and minimum seconds, returns the last result."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    times.sort()
    print('%-52s median %.4f s  min %.4f s' % (label, times[len(times) // 2], times[0]))
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('connectivity')
    parser.add_argument('--dump')
    parser.add_argument('--repeat', type=int, default=3)
    parser.add_argument('--plain', action='store_true', help='load and run all-pairs lengths once, untimed')
    args = parser.parse_args()
    with open(os.path.join(args.connectivity, 'scans.txt')) as f:
        scans = [s.strip() for s in f if s.strip()]
    if args.plain:
        graphs, _ = load_nav_graphs(args.connectivity, scans)
        lengths = {s: dict(nx.all_pairs_dijkstra_path_length(G)) for s, G in graphs.items()}
        print('%d scans, %d nodes, %d distances' % (len(graphs), sum(len(G) for G in graphs.values()),
                                                    sum(len(row) for d in lengths.values() for row in d.values())))
        return
    graphs, items = timed('load %d scans + build nx graphs' % len(scans),
                          lambda: load_nav_graphs(args.connectivity, scans), args.repeat)
    lengths = timed('all_pairs_dijkstra_path_length',
                    lambda: {s: dict(nx.all_pairs_dijkstra_path_length(G)) for s, G in graphs.items()}, args.repeat)
    paths = timed('all_pairs_dijkstra_path',
                  lambda: {s: dict(nx.all_pairs_dijkstra_path(G)) for s, G in graphs.items()}, args.repeat)
    if not args.dump:
        return
    with open(args.dump, 'wb') as out:
        for scan in scans:
            ids = items[scan]
            n = len(ids)
            dist = [math.inf] * (n * n)
            hop = [-1] * (n * n)
            index = {vp: k for k, vp in enumerate(ids)}
            for src, row in lengths[scan].items():
                for dst, d in row.items():
                    dist[index[src] * n + index[dst]] = d
            for src, row in paths[scan].items():
                for dst, p in row.items():
                    hop[index[src] * n + index[dst]] = index[p[1]] if len(p) > 1 else index[src]
            out.write(struct.pack('<%dd' % (n * n), *dist))
            out.write(struct.pack('<%di' % (n * n), *hop))


if __name__ == '__main__':
    sys.exit(main())
