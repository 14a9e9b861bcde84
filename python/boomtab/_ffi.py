"""The C library, opened with cffi in ABI mode (no compiler at run time).

The declarations come from boomtab.h through the preprocessor at build time
(build_header.py -> _header.py), never from a hand copy.  The library is
found, in order, at
  1. $BOOMTAB_LIBRARY, when set (a path to libboomtab.so*; nothing else is tried);
  2. the install layout: PREFIX/lib/python3/dist-packages/boomtab ->
     PREFIX/lib/libboomtab.so.N (make install, any PREFIX);
  3. a build tree: build/python/boomtab -> build/libboomtab.so (make python);
  4. libboomtab.so.N through the dynamic loader (the .deb, ldconfig'd
     prefixes, LD_LIBRARY_PATH).
"""

import importlib.machinery
import os
from pathlib import Path

import cffi

from . import _header

MACROS = _header.MACROS
SOMAJOR = MACROS["BT_VERSION_MAJOR"]
SONAME = f"libboomtab.so.{SOMAJOR}"

ffi = cffi.FFI()
ffi.cdef(_header.CDEF)
ffi.cdef(_header.CDEF_LOOP)

_HERE = Path(__file__).resolve().parent


def _library_candidates():
    env = os.environ.get("BOOMTAB_LIBRARY")
    if env:
        return [env]
    return [
        str(_HERE.parents[2] / SONAME),
        str(_HERE.parents[1] / "libboomtab.so"),
        SONAME,
    ]


def _open_library():
    tried = []
    for path in _library_candidates():
        if os.sep in path and not os.path.exists(path):
            tried.append(f"{path} (no such file)")
            continue
        try:
            return path, ffi.dlopen(path, ffi.RTLD_NOW | ffi.RTLD_GLOBAL)
        except OSError as e:
            tried.append(f"{path} ({e})")
    raise ImportError(
        "boomtab: cannot open the C library; tried " + "; ".join(tried) +
        ". Set BOOMTAB_LIBRARY to the path of libboomtab.so, or install the library")


def _open_loop():
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = _HERE / ("_loop" + suffix)
        if path.exists():
            return str(path), ffi.dlopen(str(path), ffi.RTLD_NOW)
    raise ImportError(
        f"boomtab: the compiled loops (_loop*.so) are missing from {_HERE}; build the package "
        "(`make python` in the source tree, or `pip install ./python`)")


LIBRARY_PATH, lib = _open_library()
LOOP_PATH, loop = _open_loop()
