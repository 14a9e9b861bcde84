"""Derives the binding's declarations from include/boomtab.h at build time.

The Python package never holds a hand copy of the C library's structs,
functions or constants: this script runs the C preprocessor on the header
and writes boomtab/_header.py with

  CDEF     the header's own declarations, preprocessed (what cffi's cdef
           parses: structs, enums, function prototypes, in the header's
           order, with every macro expanded);
  CDEF_LOOP  the same of boomtab/_loop.h, the binding's C loops;
  MACROS   the header's object-like BT_* macros that expand to a number or
           a string (limits, versions, BT_LOCATE_DCHI2 ...);
  HEADER_SHA256, HEADER_PATH   which header it was made from.

Used by setup.py (pip install ./python) and by the Makefile (make python):
  python3 build_header.py HEADER OUT.py [CC]
A test (tests/test_binding.py) regenerates the text from the header of the
tree and fails when it differs from the installed module, and checks every
struct's size and field offsets against the C compiler.
"""

import ast
import hashlib
import operator
import os
import re
import shlex
import subprocess
import sys

_MARK = "__btpy_macro__"


def _cc(cc):
    return shlex.split(cc or os.environ.get("CC") or "cc")


def _preprocess(cc, args, text=None):
    try:
        p = subprocess.run(_cc(cc) + args, input=text, capture_output=True, text=True, check=False)
    except OSError as e:
        raise SystemExit(f"build_header: cannot run the C preprocessor {cc or 'cc'}: {e}")
    if p.returncode != 0:
        raise SystemExit(f"build_header: {' '.join(_cc(cc) + args)} failed:\n{p.stderr}")
    return p.stdout


def header_declarations(header, cc=None, include_dirs=()):
    """The lines of `cc -E` that come from the header or from headers beside
    it (so a header the library splits off stays in), not from the system's
    headers nor from other directories (include_dirs)."""
    own = os.path.dirname(os.path.abspath(header))
    inc = [a for d in (own,) + tuple(include_dirs) for a in ("-I", d)]
    out = _preprocess(cc, ["-E"] + inc + [header])
    keep, lines = False, []
    for line in out.splitlines():
        m = re.match(r'#\s*\d+\s+"([^"]*)"', line)
        if m:
            keep = os.path.dirname(os.path.abspath(m.group(1))) == own
            continue
        if keep and line.strip():
            lines.append(line.rstrip())
    return "\n".join(lines) + "\n"


_BINOPS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.LShift: operator.lshift,
    ast.RShift: operator.rshift,
    ast.BitOr: operator.or_,
    ast.BitAnd: operator.and_,
}


def _number(node):
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
        return node.value
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _number(node.operand)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        return _BINOPS[type(node.op)](_number(node.left), _number(node.right))
    raise ValueError("not a numeric constant")


def _value(tokens):
    """A macro's expansion as a Python number or string, or None."""
    tokens = tokens.strip()
    strings = re.findall(r'"((?:[^"\\]|\\.)*)"', tokens)
    if strings and re.fullmatch(r'(\s*"(?:[^"\\]|\\.)*"\s*)+', tokens):
        return "".join(bytes(s, "utf-8").decode("unicode_escape") for s in strings)
    # integer suffixes (8u, 0x42544142u) and float suffixes are C, not Python
    text = re.sub(r"\b(0[xX][0-9a-fA-F]+|\d+)[uUlL]+\b", r"\1", tokens)
    text = re.sub(r"\b(\d+\.\d*(?:[eE][-+]?\d+)?)[fFlL]\b", r"\1", text)
    try:
        return _number(ast.parse(text, mode="eval").body)
    except (SyntaxError, ValueError, TypeError, ZeroDivisionError):
        return None


def header_macros(header, cc=None):
    """Object-like BT_* macros of the header, expanded, that are numbers or strings."""
    inc = ["-I", os.path.dirname(os.path.abspath(header))]
    defs = _preprocess(cc, ["-dM", "-E"] + inc + [header])
    names = sorted(set(re.findall(r"^#define\s+(BT_\w+)\s", defs, re.M)))
    probe = f'#include "{os.path.basename(header)}"\n' + "".join(
        f'{_MARK} "{n}" {n}\n' for n in names
    )
    out = _preprocess(cc, ["-E", "-P"] + inc + ["-x", "c", "-"], probe)
    macros = {}
    for line in out.splitlines():
        if line.startswith(_MARK + " "):
            _, name, tokens = line.split(" ", 2)
            name = name.strip('"')
            v = _value(tokens)
            if v is not None:
                macros[name] = v
    return macros


LOOP_HEADER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "boomtab", "_loop.h")


def module_text(header, cc=None):
    with open(header, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    cdef = header_declarations(header, cc)
    cdef_loop = header_declarations(LOOP_HEADER, cc, [os.path.dirname(os.path.abspath(header))])
    macros = header_macros(header, cc)
    lines = [
        "# Generated by python/build_header.py from boomtab.h: do not edit.",
        f"HEADER_PATH = {os.path.abspath(header)!r}",
        f"HEADER_SHA256 = {digest!r}",
        f"CDEF = {cdef!r}",
        f"CDEF_LOOP = {cdef_loop!r}",
        "MACROS = {",
    ]
    lines += [f"    {k!r}: {v!r}," for k, v in sorted(macros.items())]
    lines += ["}", ""]
    return "\n".join(lines)


def write_module(header, out, cc=None):
    text = module_text(header, cc)
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out)


def header_version(header, cc=None):
    m = header_macros(header, cc)
    return "%d.%d.%d" % (m["BT_VERSION_MAJOR"], m["BT_VERSION_MINOR"], m["BT_VERSION_PATCH"])


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        raise SystemExit("usage: build_header.py HEADER OUT.py [CC]")
    write_module(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) == 4 else None)
