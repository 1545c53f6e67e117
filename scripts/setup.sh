#!/usr/bin/env bash
# Installs the Debian packages uavplan needs to build and test. Idempotent: packages
# already present are skipped, and apt is not touched at all when nothing is missing.
# UAVPLAN_WITH_PEERS=1 also installs the optional benchmark peers (OMPL, pagmo2).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgdal-dev gdal-bin libgeographiclib-dev libcairo2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # The Python package (python/, docs/python.md) and its tests and examples; built
  # against /usr/bin/python3.
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  # scripts/docs_numbers.py (the docs' numbers against the program, a test of its own)
  python3
  # The fuzz preset (fuzz/run.sh): clang, and its libFuzzer and sanitizer runtimes, which
  # clang only recommends.
  clang libclang-rt-dev
  # The format check (ctest Format.TheTreeIsFormatted, .clang-format).
  clang-format
)
if [[ "${UAVPLAN_WITH_PEERS:-0}" == "1" ]]; then
  packages+=(libompl-dev libpagmo-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
echo "setup: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
