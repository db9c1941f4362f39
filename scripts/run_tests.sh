#!/usr/bin/env bash
# The README's second command: set up, build, run every test, print "N passed, N failed".
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
./scripts/setup.sh || exit 1
./scripts/build.sh || exit 1
./scripts/build.sh tests || exit 1
rm -rf build/test_results
# run_tests keeps going after a failing test; the XML results decide.
make -C build run_tests 2>&1 | tail -n 200
/usr/bin/python3 scripts/count_test_results.py build/test_results
