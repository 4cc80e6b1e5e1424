#!/usr/bin/env bash
# Builds `thor` at a pinned commit, once, in its own worktree, and prints the binary's path: a long
# sweep keeps one binary (and so one arithmetic) while main moves on. The worktree stays, because the
# binary reads its configs and models from its own source tree.
#   scripts/pinned_build.sh 7ad964c      # -> $THOR_PINNED_DIR/7ad964c/build/thor
# THOR_PINNED_DIR defaults to ../thor-pinned beside the repository; THOR_CMAKE_ARGS adds cmake options
# (e.g. the ccache launcher). THOR_PIN_ISA=avx2 builds for this machine without AVX-512, into
# COMMIT-avx2/: on an AVX-512 machine that is an AVX2 machine's arithmetic, so a sweep begun on one
# resumes with the same numbers (Eigen sums in vector-width order; the flags go in CMAKE_CXX_FLAGS,
# which every commit's build takes, and replace THOR_NATIVE's -march=native, which would come after).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 1 ] || { echo "usage: scripts/pinned_build.sh COMMIT" >&2; exit 2; }
commit=$(git rev-parse --verify --quiet "$1^{commit}") || { echo "pinned_build: no commit '$1' in this repository" >&2; exit 2; }
short=${commit:0:7}
case "${THOR_PIN_ISA:-native}" in
  native) suffix="" isa_args=() ;;
  avx2) suffix="-avx2" isa_args=(-DTHOR_NATIVE=OFF "-DCMAKE_CXX_FLAGS=-march=native -mno-avx512f -ffp-contract=off") ;;
  *) echo "pinned_build: THOR_PIN_ISA must be native or avx2, got '$THOR_PIN_ISA'" >&2; exit 2 ;;
esac
root="${THOR_PINNED_DIR:-$(cd .. && pwd)/thor-pinned}/$short$suffix"
bin="$root/build/thor"
if [ ! -x "$bin" ] || [ "$("$bin" --version 2>/dev/null)" != "thor $commit" ]; then
  [ -d "$root/src" ] || git worktree add --detach "$root/src" "$commit" >&2
  # shellcheck disable=SC2086  # THOR_CMAKE_ARGS is a list of options
  cmake -S "$root/src" -B "$root/build" -DCMAKE_BUILD_TYPE=Release "${isa_args[@]}" ${THOR_CMAKE_ARGS:-} >&2
  cmake --build "$root/build" --target thor_cli -j"$(nproc)" >&2
fi
[ "$("$bin" --version)" = "thor $commit" ] || { echo "pinned_build: $bin does not report commit $commit" >&2; exit 1; }
echo "$bin"
