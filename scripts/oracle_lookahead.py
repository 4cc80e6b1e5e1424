"""Does an oracle's one-step lookahead tell MountainCar's actions apart?

For states of uniformly random episodes of MountainCar-v0 (H = 200), the oracle's Q(s, a) =
r + gamma V^e(s', t + 1) for each action, by restoring s in a second copy of the task (V = 0 past a
terminal state). It prints how often argmax Q is the energy-pumping action (push in the direction of
the velocity), which solves the task, and the median gap max_a Q - min_a Q: AggreVaTeD (k = 1) can only
learn where that gap is larger than the oracle's error.

    PYTHONPATH=build/python /usr/bin/python3 scripts/oracle_lookahead.py ORACLE.json [--episodes 5]
"""

import argparse

import numpy as np

import thor


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("oracle")
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--gamma", type=float, default=None,
                        help="the discount of the lookahead (default: the oracle's own, that of the policy search it shapes)")
    args = parser.parse_args()
    oracle = thor.load_oracle(args.oracle)
    gamma = oracle.discount if args.gamma is None else args.gamma
    env, probe = thor.make("MountainCar-v0"), thor.make("MountainCar-v0")
    rng = np.random.default_rng(0)
    agree, gaps = 0, []
    for episode in range(args.episodes):
        obs, _ = env.reset(seed=episode)
        probe.reset(seed=episode)
        for t in range(env.horizon):
            state = env.get_state()
            q = []
            for action in range(3):
                probe.set_state(state)
                next_obs, reward, terminated, _, _ = probe.step(action)
                value = 0.0 if terminated else oracle.values(np.array([next_obs]), np.array([t + 1]))[0]
                q.append(reward + gamma * value)
            agree += int(np.argmax(q) == (2 if obs[1] >= 0 else 0))
            gaps.append(max(q) - min(q))
            obs, _, terminated, truncated, _ = env.step(int(rng.integers(3)))
            if terminated or truncated:
                break
    print(f"{args.oracle}: argmax Q pushes with the velocity on {agree} of {len(gaps)} random-policy states "
          f"({100 * agree / len(gaps):.0f}%); median Q gap {np.median(gaps):.4g} (gamma {gamma:g})")


if __name__ == "__main__":
    main()
