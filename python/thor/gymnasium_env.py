"""THOR-cpp's registered tasks with Gymnasium's API.

ThorEnv is a gymnasium.Env (with gymnasium.spaces) when Gymnasium is importable, and a plain class with
the same methods otherwise. ThorVectorEnv steps N copies in C++ with one call, with Gymnasium's
same-step autoreset: a copy that ends is reset at once, its last observation is in
info["final_obs"][i] with info["_final_obs"][i] set.
"""

import numpy as np

from . import _thor

try:  # Gymnasium is optional
    import gymnasium
    from gymnasium import spaces as _spaces
except ImportError:  # pragma: no cover - exercised where Gymnasium is installed
    gymnasium = None
    from . import spaces as _spaces

GYMNASIUM = gymnasium is not None
_EnvBase = gymnasium.Env if GYMNASIUM else object
_VectorBase = gymnasium.vector.VectorEnv if GYMNASIUM else object


def make_space(d):
    """A space from the dict _thor describes it with."""
    if d["type"] == "Discrete":
        return _spaces.Discrete(d["n"])
    dtype = np.dtype(d["dtype"])
    return _spaces.Box(np.asarray(d["low"], dtype=dtype), np.asarray(d["high"], dtype=dtype), dtype=dtype)


class Spec:
    """id, max_episode_steps and reward_threshold of a task (gymnasium's EnvSpec when available)."""

    def __init__(self, id, max_episode_steps, reward_threshold):
        self.id = id
        self.max_episode_steps = max_episode_steps
        self.reward_threshold = reward_threshold

    def __repr__(self):
        return f"Spec(id={self.id!r}, max_episode_steps={self.max_episode_steps})"


_ENTRY_POINT = "thor.gymnasium_env:ThorEnv"
_VECTOR_ENTRY_POINT = "thor.gymnasium_env:ThorVectorEnv"


def _spec(d):
    if GYMNASIUM:
        return gymnasium.envs.registration.EnvSpec(
            id="thor/" + d["id"], entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
            reward_threshold=d["reward_threshold"], max_episode_steps=None,
            kwargs={"env_id": d["id"], "horizon": d["max_episode_steps"]})
    return Spec(d["id"], d["max_episode_steps"], d["reward_threshold"])


class ThorEnv(_EnvBase):
    """A registered THOR-cpp task: reset(seed=None, options=None) -> (obs, info);
    step(action) -> (obs, reward, terminated, truncated, info); the time limit H truncates."""

    metadata = {"render_modes": []}

    def __init__(self, env_id, horizon=None, render_mode=None):
        self._core = _thor.Env(env_id, horizon)
        d = self._core.spec
        self.env_id = d["id"]
        self.horizon = d["max_episode_steps"]
        self.observation_space = make_space(d["observation_space"])
        self.action_space = make_space(d["action_space"])
        self.state_names = d["state_names"]
        self.render_mode = render_mode
        self.spec = _spec(d)

    def reset(self, *, seed=None, options=None):
        if GYMNASIUM:
            super().reset(seed=seed)
        return self._core.reset(seed)

    def step(self, action):
        return self._core.step(action)

    def get_state(self):
        """The full simulator state (float64), as `thor env replay --state` takes it."""
        return self._core.get_state()

    def set_state(self, state):
        """Sets the simulator state (the step count is kept); returns the observation of it."""
        self._core.set_state(state)
        return self._core.observe()

    @property
    def elapsed_steps(self):
        return self._core.elapsed_steps

    def close(self):
        pass

    def __repr__(self):
        return f"<ThorEnv {self.env_id} H={self.horizon}>"


class ThorVectorEnv(_VectorBase):
    """num_envs copies of a registered task stepped in C++; copy i is seeded with
    thor.derive_seed(seed, i). step(actions): (N,) ints or (N, act_dim) reals.

    copy=True (the default, as Gymnasium's vector envs): reset and step return new arrays.
    copy=False: they return the same preallocated arrays every time (observations, rewards,
    terminated, truncated, and info["final_obs"] / info["_final_obs"]), which the next step or
    reset overwrites in place; copy what you keep (np.copy). This is the fast mode: it saves the
    allocation of five arrays per step. The info dict itself is new at every step.
    The GIL is released while the copies step when a step takes longer than about 20 us (shorter
    steps gain nothing from it); release_gil=True or False forces it either way.
    """

    metadata = {"autoreset_mode": "same-step"}

    def __init__(self, env_id, num_envs, threads=1, seed=None, horizon=None, copy=True, release_gil=None):
        self._core = _thor.VectorEnv(env_id, num_envs, threads, horizon, bool(copy), release_gil)
        # the C++ step itself, called without a Python frame or pybind11's dispatch in between
        self.step = self._core.step_function
        d = self._core.spec
        self.env_id = d["id"]
        self.horizon = d["max_episode_steps"]
        self.num_envs = num_envs
        self.copy = bool(copy)
        self.single_observation_space = make_space(d["observation_space"])
        self.single_action_space = make_space(d["action_space"])
        if GYMNASIUM:
            from gymnasium.vector.utils import batch_space
            try:
                from gymnasium.vector import AutoresetMode
                self.metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}
            except ImportError:
                pass
            self.observation_space = batch_space(self.single_observation_space, num_envs)
            self.action_space = batch_space(self.single_action_space, num_envs)
        self._seed = 0 if seed is None else int(seed)
        self._resets = 0

    def reset(self, *, seed=None, options=None):
        if seed is None:  # a fresh stream per reset, derived from the make_vec seed
            seed = self._seed if self._resets == 0 else _thor.derive_seed(self._seed, (1 << 32) + self._resets)
        self._resets += 1
        return self._core.reset(int(seed))

    def step(self, actions):
        """(obs, rewards, terminated, truncated, info); each instance binds the C++ step directly."""
        return self._core.step(actions)

    @property
    def time_steps(self):
        """Step index t of each copy's current observation."""
        return self._core.time_steps

    def close(self, **kwargs):
        pass


def register_gymnasium_envs():
    """Registers every task as thor/<id> with Gymnasium: gymnasium.make("thor/Acrobot-v1") makes a
    ThorEnv, gymnasium.make_vec("thor/CartPole-v1", 64) a ThorVectorEnv (copies stepped in C++).

    No max_episode_steps is registered, so make adds no TimeLimit: the task truncates itself at its
    horizon H, which the horizon= keyword sets (gymnasium.make("thor/Acrobot-v1", horizon=100)); a
    TimeLimit of the default H would cut a longer horizon short."""
    if not GYMNASIUM:
        return
    for env_id in _thor.env_ids():
        name = "thor/" + env_id
        if name not in gymnasium.registry:
            gymnasium.register(id=name, entry_point=_ENTRY_POINT, vector_entry_point=_VECTOR_ENTRY_POINT,
                               kwargs={"env_id": env_id})
