#!/usr/bin/env bash
# Installs uavplan from an existing build tree into a scratch prefix and builds a tiny
# consumer against it with find_package(uavplan), as another project would, then runs it.
set -euo pipefail
build_dir=${1:?usage: run.sh BUILD_DIR}
here=$(cd "$(dirname "$0")" && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
log="$scratch/log"
step() {  # quiet on success, the whole log on failure
  if ! "$@" >"$log" 2>&1; then
    cat "$log"
    echo "cmake_export: failed: $*" >&2
    exit 1
  fi
}
step cmake --install "$build_dir" --prefix "$scratch/prefix"
step cmake -S "$here/consumer" -B "$scratch/build" -G Ninja -DCMAKE_PREFIX_PATH="$scratch/prefix"
step cmake --build "$scratch/build"
"$scratch/build/consumer"
