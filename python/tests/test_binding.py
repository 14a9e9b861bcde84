"""The binding agrees with include/boomtab.h: the declarations it was built
from are the header's of this tree, and every struct size, field offset,
enum value and macro cffi and NumPy use is the C compiler's."""

import re
import subprocess
import sys
from dataclasses import fields
from pathlib import Path


import boomtab
from boomtab import _header, ffi
from conftest import SRC

sys.path.insert(0, str(SRC / "python"))
import build_header  # noqa: E402

HEADER = SRC / "include" / "boomtab.h"


def test_declarations_are_the_headers():
    fresh = {}
    exec(build_header.module_text(str(HEADER)), fresh)
    assert fresh["HEADER_SHA256"] == _header.HEADER_SHA256, \
        "the package was built from another boomtab.h than this tree's: rebuild it (make python)"
    assert fresh["CDEF"] == _header.CDEF
    assert fresh["CDEF_LOOP"] == _header.CDEF_LOOP
    assert fresh["MACROS"] == _header.MACROS


def _structs():
    return sorted(set(re.findall(r"typedef struct (\w+)", _header.CDEF)))


def _enum_constants():
    names = []
    for e in sorted(set(re.findall(r"\benum\s+(\w+)\s*\{", _header.CDEF))):
        names += ffi.typeof(f"enum {e}").relements.keys()
    return sorted(names)


def test_layout_values_and_macros_match_the_compiler(tmp_path):
    """A C program compiled against the header prints what cffi believes."""
    lines, expect = [], []
    for s in _structs():
        t = ffi.typeof(s)
        lines.append(f'printf("sizeof {s} %zu\\n", sizeof({s}));')
        expect.append(f"sizeof {s} {ffi.sizeof(t)}")
        for name, f in t.fields:
            lines.append(f'printf("offsetof {s}.{name} %zu\\n", offsetof({s}, {name}));')
            expect.append(f"offsetof {s}.{name} {f.offset}")
            lines.append(f'printf("sizeof {s}.{name} %zu\\n", sizeof((({s} *)0)->{name}));')
            expect.append(f"sizeof {s}.{name} {ffi.sizeof(f.type)}")
    for c in _enum_constants():
        lines.append(f'printf("enum {c} %lld\\n", (long long){c});')
        expect.append(f"enum {c} {getattr(boomtab.lib, c)}")
    for m, v in sorted(_header.MACROS.items()):
        if isinstance(v, str):
            lines.append(f'printf("macro {m} %s\\n", {m});')
            expect.append(f"macro {m} {v}")
        else:
            lines.append(f'printf("macro {m} %.17g\\n", (double)({m}));')
            expect.append(f"macro {m} {float(v):.17g}")
    prog = tmp_path / "layout.c"
    prog.write_text('#include <stddef.h>\n#include <stdio.h>\n#include "boomtab.h"\n'
                    "int main(void) {\n" + "\n".join(lines) + "\nreturn 0;\n}\n")
    exe = tmp_path / "layout"
    subprocess.run(["cc", "-std=c99", "-I", str(HEADER.parent), str(prog), "-o", str(exe)],
                   check=True)
    got = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split("\n")
    assert got[:-1] == expect
    assert len(_structs()) >= 8 and len(_enum_constants()) >= 40  # the test saw the header


def test_numpy_dtypes_are_the_structs():
    for dt, name in ((boomtab.STATE_DTYPE, "bt_state"), (boomtab.EVAL_DTYPE, "bt_eval_result"),
                     (boomtab.INVERT_DTYPE, "bt_invert_result")):
        t = ffi.typeof(name)
        assert dt.itemsize == ffi.sizeof(t)
        assert list(dt.names) == [n for n, _ in t.fields]
        for n, f in t.fields:
            assert dt.fields[n][1] == f.offset
            assert dt.fields[n][0].itemsize == ffi.sizeof(f.type)


def test_dataclasses_carry_every_field():
    assert [f.name for f in fields(boomtab.EvalResult)] == \
        [n for n, _ in ffi.typeof("bt_eval_result").fields]
    assert [f.name for f in fields(boomtab.InvertResult)] == \
        [n for n, _ in ffi.typeof("bt_invert_result").fields]
    # segments: n_segments and segment_m[][2] become one (n, 2) array
    renamed = {"n_segments": "segments_m", "segment_m": "segments_m"}
    c = [renamed.get(n, n) for n, _ in ffi.typeof("bt_locate_candidate").fields]
    assert [f.name for f in fields(boomtab.LocateCandidate)] == list(dict.fromkeys(c))
    # the result's candidate[] and n_candidates become the list `candidates`
    renamed = {"n_candidates": "candidates", "candidate": "candidates"}
    r = [renamed.get(n, n) for n, _ in ffi.typeof("bt_locate_result").fields]
    assert [f.name for f in fields(boomtab.LocateResult)] == list(dict.fromkeys(r))


def test_every_status_is_named_and_raised_with_strerror():
    codes = [getattr(boomtab.lib, c) for c in _enum_constants() if c.startswith("BT_E_")]
    assert codes and all(c in boomtab.STATUS_NAMES for c in codes)
    texts = set()
    for c in codes:
        e = boomtab.Error(c, "here")
        assert e.code == c and e.name == boomtab.STATUS_NAMES[c]
        assert e.message == ffi.string(boomtab.lib.bt_strerror(c)).decode()
        assert e.message in str(e) and e.name in str(e) and str(e).startswith("here: ")
        texts.add(e.message)
    assert len(texts) == len(codes)  # bt_strerror's texts are distinct


def test_version_is_the_headers():
    assert boomtab.__version__ == "%d.%d.%d" % tuple(
        _header.MACROS[k] for k in ("BT_VERSION_MAJOR", "BT_VERSION_MINOR", "BT_VERSION_PATCH"))


def test_a_missing_library_is_a_clear_import_error():
    path = "/nonexistent/libboomtab.so"
    env = {"BOOMTAB_LIBRARY": path, "PYTHONPATH": str(Path(boomtab.__file__).parents[1])}
    p = subprocess.run([sys.executable, "-c", "import boomtab"], capture_output=True, text=True,
                       env=env)
    assert p.returncode != 0
    assert "cannot open the C library" in p.stderr and path in p.stderr
