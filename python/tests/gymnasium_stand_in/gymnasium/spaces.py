"""STAND-IN: gymnasium.spaces Space, Box, Discrete, MultiDiscrete (facts of spaces/box.py, discrete.py)."""

import numpy as np


class Space:
    def __init__(self, shape=None, dtype=None, seed=None):
        self._shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self.np_random = np.random.default_rng(seed)

    @property
    def shape(self):
        return self._shape

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)

    def __contains__(self, x):
        return self.contains(x)


class Box(Space):
    """Box(low, high, shape=None, dtype=np.float32, seed=None); low <= high; dtype of kind i, u, f or b."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        if dtype is None:
            raise ValueError("Box dtype must be explicitly provided, cannot be None.")
        dtype = np.dtype(dtype)
        if dtype.kind not in "iufb":
            raise ValueError(f"Invalid Box dtype ({dtype})")
        if shape is None:
            shape = np.shape(low) if isinstance(low, np.ndarray) else np.shape(high) if isinstance(high, np.ndarray) else (1,)
        self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box all low values must be less than or equal to high")
        super().__init__(shape, dtype, seed)

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            x = np.asarray(x, dtype=self.dtype)
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                    and np.all(x >= self.low) and np.all(x <= self.high))

    def sample(self):
        low = np.where(np.isfinite(self.low), self.low, -1)
        high = np.where(np.isfinite(self.high), self.high, 1)
        return self.np_random.uniform(low, high).astype(self.dtype)

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.allclose(self.low, other.low) and np.allclose(self.high, other.high))


class Discrete(Space):
    """Discrete(n, seed=None, start=0, dtype=np.int64): {start, ..., start + n - 1}, shape ()."""

    def __init__(self, n, seed=None, start=0, dtype=np.int64):
        if not np.issubdtype(type(n), np.integer):
            raise TypeError(f"Expects `n` to be an integer, actual dtype: {type(n)}")
        if n <= 0:
            raise ValueError(f"n (counts) have to be positive, actual value: {n}")
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), dtype, seed)

    def contains(self, x):
        if isinstance(x, int):
            value = x
        elif isinstance(x, (np.generic, np.ndarray)) and np.issubdtype(x.dtype, np.integer) and x.shape == ():
            value = int(x)
        else:
            return False
        return bool(self.start <= value < self.start + self.n)

    def sample(self):
        return self.dtype.type(self.start + self.np_random.integers(self.n))

    def __eq__(self, other):
        return (isinstance(other, Discrete) and self.n == other.n and self.start == other.start
                and self.dtype == other.dtype)


class MultiDiscrete(Space):
    """MultiDiscrete(nvec, dtype=np.int64, seed=None, start=None): what batch_space makes of a Discrete."""

    def __init__(self, nvec, dtype=np.int64, seed=None, start=None):
        self.nvec = np.asarray(nvec, dtype=dtype)
        self.start = np.zeros_like(self.nvec) if start is None else np.asarray(start, dtype=dtype)
        super().__init__(self.nvec.shape, dtype, seed)

    def contains(self, x):
        x = np.asarray(x)
        return bool(x.shape == self.shape and np.all(x >= self.start) and np.all(x < self.start + self.nvec))

    def __eq__(self, other):
        return bool(isinstance(other, MultiDiscrete) and self.dtype == other.dtype and self.shape == other.shape
                    and np.all(self.nvec == other.nvec) and np.all(self.start == other.start))
