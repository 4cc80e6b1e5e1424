#!/usr/bin/env bash
# Runs the test suite (unit and integration, the pytest suite of python/tests among them as the ctest
# python_tests; the `slow` label is left out). Builds first.
#   ./test.sh              CI suite
#   ./test.sh -L slow      only the long learning runs
set -euo pipefail
cd "$(dirname "$0")"
build_dir="${THOR_BUILD_DIR:-build}"
[ -d "$build_dir" ] || ./setup.sh
cmake --build "$build_dir" -j"$(nproc)"
if (($#)); then
  ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" "$@"
else
  ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" -LE slow
fi
