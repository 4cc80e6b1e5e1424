"""STAND-IN: gymnasium.error Error and ResetNeeded (facts of gymnasium/error.py)."""


class Error(Exception):
    """Gymnasium's base error."""


class ResetNeeded(Error):
    """Raised when the user attempts to step an environment before a reset."""
