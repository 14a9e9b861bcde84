"""examples/python/break_location.py runs and says what it should."""

import os
import subprocess
import sys
from pathlib import Path

import boomtab
from conftest import SRC


def test_the_example_runs():
    env = dict(os.environ, PYTHONPATH=str(Path(boomtab.__file__).parents[1]))
    p = subprocess.run([sys.executable, str(SRC / "examples" / "python" / "break_location.py")],
                       capture_output=True, text=True, env=env, cwd=SRC)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "boom 1 severed" in out and "boom 1 undeployed" in out
    assert "invert: PHI =" in out and "BT_E_UNSUPPORTED (48)" in out
