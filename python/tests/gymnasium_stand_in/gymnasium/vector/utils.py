"""STAND-IN: gymnasium.vector.utils.batch_space for Box (tiled bounds) and Discrete (a MultiDiscrete)."""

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
