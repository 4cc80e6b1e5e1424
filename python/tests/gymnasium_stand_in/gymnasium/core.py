"""STAND-IN: gymnasium.Env and gymnasium.Wrapper (facts of gymnasium/core.py)."""

import numpy as np


class Env:
    """reset(*, seed=None, options=None) seeds np_random when a seed is given; step is the subclass's."""

    metadata = {"render_modes": []}
    render_mode = None
    spec = None
    _np_random = None

    def step(self, action):
        raise NotImplementedError

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))

    def close(self):
        pass

    @property
    def unwrapped(self):
        return self

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random


class Wrapper(Env):
    """Forwards to env; Gymnasium's Wrapper refuses an env that is not a gymnasium.Env."""

    def __init__(self, env):
        if not isinstance(env, Env):
            raise TypeError(f"Expected env to be a `gymnasium.Env` but got {type(env)}")
        self.env = env

    def step(self, action):
        return self.env.step(action)

    def reset(self, *, seed=None, options=None):
        return self.env.reset(seed=seed, options=options)

    @property
    def unwrapped(self):
        return self.env.unwrapped

    @property
    def observation_space(self):
        return self.env.observation_space

    @property
    def action_space(self):
        return self.env.action_space

    @property
    def spec(self):
        return self.env.spec
