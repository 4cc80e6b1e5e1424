"""sb3-contrib's TRPO against THOR-cpp's, per training iteration on CartPole-v1
(docs/benchmarks.md §3).

Each side runs its library's default TRPO at the same batch (about 5000 steps, one env copy) and the
same networks (tanh, hidden x hidden for policy and critic), on one thread. Repeats alternate the two
sides (sb3, thor, sb3, thor, ...) because a shared machine's speed drifts; the ratio is taken within
each repeat, and the tables give medians with the [min, max] over repeats.

    PYTHONPATH=<dir with stable_baselines3, sb3_contrib, gymnasium> /usr/bin/python3 \
        python/bench/sb3_trpo_compare.py --trpo-bench build-bench/bench/trpo_bench [--thor build/thor]

- sb3: one learn() of --iterations iterations of TRPO("MlpPolicy", "CartPole-v1", n_steps=5000) with
  policy_kwargs net_arch pi=vf=[hidden, hidden], device cpu, torch.set_num_threads(1); an iteration is
  the time between the starts of two rollouts (rollout, then train()); the first is a warm-up and is
  dropped. CPU time is the process's (time.process_time), wall time time.perf_counter.
- thor: trpo_bench's BM_TrpoIteration (whole episodes up to at least 5000 steps, after 3 warm-up
  iterations) in float32 and float64, CPU time as Google Benchmark reports it.
The rollout column is CPU time for sb3 and wall time (the phase timer) for thor.
- whole processes (with --thor): each side as a fresh process training --whole-steps steps from its start,
  imports and set-up included, at the same batch and networks: sb3 `TRPO(...).learn(total_timesteps=N)`
  in `python3 -c`, thor `thor train --env CartPole-v1 --algo trpo --iters ceil(N / n_steps)` in float32;
  wall time around the process, CPU time from the children's rusage (user + system); steps are those each
  side trained on (sb3: N; thor: its progress.csv's env steps, whole episodes overshooting each batch).

Needs stable_baselines3, sb3_contrib, gymnasium and torch, which the project does not install; this
script is not part of the test suite. It exits with status 2, naming the module, when one is missing.
"""

import argparse
import csv
import importlib
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import warnings

NEEDED = ["torch", "gymnasium", "stable_baselines3", "sb3_contrib"]


def require_modules():
    """The needed modules, imported, or exit 2 with the name of the first one missing."""
    modules = {}
    for name in NEEDED:
        try:
            modules[name] = importlib.import_module(name)
        except ImportError as e:
            print(f"sb3_trpo_compare: cannot import {name} ({e}); this benchmark needs "
                  f"{', '.join(NEEDED)} (not project dependencies), e.g. on PYTHONPATH", file=sys.stderr)
            sys.exit(2)
    return modules


def loaded_blas():
    """The BLAS libraries mapped into this process (torch's matrix products go through one)."""
    try:
        with open("/proc/self/maps") as f:
            paths = sorted({line.split()[-1] for line in f if "blas" in line.split()[-1].lower()})
    except OSError:
        return "unknown"
    return ", ".join(paths) or "none found"


def sb3_iterations(hidden, n_steps, iterations, seed):
    """[(steps, cpu_s, wall_s, rollout_cpu_s)] of each timed sb3-contrib TRPO iteration."""
    import gymnasium
    from sb3_contrib import TRPO
    from stable_baselines3.common.callbacks import BaseCallback

    class Clock(BaseCallback):
        """CPU and wall time at the start and end of every rollout."""

        def __init__(self):
            super().__init__()
            self.starts, self.ends = [], []

        def _on_rollout_start(self):
            self.starts.append((time.process_time(), time.perf_counter()))

        def _on_rollout_end(self):
            self.ends.append(time.process_time())

        def _on_step(self):
            return True

    # n_steps is not a multiple of the default mini-batch (128): the critic's last mini-batch is short
    warnings.filterwarnings("ignore", message="You have specified a mini-batch size")
    env = gymnasium.make("CartPole-v1")
    model = TRPO("MlpPolicy", env, n_steps=n_steps, seed=seed, device="cpu",
                 policy_kwargs=dict(net_arch=dict(pi=[hidden, hidden], vf=[hidden, hidden])))
    clock = Clock()
    model.learn(total_timesteps=n_steps * iterations, callback=clock)
    marks = clock.starts + [(time.process_time(), time.perf_counter())]
    rows = []
    for i in range(1, iterations):  # iteration 0 is the warm-up
        (c0, w0), (c1, w1) = marks[i], marks[i + 1]
        rows.append((n_steps, c1 - c0, w1 - w0, clock.ends[i] - c0))
    return rows


def thor_iterations(trpo_bench, hidden, min_time):
    """{float32: (steps, cpu_s, wall_s, rollout_wall_s)} per iteration, from one trpo_bench run."""
    pattern = f"BM_TrpoIteration/hidden:{hidden}/num_envs:1/float32:[01]/"
    out = subprocess.run([trpo_bench, f"--benchmark_filter={pattern}", f"--benchmark_min_time={min_time}",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    result = {}
    for b in json.loads(out)["benchmarks"]:
        assert b["time_unit"] == "ms", b
        result[b["name"].split("/float32:")[1][0] == "1"] = (
            b["steps_per_iter"], b["cpu_time"] / 1e3, b["real_time"] / 1e3, b["rollout_ms"] / 1e3)
    if len(result) != 2:
        sys.exit(f"sb3_trpo_compare: {trpo_bench} has no 1-copy {hidden}-{hidden} BM_TrpoIteration in both precisions")
    return result


SB3_PROCESS = """
import sys, warnings
import torch
torch.set_num_threads(1)
import gymnasium
from sb3_contrib import TRPO
warnings.filterwarnings("ignore", message="You have specified a mini-batch size")
hidden, n_steps, total, seed = (int(v) for v in sys.argv[1:5])
model = TRPO("MlpPolicy", gymnasium.make("CartPole-v1"), n_steps=n_steps, seed=seed, device="cpu",
             policy_kwargs=dict(net_arch=dict(pi=[hidden, hidden], vf=[hidden, hidden])))
model.learn(total_timesteps=total)
"""


def timed_process(args):
    """(cpu_s, wall_s) of one child process run to its end; exits naming the command when it fails."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(args, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        sys.exit(f"sb3_trpo_compare: {' '.join(args[:3])} ... failed ({done.returncode}): {done.stderr[-500:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def sb3_process(hidden, n_steps, total, seed):
    """(steps, cpu_s, wall_s) of a fresh sb3-contrib process training `total` steps."""
    cpu, wall = timed_process([sys.executable, "-c", SB3_PROCESS, str(hidden), str(n_steps), str(total), str(seed)])
    return total, cpu, wall


def thor_process(thor, hidden, n_steps, total, seed):
    """(steps, cpu_s, wall_s) of a fresh `thor train` process training at least `total` steps."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        cpu, wall = timed_process([thor, "train", "--env", "CartPole-v1", "--algo", "trpo",
                                   "--iters", str(-(-total // n_steps)), "--batch", str(n_steps),
                                   "--hidden", f"{hidden},{hidden}", "--set", "precision=float32",
                                   "--seed", str(seed), "--quiet", "--out", out])
        with open(os.path.join(out, "progress.csv")) as f:
            steps = int(float(list(csv.DictReader(f))[-1]["time/env_steps"]))
    return steps, cpu, wall


def spread(values, fmt):
    """The median and [min, max] of values, formatted."""
    return f"{statistics.median(values):{fmt}} [{min(values):{fmt}}, {max(values):{fmt}}]"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trpo-bench", required=True, help="the trpo_bench binary (THOR_BUILD_BENCH=ON)")
    p.add_argument("--hidden", default="32", help="comma-separated hidden widths, e.g. 32,64")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--iterations", type=int, default=6, help="sb3 iterations per repeat, the first dropped")
    p.add_argument("--n-steps", type=int, default=5000, help="sb3 steps per iteration (one env copy)")
    p.add_argument("--min-time", type=float, default=0.5, help="trpo_bench's --benchmark_min_time (s)")
    p.add_argument("--thor", help="the thor binary: also time whole processes of each side")
    p.add_argument("--whole-steps", type=int, default=100000, help="steps each whole process trains")
    a = p.parse_args()
    modules = require_modules()
    modules["torch"].set_num_threads(1)
    hiddens = [int(h) for h in a.hidden.split(",")]

    # repeats alternate the sides; each side's figure per repeat is the mean over its timed iterations
    sb3 = {h: [] for h in hiddens}                       # [(steps/cpu s, steps/wall s, cpu s, wall s, rollout cpu s)]
    thor = {(h, f32): [] for h in hiddens for f32 in (True, False)}
    whole = {(side, h): [] for side in ("sb3", "thor") for h in hiddens}   # [(steps/cpu s, steps/wall s, cpu s, wall s)]
    for r in range(a.repeats):
        for h in hiddens:
            rows = sb3_iterations(h, a.n_steps, a.iterations, seed=r)
            steps, cpu, wall, rollout = (sum(col) / len(rows) for col in zip(*rows))
            sb3[h].append((steps / cpu, steps / wall, cpu, wall, rollout))
            for f32, (steps, cpu, wall, rollout) in thor_iterations(a.trpo_bench, h, a.min_time).items():
                thor[(h, f32)].append((steps / cpu, steps / wall, cpu, wall, rollout))
            if a.thor:
                for side, run in (("sb3", lambda: sb3_process(h, a.n_steps, a.whole_steps, r)),
                                  ("thor", lambda: thor_process(a.thor, h, a.n_steps, a.whole_steps, r))):
                    steps, cpu, wall = run()
                    whole[(side, h)].append((steps / cpu, steps / wall, cpu, wall))
        print(f"repeat {r + 1}/{a.repeats} done", file=sys.stderr)

    versions = ", ".join(f"{n} {modules[n].__version__}" for n in NEEDED)
    print(f"CartPole-v1, one env copy, one thread; {versions}; BLAS {loaded_blas()}")
    print(f"{a.repeats} alternating repeats; sb3: {a.iterations - 1} timed iterations of n_steps={a.n_steps} "
          f"per repeat; thor: trpo_bench --benchmark_min_time={a.min_time}; median [min, max] over repeats\n")
    print("| library | networks | precision | CPU s / iteration | wall s / iteration | of which rollout s | "
          "steps / s of training (CPU) | steps / s (wall) |")
    print("|---|---|---|---|---|---|---|---|")
    table = [("sb3-contrib TRPO", h, "float32", sb3[h]) for h in hiddens]
    table += [("THOR-cpp TRPO", h, "float32" if f32 else "float64", thor[(h, f32)])
              for h in hiddens for f32 in (True, False)]
    for name, h, precision, runs in table:
        rate, wall_rate, cpu, wall, rollout = zip(*runs)
        print(f"| {name} | {h}-{h} | {precision} | {spread(cpu, '.4f')} | {spread(wall, '.4f')} | "
              f"{statistics.median(rollout):.4f} | {spread(rate, ',.0f')} | {spread(wall_rate, ',.0f')} |")
    print("\n| networks | THOR-cpp precision | THOR-cpp / sb3 steps/s (CPU) | THOR-cpp / sb3 steps/s (wall) |")
    print("|---|---|---|---|")
    for h in hiddens:
        for f32 in (True, False):
            pairs = list(zip(thor[(h, f32)], sb3[h]))
            cpu_ratio = [t[0] / s[0] for t, s in pairs]
            wall_ratio = [t[1] / s[1] for t, s in pairs]
            print(f"| {h}-{h} | {'float32' if f32 else 'float64'} | {spread(cpu_ratio, '.1f')} | "
                  f"{spread(wall_ratio, '.1f')} |")
    if not a.thor:
        return
    print(f"\nWhole processes training {a.whole_steps} steps (start-up included), float32, alternating "
          f"within each repeat:\n")
    print("| networks | library | CPU s | wall s | steps / s (CPU) | steps / s (wall) |")
    print("|---|---|---|---|---|---|")
    for h in hiddens:
        for side, name in (("sb3", "sb3-contrib TRPO"), ("thor", "THOR-cpp TRPO")):
            rate, wall_rate, cpu, wall = zip(*whole[(side, h)])
            print(f"| {h}-{h} | {name} | {spread(cpu, '.2f')} | {spread(wall, '.2f')} | "
                  f"{spread(rate, ',.0f')} | {spread(wall_rate, ',.0f')} |")
    print("\n| networks | THOR-cpp / sb3 steps/s (CPU) | THOR-cpp / sb3 steps/s (wall) |")
    print("|---|---|---|")
    for h in hiddens:
        pairs = list(zip(whole[("thor", h)], whole[("sb3", h)]))
        print(f"| {h}-{h} | {spread([t[0] / s[0] for t, s in pairs], '.1f')} | "
              f"{spread([t[1] / s[1] for t, s in pairs], '.1f')} |")


if __name__ == "__main__":
    main()
