"""thor.make_vec steps per second, to set against the C++ VectorEnv (bench/envs_bench.cc BM_VectorStep:
the same 16 cycled random action batches, one thread). Prints the median of --repeats timings.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/vector_env_bench.py --envs 64
    build/bench/envs_bench --benchmark_filter='BM_VectorStep/(CartPole|Acrobot)/envs:64/threads:1' \
        --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
"""

import argparse
import statistics
import time

import numpy as np

import thor


def steps_per_second(env_id, num_envs, steps, threads):
    venv = thor.make_vec(env_id, num_envs, threads=threads, seed=2)
    rng = np.random.default_rng(1)
    actions = [rng.integers(venv.single_action_space.n, size=num_envs) for _ in range(16)]
    venv.reset()
    step = venv.step
    start = time.process_time()  # CPU time, as the C++ benchmark reports (robust to a loaded machine)
    for t in range(steps):
        step(actions[t & 15])
    return num_envs * steps / (time.process_time() - start)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--envs", type=int, default=64)
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--tasks", default="CartPole-v1,Acrobot-v1")
    a = p.parse_args()
    for env_id in a.tasks.split(","):
        rates = [steps_per_second(env_id, a.envs, a.steps, a.threads) for _ in range(a.repeats)]
        print(f"{env_id} envs={a.envs} threads={a.threads}: median {statistics.median(rates) / 1e6:.3f} M steps/s "
              f"(min {min(rates) / 1e6:.3f}, max {max(rates) / 1e6:.3f}, {a.repeats} x {a.steps} steps)")


if __name__ == "__main__":
    main()
