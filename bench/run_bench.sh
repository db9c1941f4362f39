#!/usr/bin/env bash
# Builds (if needed) and runs the DEM speed benchmark vf_bench_spheres (case
# /work/shared/bench/CASE.md). All arguments go to the benchmark, e.g.
#   bench/run_bench.sh                                  # full protocol: N 5000 17000, 1 and 2 threads
#   bench/run_bench.sh --n 5000 --threads 1 --scale 0.05  # quick smoke run
# Run it on a quiet machine: with 2 cores, any other load ruins the 2-thread figures.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"

if [[ ! -f "$build/Makefile" ]]; then
  # Not configured yet: install what is missing and configure the catkin build (Release).
  "$root/scripts/setup.sh"
  "$root/scripts/build.sh" vf_bench_spheres
fi

make -C "$build" vf_bench_spheres

bin=""
# Prefer the catkin devel binary, then anything else the build produced.
for candidate in "$build/devel/lib/virtual_finishing/vf_bench_spheres" "$build/vf_bench_spheres"; do
  if [[ -f "$candidate" && -x "$candidate" ]]; then bin="$candidate"; break; fi
done
if [[ -z "$bin" ]]; then
  bin="$(cd "$root" && find build -name vf_bench_spheres -type f -perm -u+x -print -quit)"
  [[ -n "$bin" ]] && bin="$root/$bin"
fi
if [[ -z "$bin" ]]; then
  echo "run_bench.sh: built vf_bench_spheres but cannot find the binary under $build" >&2
  exit 1
fi

# Meshes: the benchmark finds <repo>/../shared/bench/meshes itself (from the working directory
# or its own location); --meshes DIR overrides.
echo "run_bench.sh: $bin $*"
exec "$bin" "$@"
