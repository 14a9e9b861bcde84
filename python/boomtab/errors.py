"""boomtab.Error: every status of the C library, with its code and text."""

import re

from . import _header
from ._ffi import ffi, lib

# Status names by code, from the header's enums (every enum whose constants
# are BT_OK or BT_E_*), so codes the library adds are named without an edit.
STATUS_NAMES = {}
for _enum in sorted(set(re.findall(r"\benum\s+(\w+)\s*\{", _header.CDEF))):
    for _value, _name in ffi.typeof(f"enum {_enum}").elements.items():
        if _name == "BT_OK" or _name.startswith("BT_E_"):
            STATUS_NAMES[_value] = _name
CODES = {name: code for code, name in STATUS_NAMES.items()}


def strerror(code):
    """bt_strerror's text for a status code."""
    return ffi.string(lib.bt_strerror(int(code))).decode("utf-8", "replace")


class Error(Exception):
    """A library call returned a status other than BT_OK.

    code     the status (int), name its enum name (e.g. "BT_E_CRC"),
    message  bt_strerror(code), where what was being done (file, call),
    index    the element of an array input that failed first (else None),
    result   a partial result where the library fills one (bt_locate's
             BT_E_NO_FIT), else None.
    """

    def __init__(self, code, where="", index=None, result=None, detail=""):
        self.code = int(code)
        self.name = STATUS_NAMES.get(self.code, "unknown")
        self.message = strerror(self.code)
        self.where = where
        self.index = index
        self.result = result
        self.detail = detail
        text = f"{where}: " if where else ""
        if index is not None:
            text += f"element {index}: "
        text += f"{self.message} ({self.name}, status {self.code}){detail}"
        super().__init__(text)


def check(code, where="", **kw):
    if code != lib.BT_OK:
        raise Error(code, where, **kw)
