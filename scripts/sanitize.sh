#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer into build-asan and runs
# the unit tests (label unit), then the integration tests that drive the sanitized `thor` itself:
# resume and kill -9, durable state, overwrite refusal, memory checks, the command line and runs over
# MPI ranks (MPI required). Any sanitizer report fails the run: ASan aborts on its first error, UBSan
# is made to (halt_on_error), and leaks are reported at exit (but in processes over MPI ranks, whose
# Open MPI components leave allocations LeakSanitizer cannot attribute: tests/testing/run_cli.cc).
#   scripts/sanitize.sh            build + unit and those integration tests
#   scripts/sanitize.sh -R Foo     extra ctest arguments (to both runs)
#   THOR_ASAN_BUILD_DIR=dir        build elsewhere
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${THOR_ASAN_BUILD_DIR:-build-asan}"
. scripts/sanitized_build.sh
sanitized_build "$build_dir" address,undefined ON
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" -L unit "$@"
integration='^(ResumeTest|KillTest|WriteFailureTest|DurabilityTest|OverwriteTest|SweepFinishedTest|RunMemoryTest|CliTest|MpiTrainTest)\.'
# A kill test aims each kill at a window between two states; sanitized code on a loaded 2-core machine
# can overrun the window (seen once each for the single-rank kill test beside the other tests and for
# the kill across rank counts, whose 3 sanitized ranks share 2 cores), which the harness reports as a
# miss, not as a wrong resume. A test is therefore run up to 3 times here: a wrong resume is
# deterministic and fails every time. The kill across rank counts stays in the Release suite only.
flaky_under_sanitizers='^MpiTrainTest\.ARunKilledOnTwoRanksResumesOnThree$'
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" -L integration -R "$integration" \
  -E "$flaky_under_sanitizers" --repeat until-pass:3 "$@"
