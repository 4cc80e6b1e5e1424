"""thor.make_vec's cost per step against the C++ VectorEnv's (bench/envs_bench.cc BM_VectorStep: the same
16 cycled random action batches, one thread), measured in the same run: each repeat times the C++
benchmark (a subprocess, CPU time) and then every Python mode (CPU time), and the Python layer's cost is
the ratio of the two within the repeat. Prints the medians over the repeats.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/vector_env_bench.py --cpp build/bench/envs_bench

Modes: each autoreset mode (NextStep, the default, SameStep and Disabled) with copy=True (new arrays per
step, the default) and copy=False (the preallocated buffers, reused), the GIL released only for long
steps (release_gil=None, the default); and copy=False in the default mode with the GIL released always
or never. In the Disabled mode the loop resets the copies that ended with reset(options={"reset_mask":
...}) after the step, as a user of that mode must, and that reset is timed with the step. The C++
benchmark steps with its same-step autoreset in every case.
With --before DIR (a build/python directory of another commit), that package's make_vec is timed too,
in a child process, in every repeat: a before/after comparison within one run.
"""

import argparse
import json
import statistics
import os
import subprocess
import sys
import time

import numpy as np

import thor

MODES = [(f"{mode} copy={copy}", dict(autoreset_mode=mode, copy=copy))
         for mode in ("NextStep", "SameStep", "Disabled") for copy in (True, False)]
MODES += [("NextStep copy=False release_gil=True", dict(copy=False, release_gil=True)),
          ("NextStep copy=False release_gil=False", dict(copy=False, release_gil=False))]


def python_us_per_step(env_id, num_envs, steps, threads, settings):
    """CPU microseconds per thor.make_vec step, as BM_VectorStep steps the C++ VectorEnv."""
    venv = thor.make_vec(env_id, num_envs, threads=threads, seed=2, **settings)
    rng = np.random.default_rng(1)
    actions = [rng.integers(venv.single_action_space.n, size=num_envs) for _ in range(16)]
    venv.reset()
    step = venv.step
    disabled = settings.get("autoreset_mode") == "Disabled"
    start = time.process_time()  # CPU time, as the C++ benchmark reports (robust to a loaded machine)
    if disabled:
        reset = venv.reset
        for t in range(steps):
            _, _, terminated, truncated, _ = step(actions[t & 15])
            ended = terminated | truncated
            if ended.any():
                reset(options={"reset_mask": ended})
    else:
        for t in range(steps):
            step(actions[t & 15])
    return (time.process_time() - start) / steps * 1e6


def cpp_us_per_step(cpp, task, num_envs, min_time):
    """CPU microseconds per VectorEnv step from one run of BM_VectorStep."""
    name = f"BM_VectorStep/{task}/envs:{num_envs}/threads:1"
    out = subprocess.run([cpp, f"--benchmark_filter={name}$", f"--benchmark_min_time={min_time}",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    (bench,) = [b for b in json.loads(out)["benchmarks"] if b["name"] == name]
    assert bench["time_unit"] == "ns", bench
    return bench["cpu_time"] / 1e3


def before_us_per_step(before, env_id, num_envs, steps):
    """python_us_per_step with the package in `before` (its make_vec with its own defaults)."""
    env = dict(os.environ, PYTHONPATH=before)
    out = subprocess.run([sys.executable, __file__, "--child", env_id, "--envs", str(num_envs), "--steps", str(steps)],
                         check=True, capture_output=True, text=True, env=env).stdout
    return float(out)


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--child":  # one timing with the package on PYTHONPATH
        c = argparse.ArgumentParser()
        c.add_argument("--child")
        c.add_argument("--envs", type=int)
        c.add_argument("--steps", type=int)
        ca = c.parse_args()
        print(python_us_per_step(ca.child, ca.envs, ca.steps, 1, {}))
        return
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--before", help="build/python directory of the commit to compare against")
    p.add_argument("--cpp", default="build/bench/envs_bench", help="the envs_bench binary (THOR_BUILD_BENCH=ON)")
    p.add_argument("--envs", type=int, default=64)
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=15)
    p.add_argument("--min-time", type=float, default=0.3, help="--benchmark_min_time of each C++ run (s)")
    p.add_argument("--tasks", default="CartPole-v1,Acrobot-v1")
    a = p.parse_args()
    print(f"{a.envs} copies, 1 thread, {a.repeats} repeats of {a.steps} Python steps; CPU time; medians\n")
    print("| task | mode | C++ us/step | Python us/step | Python / C++ (median of per-repeat ratios) |")
    print("|---|---|---|---|---|")
    for env_id in a.tasks.split(","):
        task = env_id.split("-")[0]
        modes = ([("before", None)] if a.before else []) + MODES
        cpp, py, ratio = [], {m: [] for m, _ in modes}, {m: [] for m, _ in modes}
        for _ in range(a.repeats):
            c = cpp_us_per_step(a.cpp, task, a.envs, a.min_time)
            cpp.append(c)
            if a.before:
                t = before_us_per_step(a.before, env_id, a.envs, a.steps)
                py["before"].append(t)
                ratio["before"].append(t / c)
            for mode, settings in MODES:
                t = python_us_per_step(env_id, a.envs, a.steps, 1, settings)
                py[mode].append(t)
                ratio[mode].append(t / c)
        for mode, _ in modes:
            print(f"| {env_id} | {mode} | {statistics.median(cpp):.2f} | {statistics.median(py[mode]):.2f} | "
                  f"{statistics.median(ratio[mode]):.3f} (IQR {np.percentile(ratio[mode], 25):.3f}-"
                  f"{np.percentile(ratio[mode], 75):.3f}) |")


if __name__ == "__main__":
    main()
