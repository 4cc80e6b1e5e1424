# Sourced by scripts/sanitize.sh and scripts/tsan.sh: configures (once) and builds the test suite with
# sanitizers.
#   sanitized_build DIR SANITIZERS MPI     e.g. sanitized_build build-asan address,undefined ON
# -O1 -g1: line numbers in the reports without -O2 -g's variable tracking, which made the build 5x
# slower (policy_search.cc alone: 198 s of CPU at -O2 -g, 38 s at -O1 -g0)
sanitized_build() {
  local build_dir="$1" sanitizers="$2" mpi="$3"
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  if [ ! -f "$build_dir/build.ninja" ]; then
    cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
      -DTHOR_SANITIZE="$sanitizers" -DTHOR_WERROR=ON -DTHOR_MPI="$mpi" "${launcher[@]}" >/dev/null
  fi
  cmake --build "$build_dir" -j"$(nproc)"
}
