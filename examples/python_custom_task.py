"""A user's own task in pure Python, trained by thor.train with TRPO-GAE, THOR and AggreVaTeD (THOR at
k = 1), where THOR's oracle is fitted from the task's own expert demonstrations. No edit of the project,
no Gymnasium needed (with Gymnasium installed, LongWalk is a gymnasium.Env and works the same way).

    PYTHONPATH=build/python /usr/bin/python3 examples/python_custom_task.py [--seeds 5] [--markdown F]

The task (LongWalk-v1): a walk on x in [-1, 1] with a key. Start x ~ U(0.9, 1) without the key;
actions 0 / 1 move by -0.025 / +0.025 (clipped to [-1, 1]); reaching x = -1 picks up the key; reaching
x = 1 with the key gives reward +1 and ends the episode (terminated); every other step gives 0; time
limit H = 300. The observation is (x, key). The reward needs about 80 steps left, then 80 steps right:
no random walk of 300 steps does that, and no policy that drifts to one side does either (TRPO's
standardised advantages of an all-zero reward still move the policy, and on a walk with the goal at one
end that drift alone finds the reward for some seeds), so TRPO-GAE gets no learning signal.
The expert moves towards its current target (the key, then the goal) with probability 0.9 and away with
0.1, about 200 steps an episode, and its episodes cover both halves of the task (key = 0 from x = 1 to
-1, key = 1 back). Its value V^e(x, key) depends on the state only (it arrives before H), so the oracle
is the stationary V^e(s) (time_input=False), fitted by `thor oracle`'s TD schedule to 40 of its
episodes. THOR sees, through r' = r + gamma V^e(s') - V^e(s), a reward 160 steps before the true one:
the oracle makes a window of k = 3 steps enough.

Settings (the same for every seed, none tuned per seed): 25 iterations of 2000 steps, 4 env copies,
policy and critic 32-32 tanh with float32 passes (to keep the demo at a few CPU minutes), the other
settings thor train's reference defaults; THOR with k = 3 and k = 10; AggreVaTeD is algo="aggrevated"
(THOR at k = 1) with the same oracle. k = 3 was chosen on seed 0 from k in {1, 3, 10, 40} (k = 10 and
40 had not learnt in 25 iterations there); the 5 seeds reported are seeds 0-4.
"""

import argparse
import time

import numpy as np

import thor

try:
    import gymnasium
    from gymnasium import spaces
except ImportError:
    gymnasium = None
    from thor import spaces

STEP = 0.025  # the walk's step: 80 steps from the start at x = 1 to the key at x = -1, and 80 back
HORIZON = 300


class Spec:
    id = "LongWalk-v1"
    max_episode_steps = HORIZON


class LongWalk(gymnasium.Env if gymnasium else object):
    metadata = {"render_modes": []}

    def __init__(self):
        self.observation_space = spaces.Box(np.array([-1.0, 0.0], np.float32), np.array([1.0, 1.0], np.float32),
                                            dtype=np.float32)
        self.action_space = spaces.Discrete(2)
        self.spec = Spec()
        self._rng = np.random.default_rng(0)
        self._x, self._key = 0.0, 0.0

    def _obs(self):
        return np.array([self._x, self._key], np.float32)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self._x, self._key = float(self._rng.uniform(0.9, 1.0)), 0.0
        return self._obs(), {}

    def step(self, action):
        self._x = min(1.0, max(-1.0, self._x + (STEP if int(action) == 1 else -STEP)))
        if self._x <= -1.0 + 1e-9:
            self._key = 1.0
        reached = self._key == 1.0 and self._x >= 1.0 - 1e-9
        return self._obs(), float(reached), reached, False, {}


def expert(seed):
    """Towards the key, then the goal, with probability 0.9: a good, imperfect, stochastic expert."""
    rng = np.random.default_rng(seed)
    return lambda obs: int((obs[1] == 1.0) == (rng.random() < 0.9))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--iterations", type=int, default=25)
    p.add_argument("--batch", type=int, default=2000)
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--k", default="3,10", help="THOR's k, comma-separated")
    p.add_argument("--no-aggrevated", action="store_true", help="skip AggreVaTeD (k = 1)")
    p.add_argument("--out", default="runs/python_custom_task")
    p.add_argument("--markdown", help="also write the tables to this file")
    a = p.parse_args()
    cpu_start, wall_start = time.process_time(), time.time()

    # the oracle: demonstrations of the expert, then the TD fit of `thor oracle` (stationary V^e(x))
    demos = thor.record_demos(LongWalk(), expert(seed=1000), episodes=40, seed=1000)
    oracle, report = thor.fit_oracle(demos, discount=0.995, time_input=False)
    lengths = [len(e["rewards"]) for e in demos["episodes"]]
    lines = [f"oracle: {len(lengths)} expert episodes of {np.mean(lengths):.0f} steps on average "
             f"(all reach the goal: {all(e['terminations'][-1] for e in demos['episodes'])}), "
             f"held-out R^2 {report['holdout_accuracy']['r2']:.3f}"]
    print(lines[0])

    configs = [("TRPO-GAE", dict(algo="trpo"))]
    configs += [(f"THOR k={k}", dict(algo="thor", k=int(k), oracle=oracle)) for k in a.k.split(",")]
    if not a.no_aggrevated:
        configs.append(("AggreVaTeD (k=1)", dict(algo="aggrevated", oracle=oracle)))
    curves = {}
    for name, settings in configs:
        runs = []
        for seed in range(a.seeds):
            tag = name.split(" (")[0].replace(" ", "_").replace("=", "").lower()
            r = thor.train(LongWalk, seed=seed, iterations=a.iterations, timesteps_per_batch=a.batch, num_envs=4,
                           policy_hidden=[32, 32], critic_hidden=[32, 32], precision="float32",
                           out_dir=f"{a.out}/{tag}_s{seed}", **settings)
            runs.append(r.curve["rollout/ep_reward_mean"])
        curves[name] = np.array(runs)  # seeds x iterations; the mean episode reward = the success rate

    # the learning curve: mean and std over seeds per iteration; final, area (mean over iterations)
    names = list(curves)
    lines += ["", "Success rate (rollout/ep_reward_mean) per iteration, mean ± std over "
              f"{a.seeds} seeds:", "", "| iteration | " + " | ".join(names) + " |",
              "|---|" + "---|" * len(names)]
    for it in range(a.iterations):
        cells = [f"{c[:, it].mean():.3f} ± {c[:, it].std():.3f}" for c in curves.values()]
        lines.append(f"| {it} | " + " | ".join(cells) + " |")
    lines += ["", "| configuration | final (last iteration) | area (mean over iterations) | seeds >= 0.9 at the end |",
              "|---|---|---|---|"]
    for name, c in curves.items():
        auc = c.mean(axis=1)
        lines.append(f"| {name} | {c[:, -1].mean():.3f} ± {c[:, -1].std():.3f} | {auc.mean():.3f} ± {auc.std():.3f} "
                     f"| {int((c[:, -1] >= 0.9).sum())} of {a.seeds} |")
    lines += ["", f"CPU time of the whole demo: {time.process_time() - cpu_start:.0f} s "
              f"(wall {time.time() - wall_start:.0f} s)"]
    print("\n".join(lines[1:]))
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
