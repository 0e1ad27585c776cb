#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/), writes their seed corpora and runs every target
# for SECONDS seconds, two at a time, then prints per target: executions, exec/s, coverage (cov, ft),
# corpus size and findings (crash / leak / timeout / oom files under build-fuzz/findings/<target>/).
# SECONDS=0 runs each target once over its corpus (what CI does): a regression fails the script.
# Usage: tests/fuzz/run.sh SECONDS   (env: AVLN_DATA=DATA adds small real files to the seeds;
#        FUZZ_JOBS=2 targets at a time; FUZZ_BUILD=build-fuzz; FUZZ_TARGETS="results bbox" a subset)
set -euo pipefail
seconds=${1:?usage: tests/fuzz/run.sh SECONDS}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${FUZZ_BUILD:-$root/build-fuzz}
jobs=${FUZZ_JOBS:-2}
targets=${FUZZ_TARGETS:-connectivity r2r_dataset routes results bbox feature_tsv feature_cache tokenizer observation_spec}

if [ ! -f "$build/build.ninja" ]; then
  CXX=${FUZZ_CXX:-clang++} nice -n 15 cmake -S "$root/tests/fuzz" -B "$build" -G Ninja >/dev/null
fi
nice -n 15 cmake --build "$build" -j"$jobs" >/dev/null
data_args=()
if [ -n "${AVLN_DATA:-}" ] && [ -d "$AVLN_DATA" ]; then data_args=("$AVLN_DATA"); fi
"$build/make_corpus" "$build/corpus" "${data_args[@]}"
mkdir -p "$build/logs"

# The targets that read a path write each input to a scratch file: in memory (/dev/shm) that is ten
# times faster than on disk.
if [ -z "${TMPDIR:-}" ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
limits=(-rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10)
# The corpus folder (where new inputs go), then the committed inputs of past findings, when any.
corpora() {
  echo "$build/corpus/$1"
  if [ -d "$root/tests/fuzz/regressions/$1" ]; then echo "$root/tests/fuzz/regressions/$1"; fi
}
run_target() {
  local t=$1 findings="$build/findings/$1"
  rm -rf "$findings" && mkdir -p "$findings"
  local dirs
  mapfile -t dirs < <(corpora "$t")
  if [ "$seconds" -eq 0 ]; then
    "$build/${t}_fuzz" "${limits[@]}" -runs=0 -artifact_prefix="$findings/" "${dirs[@]}" >"$build/logs/$t.log" 2>&1
  else
    nice -n 19 "$build/${t}_fuzz" "${limits[@]}" -max_total_time="$seconds" -print_final_stats=1 \
      -artifact_prefix="$findings/" "${dirs[@]}" >"$build/logs/$t.log" 2>&1
  fi
}

failed=0
pids=()
names=()
for t in $targets; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_target "$t" &
  pids+=($!)
  names+=("$t")
done
printf '%-17s %12s %8s %7s %7s %7s %9s\n' target executions exec/s cov ft corpus findings
for i in "${!pids[@]}"; do
  t=${names[$i]}
  status=0
  wait "${pids[$i]}" || status=$?
  log="$build/logs/$t.log"
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  executions=$(grep -oP 'stat::number_of_executed_units: \K[0-9]+' "$log" || echo "${last%%[[:space:]]*}" | tr -d '#')
  rate=$(grep -oP 'stat::average_exec_per_sec: \K[0-9]+' "$log" || grep -oP 'exec/s: \K[0-9]+' <<<"$last" || echo -)
  cov=$(grep -oP 'cov: \K[0-9]+' <<<"$last" || echo -)
  ft=$(grep -oP 'ft: \K[0-9]+' <<<"$last" || echo -)
  corpus=$(find "$build/corpus/$t" -type f | wc -l)
  found=$(find "$build/findings/$t" -type f | wc -l)
  printf '%-17s %12s %8s %7s %7s %7s %9s\n' "$t" "${executions:-0}" "$rate" "$cov" "$ft" "$corpus" "$found"
  if [ "$status" -ne 0 ]; then
    failed=1
    echo "  $t failed (exit $status), see $log:" >&2
    grep -E 'ERROR|SUMMARY|what\(\)|terminate' "$log" | head -5 >&2 || true
  fi
done
exit "$failed"
