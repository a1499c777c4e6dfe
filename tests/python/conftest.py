"""The Python module's tests: run from the source folder by ctest with PYTHONPATH=build/python and
AEDEM_BINARY set to the command-line binary the module's results are held to."""
import os
import subprocess

import pytest

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SMALL = os.path.join(SOURCE, "cases", "scenes", "small_pack.toml")


@pytest.fixture
def binary():
    path = os.environ.get("AEDEM_BINARY", os.path.join(SOURCE, "build", "aedem"))
    assert os.path.exists(path), f"no aedem binary at {path} (set AEDEM_BINARY)"
    return path


def run_cli(binary, *args, cwd=None, env=None, timeout=600):
    p = subprocess.run([binary, *args], capture_output=True, text=True, timeout=timeout, cwd=cwd, env=env)
    return p.returncode, p.stdout, p.stderr
