"""STAND-IN for Gymnasium 1.x (tests only; see ../README.md): Env, Wrapper, spaces, register, registry,
make, make_vec, vector. Not Gymnasium."""

from gymnasium import spaces
from gymnasium.core import Env, Wrapper
from gymnasium.envs.registration import make, make_vec, register, registry
from gymnasium import envs, error, vector

STAND_IN = True
__version__ = "1.4.0+stand-in"
__all__ = ["Env", "Wrapper", "spaces", "make", "make_vec", "register", "registry", "envs", "error", "vector"]
