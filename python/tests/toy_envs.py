"""Small pure-Python tasks with Gymnasium's API (no Gymnasium needed), for the tests and examples."""

import numpy as np

from thor import spaces


class Spec:
    def __init__(self, id, max_episode_steps):
        self.id = id
        self.max_episode_steps = max_episode_steps


class GoRight:
    """A walk on the line: position x in [-1, 1], actions 0 (left) / 1 (right) move by 0.1; reward 1 when
    x reaches 1 (terminated), 0 otherwise; time limit H = 40. Random play rarely reaches the goal from
    the start at x ~ U(-0.5, 0), the always-right policy does in <= 15 steps."""

    def __init__(self):
        self.observation_space = spaces.Box(np.array([-1.0], np.float32), np.array([1.0], np.float32), dtype=np.float32)
        self.action_space = spaces.Discrete(2)
        self.spec = Spec("GoRight-v0", 40)
        self._rng = np.random.default_rng(0)
        self._x = 0.0

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self._x = float(self._rng.uniform(-0.5, 0.0))
        return np.array([self._x], np.float32), {}

    def step(self, action):
        self._x = min(1.0, max(-1.0, self._x + (0.1 if int(action) == 1 else -0.1)))
        done = self._x >= 1.0 - 1e-9
        return np.array([self._x], np.float32), (1.0 if done else 0.0), done, False, {}
