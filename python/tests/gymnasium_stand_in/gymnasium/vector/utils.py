"""STAND-IN: gymnasium.vector.utils batch_space (Box: tiled bounds; Discrete: a MultiDiscrete), iterate
and concatenate for those spaces."""

import numpy as np

from gymnasium.spaces import Box, Discrete, MultiDiscrete


def batch_space(space, n=1):
    if isinstance(space, Box):
        repeats = (n,) + (1,) * space.low.ndim
        return Box(np.tile(space.low, repeats), np.tile(space.high, repeats), dtype=space.dtype)
    if isinstance(space, Discrete):
        return MultiDiscrete(np.full((n,), space.n, dtype=space.dtype), dtype=space.dtype,
                             start=np.full((n,), space.start, dtype=space.dtype))
    raise NotImplementedError(f"the stand-in batches Box and Discrete only, not {space}")


def iterate(space, items):
    """The batch's elements: rows of a Box batch, NumPy integers of a MultiDiscrete one."""
    if isinstance(space, (Box, MultiDiscrete)):
        return iter(items)
    raise NotImplementedError(f"the stand-in iterates Box and MultiDiscrete only, not {space}")


def concatenate(space, items, out=None):
    if isinstance(space, Box):
        return np.stack(items, axis=0, out=out)
    raise NotImplementedError(f"the stand-in concatenates Box only, not {space}")
