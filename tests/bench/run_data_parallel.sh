#!/usr/bin/env bash
# Data-parallel training throughput on this machine: `avln train follower` on R2R train (real data,
# imitation, no validation) alone with 1 and 2 threads and in 2 processes of 1 thread (--nproc 2), at
# a global batch of 16 and 64; then its PyTorch peer (tests/bench/python/data_parallel_reference.py,
# the same follower at the same sizes, torch.distributed on Gloo) in 1 and 2 processes. Each C++
# figure is the median of the log's it/s windows after the first (wall clock of rank 0).
# Usage: tests/bench/run_data_parallel.sh DATA [BUILD_DIR] [ITERS]   (defaults: build, 120)
set -euo pipefail
data=${1:?usage: run_data_parallel.sh DATA [BUILD_DIR] [ITERS]}
build=${2:-build}
iters=${3:-120}
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
source "$(dirname "$0")/training_log.sh"
for batch in 16 64; do
  for setup in "1 1" "1 2" "2 1"; do
    read -r nproc threads <<<"$setup"
    run="$out/b$batch-p$nproc-t$threads"
    OMP_NUM_THREADS=$threads "$build/examples/avln/avln" train follower --data "$data" \
      --train "$data/R2R/R2R_train.json" --out "$run" --iters "$iters" --val-every "$iters" \
      --batch "$batch" --threads "$threads" --nproc "$nproc" --feedback teacher --quiet
    echo "avln, batch $batch, $nproc process(es) x $threads thread(s): $(median_rate "$run/log.jsonl") it/s" \
         "(load $(cut -d' ' -f1 /proc/loadavg))"
  done
done
# The peer at the C++ follower's sizes: its visual columns are the object words + graph features.
read -r visual vocabulary < <(python3 -c 'import json, sys; r = json.loads(open(sys.argv[1]).read())
c = r["follower"]
print(c["feature_size"] - c["angle_size"], r["vocabulary_size"])' "$out/b16-p1-t1/run.json")
for batch in 16 64; do
  OMP_NUM_THREADS=1 /usr/bin/python3 "$here/python/data_parallel_reference.py" --nproc 1,2 --batch "$batch" \
    --visual "$visual" --vocab "$vocabulary" --hidden 256 --embedding 128 --seconds 20
done
