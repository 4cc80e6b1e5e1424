#!/usr/bin/env bash
# Figure 1's long sweeps, resumable on any machine from what is committed under docs/results, all from
# one pinned binary so that every panel comes from one commit whatever main has become.
#   scripts/fig1_sweeps.sh decide [fig1a fig1b fig1c fig1d]   # both oracle forms at 10 seeds (issue 13)
#   scripts/fig1_sweeps.sh final CONFIG...                    # e.g. fig1d: the chosen form at 25 seeds
#   scripts/fig1_sweeps.sh parity CONFIG...   # its learners in float32 (issue 14), into CONFIG-float32,
#                                             # from the float64 sweep's expert
# Environment: THOR_PIN (the pinned commit, default below), THOR_JOBS (runs at once, default 2),
# THOR_SEEDS (overrides the mode's seeds). Runs go under docs/results/<config name>/; commit finished
# ones as they come with scripts/add_finished_runs.sh. Afterwards, from this checkout's build:
#   ./build/thor reproduce configs/NAME.json --seeds N --out docs/results/NAME   # oracle check + report
#   ./build/thor compare-forms docs/results/A docs/results/B                    # after `decide`
#   ./build/thor compare-sweeps docs/results/NAME docs/results/NAME-float32 --out docs/results/NAME-float32/parity
set -euo pipefail
cd "$(dirname "$0")/.."
# de503cd (the defect fixes of [redesign]) plus only dense-kernel commits, with the same numbers: 7ad964c
# (10x faster on AVX2) and 3f38db1 (1.3-1.4x more; same progress.csv and policy.bin as 7ad964c on a
# committed 200-iteration SR-CartPole run and an Acrobot one)
pin=${THOR_PIN:-3f38db1}
jobs=${THOR_JOBS:-2}
mode=${1:-}
shift || true
case "$mode" in
  decide) seeds=${THOR_SEEDS:-10}; [ $# -gt 0 ] || set -- fig1a fig1b fig1c fig1d ;;
  final | parity) seeds=${THOR_SEEDS:-25}; [ $# -gt 0 ] || { echo "fig1_sweeps: $mode needs the chosen configs, e.g. fig1d" >&2; exit 2; } ;;
  *) echo "usage: scripts/fig1_sweeps.sh decide [FIG...] | final CONFIG... | parity CONFIG..." >&2; exit 2 ;;
esac
# the other oracle form of each figure, runnable under its own config name
alternative() {
  case "$1" in
    fig1a | fig1b) echo "$1-stationary" ;;
    fig1c | fig1d) echo "$1-time" ;;
    *) echo "fig1_sweeps: '$1' is not a Figure 1 panel (fig1a..fig1d)" >&2; exit 2 ;;
  esac
}
configs=()
for fig in "$@"; do
  if [ "$mode" = decide ]; then configs+=("$fig" "$(alternative "$fig")"); else configs+=("$fig"); fi
done
for name in "${configs[@]}"; do
  [ -f "configs/$name.json" ] || { echo "fig1_sweeps: no configs/$name.json" >&2; exit 2; }
done
bin=$(scripts/pinned_build.sh "$pin")
for name in "${configs[@]}"; do
  out="docs/results/$name"
  extra=()
  if [ "$mode" = parity ]; then
    # the float64 sweep's expert (the experts train in float64 either way), from which the pipeline
    # makes the same demonstrations and oracle again (their stamps name their directory, so they are
    # not copied): the sweeps differ in the learners' precision alone, and `thor compare-sweeps` lists
    # `oracle` among the differences if the oracles' bytes do not match
    [ -f "$out/oracle/expert/policy.bin" ] || { echo "fig1_sweeps: parity needs $out's expert (run final first)" >&2; exit 2; }
    out="docs/results/$name-float32"
    mkdir -p "$out/oracle"
    [ -d "$out/oracle/expert" ] || cp -r "docs/results/$name/oracle/expert" "docs/results/$name/oracle/expert.stamp.json" "$out/oracle/"
    extra=(--set precision=float32)
  fi
  echo "=== $out: $seeds seeds, $jobs at a time, $("$bin" --version), $(date -u +%FT%TZ)"
  # a config file of this checkout, not the pinned tree's, so that both forms' configs are main's
  nice -n 5 "$bin" reproduce "configs/$name.json" --seeds "$seeds" --jobs "$jobs" --out "$out" "${extra[@]}"
done
