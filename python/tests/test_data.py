"""The default tables are found as the tool finds them."""

import os
import subprocess
import sys
from pathlib import Path

import boomtab
from conftest import TABLES, TOOL


def _run(code, **env):
    e = dict(os.environ, PYTHONPATH=str(Path(boomtab.__file__).parents[1]), **env)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=e)


def test_boomtab_data_wins_and_a_wrong_one_is_an_error(tmp_path):
    (tmp_path / "mms-like-f0.30.btab").write_bytes((TABLES / "mms-like-f0.30.btab").read_bytes())
    p = _run("import boomtab; print(boomtab.data_dir()); print(len(boomtab.load_default_tables()))",
             BOOMTAB_DATA=str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == [str(tmp_path), "1"]
    p = _run("import boomtab; boomtab.data_dir()", BOOMTAB_DATA=str(tmp_path / "none"))
    assert p.returncode != 0 and "BOOMTAB_DATA" in p.stderr and "not a directory" in p.stderr


def test_the_tool_uses_the_same_data_directory(tmp_path):
    # the tool: BOOMTAB_DATA first, a wrong one is an error naming it
    p = subprocess.run([TOOL, "report"], capture_output=True, text=True,
                       env=dict(os.environ, BOOMTAB_DATA=str(tmp_path / "none")))
    assert p.returncode != 0 and "BOOMTAB_DATA" in p.stderr
    (tmp_path / "mms-like-f0.30.btab").write_bytes((TABLES / "mms-like-f0.30.btab").read_bytes())
    p = subprocess.run([TOOL, "report"], capture_output=True, text=True,
                       env=dict(os.environ, BOOMTAB_DATA=str(tmp_path)))
    assert p.returncode == 0, p.stderr
    listed = [line for line in p.stdout.splitlines() if ".btab" in line]
    assert len(listed) == 1 and str(tmp_path) in listed[0]
