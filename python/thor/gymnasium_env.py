"""THOR-cpp's registered tasks with Gymnasium's API.

ThorEnv is a gymnasium.Env (with gymnasium.spaces) when Gymnasium is importable, and a plain class with
the same methods otherwise. ThorVectorEnv steps N copies in C++ with one call, with Gymnasium's three
autoreset modes (AutoresetMode.NEXT_STEP, the default, SAME_STEP and DISABLED) and the reset, step,
info, spaces and metadata of Gymnasium's SyncVectorEnv.

Seeding is Gymnasium's: the first reset without a seed draws one from the operating system's entropy
(two processes start differently), a seeded reset is reproducible.
"""

import enum
import os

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


class _AutoresetMode(enum.Enum):
    """Gymnasium's vector.AutoresetMode (from 1.1), for Gymnasium 1.0 and for use without Gymnasium."""

    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"
    DISABLED = "Disabled"


AutoresetMode = getattr(getattr(gymnasium, "vector", None), "AutoresetMode", _AutoresetMode)


def _autoreset_mode(mode):
    """An AutoresetMode from a member of Gymnasium's or thor's enum or from its value ("NextStep", ...)."""
    if isinstance(mode, (AutoresetMode, _AutoresetMode)):
        return AutoresetMode(mode.value)
    if isinstance(mode, str):
        for m in AutoresetMode:
            if mode in (m.value, m.name, m.name.lower(), m.name.lower().replace("_", "-")):
                return m
    raise ValueError(f"autoreset_mode must be an AutoresetMode or one of {[m.value for m in AutoresetMode]}, "
                     f"got {mode!r}")


def _entropy_seed():
    """A 63-bit seed from the operating system's entropy (Gymnasium seeds an unseeded first reset so)."""
    return int.from_bytes(os.urandom(8), "little") >> 1


def _check_seed(seed, what="seed"):
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"{what} must be None, an int >= 0 or a list of them, got {seed!r}")
    if seed < 0 or seed >= 2 ** 64:
        raise ValueError(f"{what} must be an int in [0, 2**64), got {seed}")
    return int(seed)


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
        self._seeded = False

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            seed = _check_seed(seed)
        if GYMNASIUM:
            super().reset(seed=seed)
        if seed is None and not self._seeded:
            seed = _entropy_seed()  # as Gymnasium: an unseeded first reset starts from OS entropy
        self._seeded = True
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
    """num_envs copies of a registered task stepped in C++, as Gymnasium's SyncVectorEnv of
    gymnasium.make("thor/<id>") copies steps them: same observations, rewards, flags and info.

    autoreset_mode (an AutoresetMode or its value): NEXT_STEP (the default, Gymnasium's): the step
    after a copy ended resets it, ignoring its action, with reward 0 and both flags False. SAME_STEP:
    a copy that ends is reset in the same step; its last observation is info["final_obs"][i] (an object
    array, None for the other copies), its last info in info["final_info"], with the masks
    info["_final_obs"] and info["_final_info"]. DISABLED: a copy that ended must be reset with
    reset(options={"reset_mask": mask}) before the next step.

    reset(seed=None | int | list, options=None): an int s seeds copy i with s + i, a list copy i with
    seeds[i]; None continues each copy's stream, and on a copy's first reset draws a seed from OS
    entropy, unless make_vec's `seed` was given (then the first reset is reset(seed=seed)).
    options={"reset_mask": bool array} resets only those copies.
    step(actions): (N,) ints or (N, act_dim) reals.

    copy=True (the default, as Gymnasium's vector envs): reset and step return new arrays.
    copy=False: they return the same preallocated arrays every time (observations, rewards,
    terminated, truncated, and the rows of info["final_obs"]), which the next step or reset
    overwrites in place; copy what you keep (np.copy). This is the fast mode. The info dict is new at
    every step.
    The GIL is released while the copies step when a step takes longer than about 20 us (shorter
    steps gain nothing from it); release_gil=True or False forces it either way. Calls from several
    threads on one vector env are serialised by a lock per env.
    """

    def __init__(self, env_id, num_envs, threads=1, seed=None, horizon=None, copy=True, release_gil=None,
                 autoreset_mode=AutoresetMode.NEXT_STEP):
        if not isinstance(env_id, str):
            raise TypeError(f"env_id must be a registered task id (str), got {env_id!r}")
        for name, value in (("num_envs", num_envs), ("threads", threads)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise TypeError(f"{name} must be an int, got {value!r}")
        if horizon is not None and (isinstance(horizon, bool) or not isinstance(horizon, (int, np.integer))):
            raise TypeError(f"horizon must be None or an int, got {horizon!r}")
        if release_gil is not None and not isinstance(release_gil, bool):
            raise TypeError(f"release_gil must be None, True or False, got {release_gil!r}")
        mode = _autoreset_mode(autoreset_mode)
        self._core = _thor.VectorEnv(env_id, int(num_envs), int(threads), horizon, bool(copy), release_gil,
                                     mode.value)
        # the C++ step itself, called without a Python frame or pybind11's dispatch in between
        self.step = self._core.step_function
        d = self._core.spec
        self.env_id = d["id"]
        self.horizon = d["max_episode_steps"]
        self.num_envs = int(num_envs)
        self.copy = bool(copy)
        self.autoreset_mode = mode
        self.render_mode = None
        self.metadata = dict(ThorEnv.metadata, autoreset_mode=mode)
        self.single_observation_space = make_space(d["observation_space"])
        self.single_action_space = make_space(d["action_space"])
        if GYMNASIUM:
            from gymnasium.vector.utils import batch_space
            self.observation_space = batch_space(self.single_observation_space, self.num_envs)
            self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._first_seed = None if seed is None else _check_seed(seed)
        self._reset_before = np.zeros(self.num_envs, dtype=bool)

    def reset(self, *, seed=None, options=None):
        n = self.num_envs
        if seed is None and self._first_seed is not None and not self._reset_before.any():
            seed = self._first_seed
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, (list, tuple)):
            if len(seed) != n:
                raise ValueError(f"If seeds are passed as a list the length must match num_envs={n} but got "
                                 f"length={len(seed)}.")
            seeds = [None if s is None else _check_seed(s, f"seed[{i}]") for i, s in enumerate(seed)]
        else:
            first = _check_seed(seed)
            seeds = [first + i for i in range(n)]
        mask = None
        if options is not None and "reset_mask" in options:
            mask = options["reset_mask"]
            if not isinstance(mask, np.ndarray):
                raise TypeError(f"`options['reset_mask']` must be a numpy array, got {type(mask)}")
            if mask.shape != (n,):
                raise ValueError(f"`options['reset_mask']` must have shape `({n},)`, got {mask.shape}")
            if mask.dtype != np.bool_:
                raise TypeError(f"`options['reset_mask']` must have `dtype=np.bool_`, got {mask.dtype}")
            if not np.any(mask):
                raise ValueError("`options['reset_mask']` must contain a boolean array with at least one True "
                                 f"value, got reset_mask={mask}")
        # a copy's first unseeded reset starts from OS entropy, as a Gymnasium env's does
        seeds = [_entropy_seed() if s is None and not self._reset_before[i] else s for i, s in enumerate(seeds)]
        result = self._core.reset(seeds, mask)
        if mask is None:
            self._reset_before[:] = True
        else:
            self._reset_before |= mask
        return result

    def step(self, actions):
        """(obs, rewards, terminated, truncated, info); each instance binds the C++ step directly."""
        return self._core.step(actions)

    @property
    def time_steps(self):
        """Step index t of each copy's current observation."""
        return self._core.time_steps

    def close(self, **kwargs):
        self.closed = True

    def __repr__(self):
        return f"ThorVectorEnv({self.env_id}, num_envs={self.num_envs}, autoreset_mode={self.autoreset_mode.value})"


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
