#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang, AddressSanitizer + UndefinedBehaviorSanitizer) into
# build-fuzz and runs them (docs/fuzzing.md).
#   scripts/fuzz.sh                 smoke: every harness for THOR_FUZZ_SECONDS (default 5) from its seed
#                                   corpus, with a fixed libFuzzer seed (demonstrations_raw_fuzz: its
#                                   seeds only); fails on any crash
#   THOR_FUZZ_RUNS=N scripts/fuzz.sh  the smoke as N inputs per harness instead of a time, the same
#                                   count on every machine (what CI runs)
#   scripts/fuzz.sh NAME [ARGS...]  one harness (e.g. checkpoint_fuzz) with libFuzzer ARGS, e.g.
#                                   -max_total_time=3600 -jobs=2, on a working corpus in build-fuzz
#   THOR_FUZZ_BUILD_DIR=dir        build elsewhere
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${THOR_FUZZ_BUILD_DIR:-build-fuzz}"
harnesses=(checkpoint_fuzz oracle_file_fuzz experiment_config_fuzz train_config_fuzz mdp_json_fuzz
           replay_actions_fuzz demonstrations_raw_fuzz demonstrations_struct_fuzz)
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
# -O1 -g1 as in scripts/sanitized_build.sh: line numbers in the reports, without -O2 -g's build time
if [ ! -f "$build_dir/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DTHOR_BUILD_FUZZ=ON -DTHOR_SANITIZE=address,undefined -DTHOR_BUILD_TESTS=OFF -DTHOR_WITH_MUJOCO=OFF \
    -DTHOR_WERROR=ON "${launcher[@]}" >/dev/null
fi
cmake --build "$build_dir" -j"$(nproc)" --target "${harnesses[@]}"

# UBSan findings are errors, not just messages; leaks are checked at exit
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export ASAN_OPTIONS="detect_leaks=1"
if (($#)); then
  name="$1"
  shift
  work="$build_dir/corpus/$name"
  mkdir -p "$work" "$build_dir/crashes"
  exec "$build_dir/fuzz/$name" -artifact_prefix="$build_dir/crashes/$name-" "$@" "$work" "fuzz/corpus/$name"
fi

seconds="${THOR_FUZZ_SECONDS:-5}"
failed=()
for name in "${harnesses[@]}"; do
  log="$build_dir/$name.smoke.log"
  mkdir -p "$build_dir/crashes"
  # new inputs go to a scratch corpus, so the committed seeds stay as they are
  scratch="$build_dir/smoke/$name"
  rm -rf "$scratch" && mkdir -p "$scratch"
  # raw bytes as an HDF5 file crash libhdf5 1.10.8 itself within seconds (docs/fuzzing.md), which
  # the project cannot fix: CI runs that harness over its seeds only, without mutating them
  budget=(-max_total_time="$seconds")
  [ -n "${THOR_FUZZ_RUNS:-}" ] && budget=(-runs="$THOR_FUZZ_RUNS")
  [ "$name" = demonstrations_raw_fuzz ] && budget=(-runs=0)
  if "$build_dir/fuzz/$name" -seed=1 "${budget[@]}" -rss_limit_mb=2048 \
       -artifact_prefix="$build_dir/crashes/$name-" "$scratch" "fuzz/corpus/$name" >"$log" 2>&1; then
    echo "fuzz: $name: $(grep -E '^#[0-9]+.*(DONE|INITED|pulse|NEW|REDUCE)' "$log" | tail -1)"
  else
    echo "fuzz: $name FAILED (log $log):"
    grep -E 'ERROR|SUMMARY|Test unit written|runtime error' "$log" | head -5
    failed+=("$name")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz: ${#failed[@]} harness(es) failed: ${failed[*]}"
  exit 1
fi
budget_text="$seconds s"
[ -n "${THOR_FUZZ_RUNS:-}" ] && budget_text="$THOR_FUZZ_RUNS inputs"
echo "fuzz: ${#harnesses[@]} harnesses ran $budget_text each without a crash"
