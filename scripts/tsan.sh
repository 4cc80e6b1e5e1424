#!/usr/bin/env bash
# Builds the test suite with ThreadSanitizer into build-tsan and runs the unit tests (label unit), then
# `thor` itself on the paths that share work between threads: a TRPO and a THOR run of 4 Hopper copies
# on 2 threads (rollout, every pass over the batch, the shaping's oracle values, an evaluation) and an
# oracle check on 2 threads. Any race report fails the run (halt_on_error). MPI is off: its runtime's
# own threads are not this project's to check. CopyMemoryTest measures resident memory per env copy,
# which TSan's shadow memory multiplies, so it is left out here.
#   scripts/tsan.sh              build + those tests
#   THOR_TSAN_BUILD_DIR=dir      build elsewhere
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${THOR_TSAN_BUILD_DIR:-build-tsan}"
. scripts/sanitized_build.sh
sanitized_build "$build_dir" thread OFF
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" -L unit -E '^CopyMemoryTest\.'
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
thor="$build_dir/thor"
"$thor" train --env Hopper-v4 --algo trpo --iters 3 --batch 4000 --num-envs 4 --threads 2 --quiet --out "$work/trpo"
"$thor" train --env Hopper-v4 --algo thor --k 100 --oracle docs/results/fig2d-converged/oracle/oracle.json \
  --iters 3 --batch 4000 --num-envs 4 --threads 2 --eval-every 2 --quiet --out "$work/thor"
# a small expert of its own for the check, which rolls the expert out (its policy is not in the repository)
"$thor" expert --env InvertedPendulum-v4 --iterations 3 --batch 2000 --out "$work/expert" >/dev/null
"$thor" demos --expert "$work/expert" --env InvertedPendulum-v4 --steps 3000 --out "$work/demos.h5" >/dev/null
"$thor" oracle --demos "$work/demos.h5" --out "$work/oracle.json" >/dev/null
"$thor" oracle check --oracle "$work/oracle.json" --expert "$work/expert" --states 20 --rollouts 4 --threads 2 >/dev/null
echo "tsan: no race reported"
