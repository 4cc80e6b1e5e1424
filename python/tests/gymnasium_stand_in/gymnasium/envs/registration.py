"""STAND-IN: gymnasium.envs.registration EnvSpec, register, registry, make, make_vec (facts of
envs/registration.py, wrappers/common.py and utils/passive_env_checker.py; where Gymnasium warns, this
raises)."""

import copy
import dataclasses
import importlib
import inspect
import re

import numpy as np

from gymnasium import spaces
from gymnasium.core import Env, Wrapper
from gymnasium.error import ResetNeeded

ENV_ID_RE = re.compile(r"^(?:(?P<namespace>[\w:-]+)\/)?(?:(?P<name>[\w:.-]+?))(?:-v(?P<version>\d+))?$")


def parse_env_id(env_id):
    match = ENV_ID_RE.fullmatch(env_id)
    if not match:
        raise ValueError(f"Malformed environment ID: {env_id}")
    ns, name, version = match.group("namespace", "name", "version")
    return ns, name, None if version is None else int(version)


@dataclasses.dataclass
class EnvSpec:
    id: str
    entry_point: object = None
    reward_threshold: object = None
    nondeterministic: bool = False
    max_episode_steps: object = None
    order_enforce: bool = True
    disable_env_checker: bool = False
    kwargs: dict = dataclasses.field(default_factory=dict)
    namespace: object = dataclasses.field(init=False)
    name: str = dataclasses.field(init=False)
    version: object = dataclasses.field(init=False)
    additional_wrappers: tuple = dataclasses.field(default_factory=tuple)
    vector_entry_point: object = None

    def __post_init__(self):
        self.namespace, self.name, self.version = parse_env_id(self.id)


registry = {}


def register(id, entry_point=None, reward_threshold=None, nondeterministic=False, max_episode_steps=None,
             order_enforce=True, disable_env_checker=False, additional_wrappers=(), vector_entry_point=None,
             kwargs=None):
    if entry_point is None and vector_entry_point is None:
        raise ValueError("Either `entry_point` or `vector_entry_point` (or both) must be provided")
    spec = EnvSpec(id=id, entry_point=entry_point, reward_threshold=reward_threshold,
                   nondeterministic=nondeterministic, max_episode_steps=max_episode_steps,
                   order_enforce=order_enforce, disable_env_checker=disable_env_checker,
                   kwargs={} if kwargs is None else kwargs, additional_wrappers=additional_wrappers,
                   vector_entry_point=vector_entry_point)
    # a name is registered with versions or without, never both
    same = [s for s in registry.values() if (s.namespace, s.name) == (spec.namespace, spec.name)]
    if any((s.version is None) != (spec.version is None) for s in same):
        raise RuntimeError(f"Can't register {spec.id}: the same name is registered with and without a version")
    registry[spec.id] = spec


def load_env_creator(name):
    module, attr = name.split(":")
    return getattr(importlib.import_module(module), attr)


class PassiveEnvChecker(Wrapper):
    """Checks the spaces, and the first reset's and step's results, against Gymnasium's API."""

    def __init__(self, env):
        super().__init__(env)
        for space in (env.action_space, env.observation_space):
            if not isinstance(space, spaces.Space):
                raise TypeError(f"space does not inherit from `gymnasium.spaces.Space`: {type(space)}")
            if isinstance(space, spaces.Box):
                assert space.low.shape == space.shape and space.high.shape == space.shape
            if isinstance(space, spaces.Discrete):
                assert space.n > 0 and space.shape == ()
        self.checked_reset = self.checked_step = False

    def _check_obs(self, obs, method):
        space = self.env.observation_space
        if isinstance(space, spaces.Box):
            assert isinstance(obs, np.ndarray), f"{method}: obs is a {type(obs)}, not a numpy array"
            assert obs.dtype == space.dtype, f"{method}: obs dtype {obs.dtype}, space dtype {space.dtype}"
        assert obs in space, f"{method}: obs {obs} is not within the observation space"

    def reset(self, *, seed=None, options=None):
        if not self.checked_reset:
            self.checked_reset = True
            params = inspect.signature(self.env.reset).parameters
            assert "seed" in params and params["seed"].default is None, "reset needs seed=None"
            assert "options" in params, "reset needs options"
            result = self.env.reset(seed=seed, options=options)
            assert isinstance(result, tuple) and len(result) == 2, "reset must return (obs, info)"
            self._check_obs(result[0], "reset")
            assert isinstance(result[1], dict), "reset's info must be a dict"
            return result
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        if not self.checked_step:
            self.checked_step = True
            result = self.env.step(action)
            assert isinstance(result, tuple) and len(result) == 5, "step must return 5 elements"
            obs, reward, terminated, truncated, info = result
            assert isinstance(terminated, (bool, np.bool_)) and isinstance(truncated, (bool, np.bool_))
            self._check_obs(obs, "step")
            assert np.issubdtype(type(reward), np.integer) or np.issubdtype(type(reward), np.floating)
            assert np.isfinite(reward) and isinstance(info, dict)
            return result
        return self.env.step(action)


class OrderEnforcing(Wrapper):
    """Refuses step before the first reset."""

    def __init__(self, env):
        super().__init__(env)
        self._has_reset = False

    def reset(self, *, seed=None, options=None):
        self._has_reset = True
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        if not self._has_reset:
            raise ResetNeeded("Cannot call env.step() before calling env.reset()")
        return self.env.step(action)


class TimeLimit(Wrapper):
    def __init__(self, env, max_episode_steps):
        super().__init__(env)
        self._max_episode_steps = max_episode_steps
        self._elapsed_steps = 0

    def reset(self, *, seed=None, options=None):
        self._elapsed_steps = 0
        return self.env.reset(seed=seed, options=options)

    @property
    def spec(self):
        """The wrapped env's spec with max_episode_steps set to this limit."""
        env_spec = self.env.spec
        if env_spec is not None:
            env_spec = copy.deepcopy(env_spec)
            env_spec.max_episode_steps = self._max_episode_steps
        return env_spec

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._elapsed_steps += 1
        return obs, reward, terminated, truncated or self._elapsed_steps >= self._max_episode_steps, info


def make(id, max_episode_steps=None, disable_env_checker=None, **kwargs):
    env_spec = id if isinstance(id, EnvSpec) else registry.get(id)
    if env_spec is None:
        raise RuntimeError(f"No registered env with id: {id}")
    env_kwargs = copy.deepcopy(env_spec.kwargs)
    env_kwargs.update(kwargs)
    creator = env_spec.entry_point if callable(env_spec.entry_point) else load_env_creator(env_spec.entry_point)
    if hasattr(creator, "metadata"):
        assert isinstance(creator.metadata, dict) and creator.metadata.get("render_modes") is not None
    env = creator(**env_kwargs)
    if not isinstance(env, Env):
        raise TypeError(f"The environment must inherit from the gymnasium.Env class, actual class: {type(env)}")
    env.unwrapped.spec = EnvSpec(id=env_spec.id, entry_point=env_spec.entry_point,
                                 reward_threshold=env_spec.reward_threshold,
                                 nondeterministic=env_spec.nondeterministic, max_episode_steps=None,
                                 order_enforce=False, disable_env_checker=True, kwargs=env_kwargs,
                                 vector_entry_point=env_spec.vector_entry_point)
    if disable_env_checker is False or (disable_env_checker is None and not env_spec.disable_env_checker):
        env = PassiveEnvChecker(env)
    if env_spec.order_enforce:
        env = OrderEnforcing(env)
    if max_episode_steps != -1:
        limit = max_episode_steps if max_episode_steps is not None else env_spec.max_episode_steps
        if limit is not None:
            env = TimeLimit(env, limit)
    return env


def make_vec(id, num_envs=1, vectorization_mode=None, vector_kwargs=None, wrappers=None, **kwargs):
    """Only the "vector_entry_point" mode: creator(num_envs=num_envs, **spec kwargs and kwargs)."""
    from gymnasium.vector import AutoresetMode
    env_spec = copy.deepcopy(registry[id])
    env_kwargs = dict(env_spec.kwargs)
    env_kwargs.update(kwargs)
    if vectorization_mode not in (None, "vector_entry_point") or env_spec.vector_entry_point is None:
        raise NotImplementedError("the stand-in makes vector envs through vector_entry_point only")
    if env_spec.max_episode_steps is not None and "max_episode_steps" not in env_kwargs:
        env_kwargs["max_episode_steps"] = env_spec.max_episode_steps
    entry = env_spec.vector_entry_point
    env = (entry if callable(entry) else load_env_creator(entry))(num_envs=num_envs, **env_kwargs)
    env_spec.kwargs = dict(env_kwargs, num_envs=num_envs, vectorization_mode="vector_entry_point")
    env.unwrapped.spec = env_spec
    assert isinstance(env.metadata.get("autoreset_mode"), AutoresetMode), "metadata needs an AutoresetMode"
    return env
