"""Build steps pyproject.toml cannot say: boomtab/_header.py from boomtab.h
(build_header.py) and the C loops boomtab/_loop.c, compiled against the
same header.  The header is found at $BOOMTAB_INCLUDE/boomtab.h, else
../include/boomtab.h (this source tree), else through
`pkg-config --variable=includedir boomtab` (an installed library)."""

import os
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import build_header  # noqa: E402


def find_include():
    tried = []
    env = os.environ.get("BOOMTAB_INCLUDE")
    candidates = [env] if env else []
    candidates.append(os.path.join(HERE, "..", "include"))
    try:
        candidates.append(subprocess.run(["pkg-config", "--variable=includedir", "boomtab"],
                                         capture_output=True, text=True).stdout.strip())
    except OSError:
        pass
    for d in candidates:
        if d and os.path.isfile(os.path.join(d, "boomtab.h")):
            return os.path.abspath(d)
        tried.append(d or "(pkg-config: no boomtab.pc)")
    raise SystemExit("setup.py: boomtab.h not found; tried " + ", ".join(tried) +
                     "; set BOOMTAB_INCLUDE to the directory holding it")


INCLUDE = find_include()
HEADER = os.path.join(INCLUDE, "boomtab.h")


class BuildPy(build_py):
    def run(self):
        super().run()
        out = os.path.join(self.build_lib, "boomtab", "_header.py")
        os.makedirs(os.path.dirname(out), exist_ok=True)
        build_header.write_module(HEADER, out)


setup(
    version=build_header.header_version(HEADER),
    cmdclass={"build_py": BuildPy},
    # Not a CPython extension: plain C loops over the library (no Python.h),
    # loaded with cffi's dlopen; built as one so the wheel is platform-tagged.
    ext_modules=[Extension("boomtab._loop", ["boomtab/_loop.c"], include_dirs=[INCLUDE, "boomtab"],
                           extra_compile_args=["-std=c99", "-Wall", "-Wextra"])],
)
