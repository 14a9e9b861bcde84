"""`pip install ./python` works offline with Debian's setuptools: pip builds
the package from a copy of python/ (no index, no build isolation, so nothing
is fetched), and the installed copy evaluates like this one."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import boomtab
from conftest import SRC, TABLES


def test_pip_install_offline(tmp_path):
    src = tmp_path / "python"
    shutil.copytree(SRC / "python", src, ignore=shutil.ignore_patterns(
        "__pycache__", "build", "*.egg-info", ".pytest_cache"))
    target = tmp_path / "site"
    env = dict(os.environ, BOOMTAB_INCLUDE=str(SRC / "include"), PIP_NO_INDEX="1",
               PIP_NO_CACHE_DIR="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
    p = subprocess.run(["/usr/bin/python3", "-m", "pip", "install", "--no-build-isolation",
                        "--no-index", "--no-deps", "--target", str(target), str(src)],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stdout + p.stderr
    code = ("import boomtab, sys; t = boomtab.Table.load(sys.argv[1]); "
            "print(boomtab.__file__); print(t.eval([0.5, 1, 1, 1]).mpa.tobytes().hex())")
    run_env = dict(os.environ, PYTHONPATH=str(target), BOOMTAB_LIBRARY=boomtab.LIBRARY_PATH)
    p = subprocess.run(["/usr/bin/python3", "-c", code, str(TABLES / "mms-like-f0.30.btab")],
                       capture_output=True, text=True, env=run_env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    where, mpa = p.stdout.split()
    assert Path(where).is_relative_to(target)
    here = boomtab.Table.load(TABLES / "mms-like-f0.30.btab").eval([0.5, 1, 1, 1]).mpa
    assert mpa == here.tobytes().hex()
    assert sys.version_info >= (3, 9)
