#!/usr/bin/env bash
# The figures' long sweeps, resumable on any machine from what is committed under docs/results, all
# from one pinned binary so that every panel comes from one commit whatever main has become.
#   scripts/sweeps.sh decide FIG...    # both oracle forms at 10 seeds (docs/method.md §8.3): FIG and its alternative,
#                                      # configs/FIG-time.json or configs/FIG-stationary.json
#   scripts/sweeps.sh final CONFIG...  # e.g. fig1d: the chosen form at 25 seeds
#   scripts/sweeps.sh parity CONFIG... # its learners in float32 (docs/reproducibility.md §3), into CONFIG-float32,
#                                      # from the float64 sweep's expert
# Environment: THOR_PIN (the pinned commit, default below), THOR_JOBS (runs at once, default 2),
# THOR_SEEDS (overrides the mode's seeds), THOR_PIN_ISA (scripts/pinned_build.sh: avx2 on an AVX-512
# machine to resume a sweep begun on an AVX2 one with its numbers), THOR_MIXED_ISA=1 (resume with another
# arithmetic anyway: the new runs are other samples of the experiment, not the same numbers). Runs go
# under docs/results/<config name>/; commit finished ones as they come with scripts/add_finished_runs.sh.
# Afterwards, from this checkout's build:
#   ./build/thor reproduce configs/NAME.json --seeds N --out docs/results/NAME   # oracle check + report
#   ./build/thor compare-forms docs/results/A docs/results/B                    # after `decide`
#   ./build/thor compare-sweeps docs/results/NAME docs/results/NAME-float32 --out docs/results/NAME-float32/parity
set -euo pipefail
cd "$(dirname "$0")/.."
# de503cd (the defect fixes of [redesign]) plus only dense-kernel commits, with the same numbers: 7ad964c
# (10x faster on AVX2) and 3f38db1 (1.3-1.4x more; same progress.csv and policy.bin as 7ad964c on a
# committed 200-iteration SR-CartPole run and an Acrobot one; scripts/check_same_numbers.sh checks more).
# Figure 1 ran at 3f38db1 (THOR_PIN=3f38db1). Figure 2 runs at a6f2737, which adds the critic options
# that Figure 2's sparse panels state and gives 3f38db1's numbers on every config without them
# (check_same_numbers: "same" on a committed float32 SR-CartPole run).
pin=${THOR_PIN:-a6f2737}
jobs=${THOR_JOBS:-2}
mode=${1:-}
shift || true
usage="usage: scripts/sweeps.sh decide FIG... | final CONFIG... | parity CONFIG..."
case "$mode" in
  decide) seeds=${THOR_SEEDS:-10} ;;
  final | parity) seeds=${THOR_SEEDS:-25} ;;
  *) echo "$usage" >&2; exit 2 ;;
esac
[ $# -gt 0 ] || { echo "sweeps: $mode needs the figures' configs, e.g. fig1d; $usage" >&2; exit 2; }
configs=()
for fig in "$@"; do
  configs+=("$fig")
  [ "$mode" = decide ] || continue
  # the figure's other oracle form, runnable under its own config name
  alternative=""
  for form in time stationary; do [ -f "configs/$fig-$form.json" ] && alternative="$fig-$form"; done
  [ -n "$alternative" ] || { echo "sweeps: '$fig' has no other oracle form to decide against (no configs/$fig-time.json or configs/$fig-stationary.json)" >&2; exit 2; }
  configs+=("$alternative")
done
for name in "${configs[@]}"; do
  [ -f "configs/$name.json" ] || { echo "sweeps: no configs/$name.json" >&2; exit 2; }
done
bin=$(scripts/pinned_build.sh "$pin")
# the arithmetic the binary computes in, as its run directories record it (a one-step run)
isa_of() { sed -n 's/^ *"vector_isa": "\(.*\)",*$/\1/p' "$@" 2>/dev/null || true; }
probe=$(mktemp -d)
"$bin" train --env CartPole-v1 --iters 1 --batch 1 --quiet --out "$probe/run" >/dev/null
isa=$(isa_of "$probe/run/config.json")
rm -rf "$probe"
for name in "${configs[@]}"; do
  others=$(isa_of "docs/results/$name"/oracle/expert/config.json "docs/results/$name"/sweep/runs/*/config.json |
    sort -u | grep -vx "$isa" || true)
  if [ -n "$others" ] && [ "${THOR_MIXED_ISA:-0}" != 1 ]; then
    echo "sweeps: docs/results/$name holds runs computed with $(echo $others) and $bin computes with $isa;" \
      "resume with THOR_PIN_ISA=avx2 for an AVX2 sweep on an AVX-512 machine, or THOR_MIXED_ISA=1 to mix" >&2
    exit 2
  fi
done
for name in "${configs[@]}"; do
  out="docs/results/$name"
  extra=()
  if [ "$mode" = parity ]; then
    # the float64 sweep's expert (the experts train in float64 either way), from which the pipeline
    # makes the same demonstrations and oracle again (their stamps name their directory, so they are
    # not copied): the sweeps differ in the learners' precision alone, and `thor compare-sweeps` lists
    # `oracle` among the differences if the oracles' bytes do not match
    [ -f "$out/oracle/expert/policy.bin" ] || { echo "sweeps: parity needs $out's expert (run final first)" >&2; exit 2; }
    out="docs/results/$name-float32"
    mkdir -p "$out/oracle"
    [ -d "$out/oracle/expert" ] || cp -r "docs/results/$name/oracle/expert" "docs/results/$name/oracle/expert.stamp.json" "$out/oracle/"
    extra=(--set precision=float32)
  fi
  echo "=== $out: $seeds seeds, $jobs at a time, $("$bin" --version), $(date -u +%FT%TZ)"
  # a config file of this checkout, not the pinned tree's, so that both forms' configs are main's
  nice -n 5 "$bin" reproduce "configs/$name.json" --seeds "$seeds" --jobs "$jobs" --out "$out" "${extra[@]}"
done
