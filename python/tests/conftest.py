"""Shared fixtures: the C++ CLI the Python results are compared against (THOR_CLI, set by ctest)."""

import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))


def _cli_path():
    path = os.environ.get("THOR_CLI") or os.path.join(HERE, "..", "..", "build", "thor")
    return os.path.abspath(path)


@pytest.fixture(scope="session")
def thor_cli():
    path = _cli_path()
    if not os.path.exists(path):
        pytest.fail(f"the thor CLI is not at {path}: build it, or set THOR_CLI")

    def run(*args, check=True):
        r = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"thor {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
        return r

    return run
