#!/bin/bash
# One Hopper-v4 run (25000-step batches, 8 copies, 3 iterations, --profile) on 1 and 2 threads and 1 and 2
# MPI ranks, early (fresh policy) and late (started from the Figure 2d expert's policy.bin), alternated,
# REPEATS times, from the repository's root. PAUSE names other long runs of the machine by the start of their
# command line (e.g. /work/thor-pinned/): they are stopped (SIGSTOP) for the window and continued after it.
#   docs/results/hopper-threads/hopper_threads.sh BIN OUT [REPEATS] [PHASES]
set -u
bin=$1; out=$2; reps=${3:-2}; phases=${4:-early late}
expert=docs/results/fig2d-converged/oracle/expert/policy.bin
mkdir -p "$out"
pause() { if [ -n "${PAUSE:-}" ]; then pkill -STOP -f "^$PAUSE" || true; fi; }
resume() { if [ -n "${PAUSE:-}" ]; then pkill -CONT -f "^$PAUSE" || true; fi; }
trap resume EXIT
pause; sleep 2
uptime > "$out/uptime_start.txt"
for r in $(seq 1 "$reps"); do
  for phase in $phases; do
    init=(); [ $phase = late ] && init=(--init-policy "$expert")
    common=(train --env Hopper-v4 --algo trpo --iters 3 --batch 25000 --num-envs 8 --seed 0 --profile --quiet "${init[@]}")
    for mode in t1 t2 r1 r2; do
      d="$out/$phase-$mode-r$r"; rm -rf "$d"
      case $mode in
        t1) /usr/bin/time -f "%e %U %S" -o "$d.time" "$bin" "${common[@]}" --out "$d" 2> "$d.profile" ;;
        t2) /usr/bin/time -f "%e %U %S" -o "$d.time" "$bin" "${common[@]}" --threads 2 --out "$d" 2> "$d.profile" ;;
        r1) /usr/bin/time -f "%e %U %S" -o "$d.time" mpirun --allow-run-as-root --oversubscribe -np 1 "$bin" "${common[@]}" --out "$d" 2> "$d.profile" ;;
        r2) /usr/bin/time -f "%e %U %S" -o "$d.time" mpirun --allow-run-as-root --oversubscribe -np 2 "$bin" "${common[@]}" --out "$d" 2> "$d.profile" ;;
      esac
    done
  done
done
uptime > "$out/uptime_end.txt"
