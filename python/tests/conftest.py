"""Where the tests find the command (CDPR_CLI) and the source tree; ctest sets CDPR_CLI, CDPR_LIBRARY (the
build's library, so that the build is tested, not an installed copy) and PYTHONPATH (python/)."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("CDPR_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("CDPR_CLI") or os.path.join(SOURCE_DIR, "build", "cdpr")


def cli(*args, check=True):
    """Runs the cdpr command; returns (exit status, stdout, stderr)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"cdpr {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def example():
    return lambda name: os.path.join(SOURCE_DIR, "examples", name)
