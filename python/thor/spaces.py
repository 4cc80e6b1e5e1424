"""Box and Discrete spaces with gymnasium.spaces' constructors and attributes, used when Gymnasium is
not installed.

With Gymnasium importable, thor uses gymnasium.spaces instead (see thor.gymnasium_env.make_space).
"""

import numbers

import numpy as np


def _is_real_scalar(x):
    return isinstance(x, (numbers.Real, np.integer, np.floating)) and not isinstance(x, bool)


class Box:
    """A box in R^n as gymnasium.spaces.Box: Box(low, high, shape=None, dtype=np.float32, seed=None).

    Scalar bounds are broadcast to `shape` ((1,) when neither bound is an array and no shape is given);
    low, high, shape, dtype, bounded_below, bounded_above, is_bounded, contains, sample, seed and ==
    behave as Gymnasium's for real dtypes."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        if dtype is None:
            raise ValueError("Box dtype must be explicitly provided, cannot be None.")
        self.dtype = np.dtype(dtype)
        if self.dtype.kind not in ("i", "u", "f", "b"):
            raise ValueError(f"Invalid Box dtype ({self.dtype}), must be an integer, floating, or bool dtype")
        if shape is not None:
            try:
                dims = tuple(shape)
            except TypeError:
                raise TypeError(f"Expected Box shape to be an iterable, actual type={type(shape)}") from None
            if not all(isinstance(d, (int, np.integer)) for d in dims):
                raise TypeError(f"Expected all Box shape elements to be integer, actual type="
                                f"{tuple(type(d) for d in dims)}")
            shape = tuple(int(d) for d in dims)
        elif isinstance(low, np.ndarray) and isinstance(high, np.ndarray):
            if low.shape != high.shape:
                raise ValueError(f"Box low.shape and high.shape don't match, low.shape={low.shape}, "
                                 f"high.shape={high.shape}")
            shape = low.shape
        elif isinstance(low, np.ndarray):
            shape = low.shape
        elif isinstance(high, np.ndarray):
            shape = high.shape
        elif _is_real_scalar(low) and _is_real_scalar(high):
            shape = (1,)
        else:
            raise ValueError("Box shape is not specified, therefore inferred from low and high. Expected low and "
                             f"high to be np.ndarray, integer, or float.Actual types low={type(low)}, "
                             f"high={type(high)}")
        self.shape = tuple(shape)
        low_arr = np.full(self.shape, low, dtype=np.float64) if _is_real_scalar(low) else np.asarray(low, np.float64)
        high_arr = np.full(self.shape, high, dtype=np.float64) if _is_real_scalar(high) else np.asarray(high, np.float64)
        if np.any(np.isnan(low_arr)):
            raise ValueError(f"No low value can be equal to `np.nan`, low={low}")
        if np.any(np.isnan(high_arr)):
            raise ValueError(f"No high value can be equal to `np.nan`, high={high}")
        if low_arr.shape != self.shape:
            raise ValueError(f"Box low.shape doesn't match provided shape, low.shape={low_arr.shape}, "
                             f"shape={self.shape}")
        if high_arr.shape != self.shape:
            raise ValueError(f"Box high.shape doesn't match provided shape, high.shape={high_arr.shape}, "
                             f"shape={self.shape}")
        self.bounded_below = -np.inf < low_arr
        self.bounded_above = np.inf > high_arr
        self.low = low_arr.astype(self.dtype)
        self.high = high_arr.astype(self.dtype)
        if np.any(self.low > self.high):
            raise ValueError("Box all low values must be less than or equal to high (some values break this), "
                             f"low={self.low}, high={self.high}")
        self.seed(seed)

    def seed(self, seed=None):
        """Seeds the sampler; returns [seed] as Gymnasium's Space.seed does for an int."""
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def is_bounded(self, manner="both"):
        below, above = bool(np.all(self.bounded_below)), bool(np.all(self.bounded_above))
        if manner == "both":
            return below and above
        if manner == "below":
            return below
        if manner == "above":
            return above
        raise ValueError(f"manner is not in {{'below', 'above', 'both'}}, actual value: {manner}")

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                    and np.all(x >= self.low) and np.all(x <= self.high))

    def __contains__(self, x):
        return self.contains(x)

    def sample(self):
        low = np.where(self.bounded_below, self.low, -1.0)
        high = np.where(self.bounded_above, self.high, 1.0)
        return self.np_random.uniform(low, high).astype(self.dtype)

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.allclose(self.low, other.low) and np.allclose(self.high, other.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class Discrete:
    """{start, ..., start + n - 1} as gymnasium.spaces.Discrete(n, seed=None, start=0), dtype int64."""

    def __init__(self, n, seed=None, start=0):
        if not isinstance(n, (int, np.integer)) or isinstance(n, bool):
            raise TypeError(f"Expects `n` to be an integer, actual dtype: {type(n)}")
        if n <= 0:
            raise ValueError("n (counts) have to be positive")
        self.n = np.int64(n)
        self.start = np.int64(start)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self.seed(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def contains(self, x):
        if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
            return bool(self.start <= int(x) < self.start + self.n)
        return False

    def __contains__(self, x):
        return self.contains(x)

    def sample(self):
        return np.int64(self.start + self.np_random.integers(self.n))

    def __eq__(self, other):
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start

    def __repr__(self):
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"
