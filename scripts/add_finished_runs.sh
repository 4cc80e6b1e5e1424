#!/usr/bin/env bash
# Stages the small files of a results directory's finished work for a commit, so that a long sweep
# can be committed as it goes and resumed on another machine: the oracle and its stamps, the expert's
# config and progress, the sweep plan and reports, and every run directory holding a summary.json
# (docs/results/.gitignore leaves out checkpoints, demonstrations and logs). Runs still going are left
# out: their partial progress.csv would be cleared on another machine, which has no state.json.
#   scripts/add_finished_runs.sh docs/results/fig1d [docs/results/fig1d-time ...]
set -euo pipefail
cd "$(dirname "$0")/.."
for dir in "$@"; do
  [ -d "$dir" ] || { echo "add_finished_runs: no directory $dir" >&2; exit 2; }
  [ -d "$dir/oracle" ] && git add "$dir/oracle"
  for f in "$dir"/sweep/*; do [ -f "$f" ] && git add "$f"; done
  staged=0
  for run in "$dir"/sweep/runs/*/; do
    [ -f "$run/summary.json" ] || continue
    git add "$run"
    staged=$((staged + 1))
  done
  echo "add_finished_runs: $dir: $staged finished runs staged"
done
