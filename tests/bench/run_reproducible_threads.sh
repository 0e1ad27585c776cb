#!/usr/bin/env bash
# What --reproducible-threads costs: `avln train follower` on R2R train (real data, imitation, no
# validation) at batch 64, hidden 256 and 512, on 1 thread, on 2 threads, and on 2 threads with the
# matrix products kept on one (docs/conventions.md 10.2). Each figure is the median of the log's it/s
# windows after the first.
# Usage: tests/bench/run_reproducible_threads.sh DATA [BUILD_DIR] [ITERS]   (defaults: build, 60)
set -euo pipefail
data=${1:?usage: run_reproducible_threads.sh DATA [BUILD_DIR] [ITERS]}
build=${2:-build}
iters=${3:-60}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
source "$(dirname "$0")/training_log.sh"
for hidden in 256 512; do
  for setup in "1" "2" "2 --reproducible-threads"; do
    read -r threads flag <<<"$setup"
    run="$out/h$hidden-t$threads${flag:+-reproducible}"
    # shellcheck disable=SC2086  # $flag is one word or none
    "$build/examples/avln/avln" train follower --data "$data" --train "$data/R2R/R2R_train.json" --out "$run" \
      --iters "$iters" --val-every "$iters" --batch 64 --hidden "$hidden" --threads "$threads" $flag \
      --feedback teacher --quiet
    echo "hidden $hidden, $threads thread(s) ${flag}: $(median_rate "$run/log.jsonl") it/s (load $(cut -d' ' -f1 /proc/loadavg))"
  done
done
