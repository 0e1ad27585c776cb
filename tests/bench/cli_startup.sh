#!/usr/bin/env bash
# Whole-process timings of the avln program beside its Python peers, one after the other on this
# machine in one run (hyperfine: warm-up runs, then the mean and spread of RUNS runs each):
#   avln --help; avln train --help (hands over to avln-learn, which loads libtorch);
#   avln eval of the val_seen random agent  vs  eval_reference.py --plain (MP eval.py + nDTW/SDTW/CLS);
#   avln graph stats of the 90 scans        vs  graph_reference.py --plain (json + networkx all-pairs).
# Usage: tests/bench/cli_startup.sh [BUILD_DIR] [DATA_DIR] [RUNS]   (defaults: build, ../shared/data, 10)
set -euo pipefail
build=${1:-build}
data=${2:-${AVLN_DATA:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/data}}
runs=${3:-10}
here=$(cd "$(dirname "$0")" && pwd)
avln="$build/examples/avln/avln"
command -v hyperfine > /dev/null || { echo "cli_startup.sh: needs hyperfine (install-deps.sh)" >&2; exit 1; }
[ -x "$avln" ] || { echo "cli_startup.sh: no $avln (build first)" >&2; exit 1; }
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
loaded=$(LD_DEBUG=libs "$avln" --help 2>&1 >/dev/null | grep 'calling init:' || true)
echo "avln --help loads $(grep -c . <<< "$loaded") libraries, $(grep -c 'libtorch\|libc10' <<< "$loaded" || true) of them libtorch's"
eval_args="eval --connectivity $data/connectivity --episodes $data/R2R/R2R_val_seen.json $data/reference/val_seen/random_agent.json.gz"
names=(-n "avln --help" -n "avln eval (val_seen, random agent)" -n "avln graph stats (90 scans)")
commands=("$avln --help" "$avln $eval_args" "$avln graph stats --connectivity $data/connectivity")
if [ -x "$build/examples/avln/avln-learn" ]; then
  names+=(-n "avln train --help (hands over to avln-learn: libtorch)")
  commands+=("$avln train --help")
fi
hyperfine -N --style basic --warmup 2 --runs "$runs" --export-markdown "$build/cli_startup_avln.md" \
  "${names[@]}" "${commands[@]}"
hyperfine -N --style basic --warmup 1 --runs "$runs" --export-markdown "$build/cli_startup_python.md" \
  --command-name "eval_reference.py --plain" --command-name "graph_reference.py --plain" \
  "/usr/bin/python3 $here/python/eval_reference.py $data --plain" \
  "/usr/bin/python3 $here/python/graph_reference.py $data/connectivity --plain"
cat "$build/cli_startup_avln.md" "$build/cli_startup_python.md"
