# Sourced by the training benchmarks (run_data_parallel.sh, run_reproducible_threads.sh): prints the
# machine, and defines median_rate LOG, the median it_per_s of a training log's report lines after the
# first (the first window includes the start-up).
# Usage: source "$(dirname "$0")/training_log.sh"; median_rate RUN/log.jsonl
echo "machine: $(getconf _NPROCESSORS_ONLN) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
median_rate() {
  python3 -c 'import json, statistics, sys
rates = [json.loads(l)["it_per_s"] for l in open(sys.argv[1])][1:]
print(f"{statistics.median(rates):.3g}")' "$1"
}
