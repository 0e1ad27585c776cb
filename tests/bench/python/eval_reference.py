#!/usr/bin/python3
"""The Python peer of avln's evaluator: the official MP tasks/R2R/eval.py logic (docs/conventions.md 4.2-4.4)
with networkx (graph build by 1.2, all-pairs Dijkstra lengths), plus nDTW / SDTW / CLS (4.5, GR
r4r/dtw.py and r4r/cls.py with de-duplicated trajectories), timed step by step on the same files as
tests/bench/eval_bench.cpp. Prints the aggregates so they can be compared with metrics_<agent>_mp.json.

Usage: eval_reference.py DATA_DIR [--results reference/val_seen/random_agent.json.gz] [--repeat 3]
       eval_reference.py DATA_DIR --plain   (once, untimed, as a user runs the evaluator: the
                                             whole-process peer of `avln eval`)
"""
import argparse
import gzip
import json
import os

import networkx as nx
import numpy as np

from graph_reference import load_nav_graphs, timed

ERROR_MARGIN = 3.0


def ndtw(dist, reference, prediction):
    m = len(reference)
    previous = [0.0] + [float('inf')] * m
    for q in prediction:
        row = dist[q]
        current = [float('inf')] * (m + 1)
        for j in range(1, m + 1):
            current[j] = row[reference[j - 1]] + min(previous[j], current[j - 1], previous[j - 1])
        previous = current
    return np.exp(-previous[m] / (m * ERROR_MARGIN))


def path_length(graph, path):
    return sum(graph.edges[path[k - 1], path[k]]['weight'] for k in range(1, len(path)))


def cls(graph, dist, reference, prediction):
    coverage = np.mean([np.exp(-min(dist[r][q] for q in prediction) / ERROR_MARGIN) for r in reference])
    expected = coverage * path_length(graph, reference)
    score = expected / (expected + abs(expected - path_length(graph, prediction)))
    return coverage * score


class Evaluation:
    """MP eval.py: ids <path_id>_0.._2, first occurrence counts, missing id -> AssertionError."""

    def __init__(self, data_dir, split_file):
        with open(split_file) as f:
            data = json.load(f)
        self.gt = {item['path_id']: item for item in data}
        self.instr_ids = ['%d_%d' % (item['path_id'], i) for item in data for i in range(3)]
        self.scans = sorted({item['scan'] for item in data})
        self.graphs, _ = load_nav_graphs(os.path.join(data_dir, 'connectivity'), self.scans)
        self.distances = {scan: dict(nx.all_pairs_dijkstra_path_length(G)) for scan, G in self.graphs.items()}

    def _score_item(self, instr_id, path, scores):
        gt = self.gt[int(instr_id.split('_')[0])]
        scan, start, goal = gt['scan'], gt['path'][0], gt['path'][-1]
        assert start == path[0][0], 'Result trajectories should include the start position'
        dist = self.distances[scan]
        nearest = path[0][0]
        for item in path:
            if dist[item[0]][goal] < dist[nearest][goal]:
                nearest = item[0]
        scores['nav_errors'].append(dist[path[-1][0]][goal])
        scores['oracle_errors'].append(dist[nearest][goal])
        length = 0.0
        prev = path[0]
        for curr in path[1:]:
            if prev[0] != curr[0]:
                self.graphs[scan][prev[0]][curr[0]]  # KeyError for a non-adjacent move, as eval.py
                length += dist[prev[0]][curr[0]]
            prev = curr
        scores['trajectory_lengths'].append(length)
        scores['trajectory_steps'].append(len(path) - 1)
        scores['shortest_path_lengths'].append(dist[start][goal])
        query = [path[0][0]] + [path[k][0] for k in range(1, len(path)) if path[k][0] != path[k - 1][0]]
        value = ndtw(dist, gt['path'], query)
        scores['ndtw'].append(value)
        scores['sdtw'].append(value * float(dist[query[-1]][goal] <= ERROR_MARGIN))
        scores['cls'].append(cls(self.graphs[scan], dist, gt['path'], query))

    def score(self, results):
        keys = ['nav_errors', 'oracle_errors', 'trajectory_lengths', 'trajectory_steps', 'shortest_path_lengths',
                'ndtw', 'sdtw', 'cls']
        scores = {k: [] for k in keys}
        instr_ids = set(self.instr_ids)
        for item in results:
            if item['instr_id'] in instr_ids:
                instr_ids.remove(item['instr_id'])
                self._score_item(item['instr_id'], item['trajectory'], scores)
        assert len(instr_ids) == 0, 'Missing %d of %d instruction ids' % (len(instr_ids), len(self.instr_ids))
        ne = np.array(scores['nav_errors'])
        tl = np.array(scores['trajectory_lengths'])
        sp = np.array(scores['shortest_path_lengths'])
        success = (ne < ERROR_MARGIN).astype(float)
        return {
            'num_scored': len(ne),
            'success_rate': float(np.average(success)),
            'oracle_success_rate': float(np.average(np.array(scores['oracle_errors']) < ERROR_MARGIN)),
            'nav_error': float(np.average(ne)),
            'oracle_error': float(np.average(scores['oracle_errors'])),
            'length': float(np.average(tl)),
            'steps': float(np.average(scores['trajectory_steps'])),
            'spl': float(np.average(success * sp / np.maximum(tl, sp))),
            'ndtw': float(np.average(scores['ndtw'])),
            'sdtw': float(np.average(scores['sdtw'])),
            'cls': float(np.average(scores['cls'])),
            'shortest_path_length_mean': float(np.average(sp)),
        }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('data_dir')
    parser.add_argument('--split', default='R2R/R2R_val_seen.json')
    parser.add_argument('--results', default='reference/val_seen/random_agent.json.gz')
    parser.add_argument('--repeat', type=int, default=3)
    parser.add_argument('--plain', action='store_true', help='read, set up, score and print once, untimed')
    args = parser.parse_args()
    split_file = os.path.join(args.data_dir, args.split)
    results_file = os.path.join(args.data_dir, args.results)

    def read_results():
        opener = gzip.open if results_file.endswith('.gz') else open
        with opener(results_file, 'rt') as f:
            return json.load(f)

    if args.plain:
        print(json.dumps(Evaluation(args.data_dir, split_file).score(read_results()), indent=1))
        return
    results = timed('read results file', read_results, args.repeat)
    with open(split_file) as f:
        scans = sorted({item['scan'] for item in json.load(f)})
    graphs = timed('read %d connectivity JSONs + build nx graphs' % len(scans),
                   lambda: load_nav_graphs(os.path.join(args.data_dir, 'connectivity'), scans)[0], args.repeat)
    timed('all_pairs_dijkstra_path_length, %d graphs' % len(scans),
          lambda: {s: dict(nx.all_pairs_dijkstra_path_length(G)) for s, G in graphs.items()}, args.repeat)
    evaluation = timed('Evaluation init (load + APSP lengths)', lambda: Evaluation(args.data_dir, split_file),
                       args.repeat)
    metrics = timed('score() over %d results, with nDTW/SDTW/CLS' % len(results),
                    lambda: evaluation.score(results), args.repeat)
    print(json.dumps(metrics, indent=1))


if __name__ == '__main__':
    main()
