#!/usr/bin/env bash
# Configures (once) and builds the package into build/, Release with -O3.
# catkin's Python tools live in Debian's python3, not in a pyenv python that may come first on PATH.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
if [ ! -f build/Makefile ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DPython3_EXECUTABLE=/usr/bin/python3 -DCATKIN_DEVEL_PREFIX="$root/build/devel" -DCATKIN_ENABLE_TESTING=ON
fi
make -C build -j"$(nproc)" "$@"
