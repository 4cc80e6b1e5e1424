"""STAND-IN: gymnasium.vector VectorEnv, AutoresetMode and SyncVectorEnv (facts of vector/vector_env.py
and vector/sync_vector_env.py)."""

from enum import Enum

import numpy as np

from gymnasium.vector import utils  # noqa: F401


class AutoresetMode(Enum):
    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"
    DISABLED = "Disabled"


class VectorEnv:
    """Attributes num_envs, single_observation_space, single_action_space, observation_space,
    action_space, metadata (with autoreset_mode), spec, closed; close(**kwargs) -> close_extras();
    _add_info as Gymnasium's."""

    metadata = {}
    spec = None
    render_mode = None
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

    def _add_info(self, vector_infos, env_info, env_num):
        """Each key of a copy's info becomes an array over the copies (dtype of a Python or NumPy number,
        an array's dtype and shape, else object) with a bool mask `_key`; dicts recurse; `final_obs` is
        always an object array."""
        for key, value in env_info.items():
            if key == "final_obs":
                array = vector_infos["final_obs"] if "final_obs" in vector_infos else np.full(
                    self.num_envs, fill_value=None, dtype=object)
                array[env_num] = value
            elif isinstance(value, dict):
                array = self._add_info(vector_infos.get(key, {}), value, env_num)
            else:
                if key not in vector_infos:
                    if type(value) in [int, float, bool] or issubclass(type(value), np.number):
                        array = np.zeros(self.num_envs, dtype=type(value))
                    elif isinstance(value, np.ndarray):
                        array = np.zeros((self.num_envs, *value.shape), dtype=value.dtype)
                    else:
                        array = np.full(self.num_envs, fill_value=None, dtype=object)
                else:
                    array = vector_infos[key]
                array[env_num] = value
            array_mask = vector_infos.get(f"_{key}", np.zeros(self.num_envs, dtype=np.bool_))
            array_mask[env_num] = True
            vector_infos[key], vector_infos[f"_{key}"] = array, array_mask
        return vector_infos


from gymnasium.vector.sync_vector_env import SyncVectorEnv  # noqa: E402

__all__ = ["AutoresetMode", "VectorEnv", "SyncVectorEnv", "utils"]
