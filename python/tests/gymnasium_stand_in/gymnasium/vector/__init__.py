"""STAND-IN: gymnasium.vector VectorEnv and AutoresetMode (facts of vector/vector_env.py)."""

from enum import Enum

from gymnasium.vector import utils  # noqa: F401


class AutoresetMode(Enum):
    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"
    DISABLED = "Disabled"


class VectorEnv:
    """Attributes num_envs, single_observation_space, single_action_space, observation_space,
    action_space, metadata (with autoreset_mode), spec, closed; close(**kwargs) -> close_extras()."""

    metadata = {}
    spec = None
    closed = False

    def reset(self, *, seed=None, options=None):
        raise NotImplementedError

    def step(self, actions):
        raise NotImplementedError

    def close(self, **kwargs):
        if self.closed:
            return
        self.close_extras(**kwargs)
        self.closed = True

    def close_extras(self, **kwargs):
        pass

    @property
    def unwrapped(self):
        return self
