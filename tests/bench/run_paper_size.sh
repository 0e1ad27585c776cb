#!/usr/bin/env bash
# Runs paper_size_bench and its PyTorch peers at the same sizes, alternately, PASSES times (C++ then
# Python in each pass), with the load before each side; the figures of docs/benchmarks.md "The paper's
# feature size" are the medians of the passes. THREADS is the thread count of both sides. Each C++
# benchmark runs in a process of its own, so that its peak_rss_MiB is its own.
# Usage: tests/bench/run_paper_size.sh [BUILD_DIR] [PASSES] [THREADS]   (defaults: build, 2, 1)
set -euo pipefail
build=${1:-build}
passes=${2:-2}
threads=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
export OMP_NUM_THREADS=$threads AVLN_BENCH_THREADS=$threads
sizes=(--visual 2048 --hidden 512 --embedding 256 --batch 64 --viewpoints 280 --threads "$threads")
shape=(--steps 5.825 --candidates 4.22)  # follower_bench's BM_RolloutShape on the same world
echo "machine: $(getconf _NPROCESSORS_ONLN) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $threads thread(s)"
for pass in $(seq "$passes"); do
  echo "== pass $pass, C++, load $(cut -d' ' -f1-3 /proc/loadavg)"
  cpp=$(for bench in FollowerTrainTeacher FollowerInference ActiveTrainTeacher/1 ActiveTrainTeacher/4 SpeakerTrain; do
    nice -n 5 "$build/tests/bench/paper_size_bench" --benchmark_filter="BM_$bench/" 2>&1 | grep '^BM_'
  done)
  echo "$cpp"
  vocabulary=$(grep -o 'vocabulary=[0-9]*' <<<"$cpp" | head -1 | cut -d= -f2)
  echo "== pass $pass, PyTorch, load $(cut -d' ' -f1-3 /proc/loadavg)"
  nice -n 5 /usr/bin/python3 "$here/python/follower_reference.py" "${shape[@]}" "${sizes[@]}" \
    --vocab "$vocabulary" --only teacher,inference --seconds 10
  for explore in 1 4; do
    nice -n 5 /usr/bin/python3 "$here/python/active_reference.py" "${shape[@]}" "${sizes[@]}" \
      --vocab "$vocabulary" --knowledge 512 --explore "$explore" --seconds 10
  done
  nice -n 5 /usr/bin/python3 "$here/python/speaker_reference.py" "${sizes[@]}" --only train --seconds 10
done
