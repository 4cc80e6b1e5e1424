"""examples/python_custom_task.py's task, LongWalk-v1: its dynamics by hand (the key at x = -1, the
reward only at x = 1 with the key) and its expert's episodes."""

import importlib.util
import os

import numpy as np

import thor

EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "python_custom_task.py")


def load_example():
    spec = importlib.util.spec_from_file_location("python_custom_task", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_longwalk_needs_the_key_then_the_goal():
    m = load_example()
    env = m.LongWalk()
    obs, _ = env.reset(seed=3)
    assert obs.dtype == np.float32 and 0.9 <= obs[0] <= 1.0 and obs[1] == 0.0
    x0 = float(obs[0])
    # right from the start: the wall at x = 1, no key, no reward
    obs, r, term, trunc, _ = env.step(1)
    x1 = min(1.0, x0 + 0.025)
    assert obs[0] == np.float32(x1) and (r, term, trunc) == (0.0, False, False)
    # left until x = -1: the key, still no reward
    steps = 0
    while obs[1] == 0.0:
        obs, r, term, _, _ = env.step(0)
        steps += 1
        assert r == 0.0 and not term
    assert obs[0] == -1.0 and steps == int(np.ceil((x1 + 1 - 1e-9) / 0.025))
    # right to x = 1 with the key: +1 and terminated, after 80 steps
    for t in range(80):
        obs, r, term, trunc, _ = env.step(1)
        assert (r == 1.0) == term == (t == 79), (t, obs)
    assert env.spec.max_episode_steps == 300


def test_the_expert_reaches_the_goal_within_the_horizon():
    m = load_example()
    demos = thor.record_demos(m.LongWalk(), m.expert(seed=0), episodes=5, seed=10)
    for e in demos["episodes"]:
        assert e["terminations"][-1] and e["rewards"].sum() == 1.0 and len(e["rewards"]) < 300
        assert e["observations"][:, 1].min() == 0.0 and e["observations"][-1, 1] == 1.0
