"""STAND-IN: gymnasium.envs (only its registration module)."""

from gymnasium.envs import registration  # noqa: F401
