#!/usr/bin/env bash
# Runs avln's benchmarks and their Python peers one after the other on this machine, so that each C++
# figure stands beside the figure of the tool users would use instead, from the same run.
# Usage: tests/bench/run_comparison.sh [BUILD_DIR] [DATA_DIR]   (defaults: build, ../shared/data)
set -euo pipefail
build=${1:-build}
data=${2:-${AVLN_DATA:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/data}}
here=$(cd "$(dirname "$0")" && pwd)
export AVLN_DATA=$data
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
for bench in "$build"/tests/bench/*_bench; do
  echo "== $(basename "$bench")"
  "$bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>&1 | grep -E "_median|ERROR" || true
done
echo "== python peers (/usr/bin/python3)"
/usr/bin/python3 "$here/python/graph_reference.py" "$data/connectivity" --repeat 3
/usr/bin/python3 "$here/python/eval_reference.py" "$data" --repeat 3
for peer in "$here"/python/*_peer.py; do
  [ -e "$peer" ] || continue
  echo "== $(basename "$peer")"
  /usr/bin/python3 "$peer" "$data"
done
if [ -d "$build/python/avln" ]; then
  for generation in scalar batch; do
    echo "== mattersim_bench.py --generation $generation (avln's MatterSim against nx_sim.py)"
    /usr/bin/python3 "$here/python/mattersim_bench.py" "$data" --build "$build" --generation "$generation"
  done
fi
