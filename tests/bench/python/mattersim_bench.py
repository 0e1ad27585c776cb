#!/usr/bin/python3
"""Environment steps per second of the same VLN environment loop (vln_envs.py: MP's R2RBatch with
EnvDrop's 36-view-sweep candidates and the MP turn-then-move teacher, MP's shortest agent) over avln's
MatterSim drop-in (build/python) and over the networkx-based Python simulator nx_sim.py, on val_seen.

A step is one simulator primitive of one episode with its observation (getState, candidates, teacher).
Timed per backend, in one process, on the same files, the backends interleaved run by run:
  setup:  the graphs and shortest paths the loop needs (avln.load_scans / networkx all-pairs paths);
  simulator alone: a full turn (12 x makeAction(0, 1, 0) + getState, reading every navigable location)
          at every included viewpoint of the val_seen scans;
  sweep:  EnvDrop's candidate sweep (36 views) of every included viewpoint of the val_seen scans;
  loop:   the shortest agent over the 1,021 val_seen episodes, batch 64, fresh candidate cache (cold)
          and again with the cache filled (warm, as in training after the first epoch).
Both backends' trajectories are compared with reference/val_seen/shortest_agent.json.gz.

Usage: mattersim_bench.py DATA_DIR [--build build] [--generation scalar|batch|shared] [--repeat 5]
"""
import argparse
import gzip
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import nx_sim  # noqa: E402
import vln_envs  # noqa: E402


def episodes_of(path):
    with open(path) as f:
        data = json.load(f)
    return [{'instr_id': '%s_%d' % (item['path_id'], j), 'scan': item['scan'], 'path': item['path'],
             'heading': item['heading']} for item in data for j, _ in enumerate(item['instructions'])]


def agreement(results, reference):
    ours = {}
    for r in results:
        ours.setdefault(r['instr_id'], [list(e) for e in r['trajectory']])
    return sum(ours.get(item['instr_id']) == item['trajectory'] for item in reference)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('data_dir')
    parser.add_argument('--build', default='build')
    parser.add_argument('--generation', default='scalar', choices=['scalar', 'batch', 'shared'])
    parser.add_argument('--batch-size', type=int, default=64)
    parser.add_argument('--repeat', type=int, default=5)
    args = parser.parse_args()
    sys.path.insert(0, os.path.join(args.build, 'python'))
    import avln
    import MatterSim

    connectivity = os.path.join(args.data_dir, 'connectivity')
    episodes = episodes_of(os.path.join(args.data_dir, 'R2R', 'R2R_val_seen.json'))
    with gzip.open(os.path.join(args.data_dir, 'reference', 'val_seen', 'shortest_agent.json.gz'), 'rt') as f:
        reference = json.load(f)
    scans = sorted({e['scan'] for e in episodes})
    batches = (len(episodes) + args.batch_size - 1) // args.batch_size
    backends = [
        ('avln MatterSim', MatterSim, lambda: vln_envs.AvlnGraphs(avln.load_scans(connectivity, scans))),
        ('networkx nx_sim', nx_sim, lambda: vln_envs.NxGraphs(connectivity, scans)),
    ]
    print('%d episodes, %d scans, generation %s, batch %d, median (min) of %d runs, backends interleaved' %
          (len(episodes), len(scans), args.generation, args.batch_size, args.repeat))
    times = {label: {'setup': [], 'sim': [], 'sweep': [], 'cold': [], 'warm': []} for label, _, _ in backends}
    included = []
    for scan in scans:
        with open(os.path.join(connectivity, '%s_connectivity.json' % scan)) as f:
            included.extend((scan, item['image_id']) for item in json.load(f) if item['included'])
    counts = {}
    for _ in range(args.repeat):
        for label, module, make_graphs in backends:
            t = times[label]
            t0 = time.perf_counter()
            graphs = make_graphs()
            t['setup'].append(time.perf_counter() - t0)

            sim = vln_envs.SweepSim(module, connectivity, 'scalar' if args.generation == 'scalar' else 'batch')
            t0 = time.perf_counter()
            for scan, viewpoint in included:  # the simulator alone: turn around, read every location
                sim.new_episode(scan, viewpoint, 0, 0)
                for _ in range(12):
                    sim.make_action(0, 1.0, 0)
                    for loc in sim.state().navigableLocations:
                        loc.viewpointId, loc.rel_heading, loc.rel_elevation
            t['sim'].append(time.perf_counter() - t0)

            env = vln_envs.R2RBatch(module, connectivity, episodes, graphs, args.batch_size, args.generation)
            t0 = time.perf_counter()
            for scan, viewpoint in included:
                env.make_candidate(scan, viewpoint, 12)
            t['sweep'].append(time.perf_counter() - t0)
            viewpoints = len(included)

            env = vln_envs.R2RBatch(module, connectivity, episodes, graphs, args.batch_size, args.generation)
            t0 = time.perf_counter()
            results, steps = vln_envs.shortest_agent(env, batches)
            t['cold'].append(time.perf_counter() - t0)
            env.ix = 0
            t0 = time.perf_counter()
            vln_envs.shortest_agent(env, batches)
            t['warm'].append(time.perf_counter() - t0)
            counts[label] = (viewpoints, steps, agreement(results, reference))

    def stat(values):
        values = sorted(values)
        return values[len(values) // 2], values[0]

    for label, _, _ in backends:
        viewpoints, steps, agree = counts[label]
        (setup, setup_min), (sweep, sweep_min) = stat(times[label]['setup']), stat(times[label]['sweep'])
        (cold, cold_min), (warm, warm_min) = stat(times[label]['cold']), stat(times[label]['warm'])
        print('%s:' % label)
        print('  setup (graphs + shortest paths, %d scans)   %8.3f s (%.3f)' % (len(scans), setup, setup_min))
        sim_time, sim_min = stat(times[label]['sim'])
        print('  simulator alone: %d makeAction + getState  %8.3f s (%.3f)  %9.0f steps/s' %
              (12 * viewpoints, sim_time, sim_min, 12 * viewpoints / sim_time))
        print('  sweep of %d viewpoints (x36 views)         %8.3f s (%.3f)  %9.0f views/s' %
              (viewpoints, sweep, sweep_min, 36 * viewpoints / sweep))
        print('  loop, cold candidate cache: %d steps       %8.3f s (%.3f)  %9.0f steps/s' %
              (steps, cold, cold_min, steps / cold))
        print('  loop, warm candidate cache: %d steps       %8.3f s (%.3f)  %9.0f steps/s' %
              (steps, warm, warm_min, steps / warm))
        print('  trajectories equal to the official shortest_agent.json.gz: %d / %d' % (agree, len(reference)))


if __name__ == '__main__':
    main()
