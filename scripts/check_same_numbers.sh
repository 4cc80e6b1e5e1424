#!/usr/bin/env bash
# Does a binary give the same numbers as the committed runs it is meant to continue? Runs each run
# directory's config.json again with BIN and compares its progress.csv with the committed one,
# every column but the wall time; prints one line per run and exits 1 when any differs. A sweep
# extended with another commit's binary (e.g. Figure 1's seeds 10-24 at the pin, seeds 0-9 before it)
# is one set of numbers only if this holds. A run made on other vector instructions than this machine's
# (its config.json's vector_isa) differs in the last bits and then parts: another sample, not a defect.
# --restore also gives a run that has lost its checkpoint (committed runs carry none, and a fresh
# machine has none) the policy.bin of the rerun, when and only when the numbers are the same: a
# figure's oracle check reads the expert's and the learners' final policies, so a report made on
# another machine than the runs' rests on the same policies, not retrained look-alikes.
#   scripts/check_same_numbers.sh BIN RUN_DIR...   # from the repository's root (oracle paths are relative)
#   scripts/check_same_numbers.sh --restore BIN docs/results/fig2c/oracle/expert RUN_DIR...
set -euo pipefail
cd "$(dirname "$0")/.."
restore=0
if [ "${1:-}" = --restore ]; then restore=1; shift; fi
[ $# -ge 2 ] || { echo "usage: scripts/check_same_numbers.sh [--restore] BIN RUN_DIR..." >&2; exit 2; }
bin=$1
shift
[ -x "$bin" ] || { echo "check_same_numbers: '$bin' is not an executable" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# progress.csv without its time/wall_s column
numbers() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "time/wall_s") drop = i }
           { line = ""; for (i = 1; i <= NF; i++) if (i != drop) line = line (line == "" ? "" : ",") $i; print line }' "$1"
}
status=0
for run in "$@"; do
  run=${run%/}
  for f in config.json progress.csv summary.json; do
    [ -f "$run/$f" ] || { echo "check_same_numbers: $run has no $f (not a finished run)" >&2; exit 2; }
  done
  was=$(sed -n 's/.*"commit": "\([0-9a-f]\{7\}\).*/\1/p' "$run/summary.json" | head -1)
  # the same commit on other vector instructions gives other last bits, and the trajectories part
  isa=$(sed -n 's/.*"vector_isa": "\([^"]*\)".*/\1/p' "$run/config.json" | head -1)
  was="$was, ${isa:-vector ISA unrecorded}"
  out="$tmp/$(basename "$run")"
  "$bin" train --config "$run/config.json" --out "$out" --quiet > "$out.log" 2>&1 ||
    { echo "check_same_numbers: $bin failed on $run:" >&2; cat "$out.log" >&2; exit 2; }
  if cmp -s <(numbers "$run/progress.csv") <(numbers "$out/progress.csv"); then
    restored=""
    if [ $restore = 1 ] && [ ! -f "$run/policy.bin" ]; then
      # through a temporary name in the run directory, so that no half-copied checkpoint is ever read
      cp "$out/policy.bin" "$run/policy.bin.tmp.$$" && mv "$run/policy.bin.tmp.$$" "$run/policy.bin"
      restored="; policy.bin restored"
    fi
    echo "same      $run ($was; $(($(wc -l < "$run/progress.csv") - 1)) iterations$restored)"
  else
    echo "DIFFERENT $run ($was)$([ $restore = 1 ] && echo ', nothing restored'): first differing row $(cmp <(numbers "$run/progress.csv") <(numbers "$out/progress.csv") | sed 's/.*line //')"
    status=1
  fi
done
exit $status
