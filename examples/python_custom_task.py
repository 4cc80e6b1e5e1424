"""A user's own task in pure Python, trained by thor.train with TRPO-GAE and with THOR, whose oracle is
fitted from the task's own expert demonstrations. No edit of the project, no Gymnasium needed (a
gymnasium.Env subclass works the same way).

    PYTHONPATH=build/python /usr/bin/python3 examples/python_custom_task.py [--iterations 20] [--seeds 3]

The task (LongWalk): position x in [-1, 1], start x ~ U(-1, -0.8); actions 0 / 1 move by -0.05 / +0.05;
reward +1 on reaching x = 1 (terminated) and 0 otherwise; time limit H = 100. A random walk almost
never gets there (it needs 36+ net steps right), so the reward is sparse; the expert always goes right.
"""

import argparse

import numpy as np

import thor

try:
    import gymnasium
    from gymnasium import spaces
except ImportError:
    gymnasium = None
    from thor import spaces


class Spec:
    id = "LongWalk-v0"
    max_episode_steps = 100


class LongWalk(gymnasium.Env if gymnasium else object):
    def __init__(self):
        self.observation_space = spaces.Box(np.array([-1.0], np.float32), np.array([1.0], np.float32),
                                            dtype=np.float32)
        self.action_space = spaces.Discrete(2)
        self.spec = Spec()
        self._rng = np.random.default_rng(0)
        self._x = 0.0

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self._x = float(self._rng.uniform(-1.0, -0.8))
        return np.array([self._x], np.float32), {}

    def step(self, action):
        self._x = min(1.0, max(-1.0, self._x + (0.05 if int(action) == 1 else -0.05)))
        reached = self._x >= 1.0 - 1e-9
        return np.array([self._x], np.float32), float(reached), reached, False, {}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--iterations", type=int, default=20)
    p.add_argument("--batch", type=int, default=2000)
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--k", type=int, default=10)
    p.add_argument("--out", default="runs/python_custom_task")
    a = p.parse_args()

    # the oracle: demonstrations of the expert (always right), then the TD fit of `thor oracle`
    demos = thor.record_demos(LongWalk(), lambda obs: 1, episodes=40, seed=1000)
    oracle, report = thor.fit_oracle(demos, discount=0.995)
    print(f"oracle: {len(demos['episodes'])} expert episodes, held-out R^2 {report['holdout_accuracy']['r2']:.3f}")

    curves = {}
    for name, settings in [("trpo", dict(algo="trpo")), (f"thor k={a.k}", dict(algo="thor", k=a.k, oracle=oracle))]:
        runs = []
        for seed in range(a.seeds):
            r = thor.train(LongWalk, seed=seed, iterations=a.iterations, timesteps_per_batch=a.batch, num_envs=4,
                           out_dir=f"{a.out}/{name.replace(' ', '_').replace('=', '')}_s{seed}", **settings)
            runs.append(r.curve["rollout/ep_reward_mean"])
        curves[name] = np.array(runs)
    print("iteration  " + "  ".join(f"{n:>22}" for n in curves))
    for it in range(a.iterations):
        cells = [f"{c[:, it].mean():10.3f} +- {c[:, it].std():7.3f}" for c in curves.values()]
        print(f"{it:9d}  " + "  ".join(f"{x:>22}" for x in cells))


if __name__ == "__main__":
    main()
