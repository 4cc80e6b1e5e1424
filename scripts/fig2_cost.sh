#!/usr/bin/env bash
# Measures the cost of Figure 2 (`thor cost`, exp/iteration_cost.h) in one measurement window per group
# of tasks, then joins the windows into one report:
#   scripts/fig2_cost.sh [OUT] [PAUSE_PATTERN]     default docs/results/fig2-cost, no pausing
# PAUSE_PATTERN names long-running processes of this machine by the start of their command line (an
# executable path: `pgrep -f "^PATTERN"`, so this script and `thor cost`, whose arguments hold it, never
# match) to stop (SIGSTOP) for each window and continue (SIGCONT) right after it, even when the
# measurement fails; what else ran is recorded in the report (`--load`) and in windows/*.load. Extra `thor cost` flags go in THOR_COST_FLAGS.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-docs/results/fig2-cost}"
pause="${2:-}"
thor=./build/thor
mkdir -p "$out/windows"

sampler=""
resume() { if [ -n "$pause" ]; then pkill -CONT -f "^$pause" || true; fi; }
cleanup() {
  resume
  if [ -n "$sampler" ]; then kill "$sampler" 2>/dev/null || true; fi
}
trap cleanup EXIT INT TERM

# the other busy processes (over 5% of CPU over their lifetime) during a window, one line
others() {
  ps -eo pcpu=,stat=,args= --sort=-pcpu |
    awk '$0 !~ /thor cost|ps -eo/ && $1 > 5 {printf "%s%% %s %s %s; ", $1, $2, $3, $4}' | head -c 600 || true
}

# windows of under 10 minutes each on this machine (2 cores, no AVX-512): Hopper and Swimmer one
# precision at a time (the bare stepping measured once per task)
windows=("fig2d --precision float64" "fig2d --precision float32 --bare-steps 0"
         "fig2c --precision float64" "fig2c --precision float32 --bare-steps 0" "fig2b fig2a")
files=()
for i in "${!windows[@]}"; do
  group="${windows[$i]}"
  name="window$i"
  if [ -n "$pause" ]; then pkill -STOP -f "^$pause" || true; fi
  sleep 2
  before="$(others)"
  start=$(date +%s)
  # what else ran, every 15 s
  (while true; do echo "$(date +%T) $(others)"; sleep 15; done) > "$out/windows/$name.load" &
  sampler=$!
  # shellcheck disable=SC2086
  "$thor" cost $group ${THOR_COST_FLAGS:-} --load "paused: ${pause:-nothing}; busy at the start: ${before:-nothing}" \
    --out "$out/windows/$name" | tee "$out/windows/$name.log"
  kill "$sampler"
  sampler=""
  resume
  echo "fig2_cost: window '$group' took $(( $(date +%s) - start )) s" | tee -a "$out/windows/$name.log"
  files+=(--merge "$out/windows/$name/cost.json")
  sleep 20  # let the paused processes run between windows
done
"$thor" cost "${files[@]}" --out "$out" > "$out/windows/merge.log"
echo "fig2_cost: wrote $out/cost.md and $out/cost.json"
