#!/usr/bin/env bash
# Installs every Debian 12 package avln needs to build, test and benchmark (clang and its runtime
# libraries, libFuzzer among them, for the fuzz targets of tests/fuzz/).
# Usage: sudo ./install-deps.sh   (idempotent; skips apt when everything is present)
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libboost-graph-dev libboost-filesystem-dev libboost-system-dev libeigen3-dev
  libompl-dev liboctomap-dev
  libtorch-dev libgloo-dev libopenblas0-openmp
  libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev
  libsimdjson-dev nlohmann-json3-dev libcli11-dev libfmt-dev zlib1g-dev libcairo2-dev
  python3 python3-dev pybind11-dev python3-pytest python3-networkx python3-numpy python3-torch hyperfine
  clang-format
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
