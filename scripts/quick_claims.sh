#!/usr/bin/env bash
# Runs a figure's quick version at 5 seed offsets (0, 100, ..., 400: the expert's seed and the runs'
# move together, so each is a new expert, oracle and 3 learner seeds) and decides the paper's claims on
# each: how often THOR with one truncated k learns faster than TRPO-GAE and ends better than AggreVaTeD.
#   scripts/quick_claims.sh [FIGURE] [OUT]     default fig1b, results/quick-claims
# THOR_BIN names the binary (default ./build/thor; a copy keeps a rebuild from changing it mid-way).
set -euo pipefail
cd "$(dirname "$0")/.."
figure="${1:-fig1b}"
out="${2:-results/quick-claims}"
thor=${THOR_BIN:-./build/thor}
dirs=()
for offset in 0 100 200 300 400; do
  dir="$out/$figure-offset$offset"
  mkdir -p "$out"
  "$thor" reproduce "$figure" --quick --seed-offset "$offset" --out "$dir" > "$dir.log" 2>&1 ||
    { echo "quick_claims: $figure at offset $offset failed, see $dir.log" >&2; exit 1; }
  dirs+=("$dir")
done
"$thor" claims "${dirs[@]}"
