"""NumPy dtypes laid out exactly as the library's structs, from cffi's view
of the header (field names, offsets, sizes): a structured array of them is
the C array, passed to the C loops and returned without a copy."""

import numpy as np

from ._ffi import ffi

_PRIMITIVES = {
    "double": "f8", "float": "f4",
    "int": "i4", "unsigned int": "u4", "long": "i8", "unsigned long": "u8",
    "int8_t": "i1", "uint8_t": "u1", "int16_t": "i2", "uint16_t": "u2",
    "int32_t": "i4", "uint32_t": "u4", "int64_t": "i8", "uint64_t": "u8",
    "size_t": "u8", "char": "i1", "unsigned char": "u1", "_Bool": "u1",
}


def _dtype(ctype):
    kind = ctype.kind
    if kind == "primitive":
        d = np.dtype(_PRIMITIVES[ctype.cname])
    elif kind == "enum":
        d = np.dtype(f"i{ffi.sizeof(ctype)}")
    elif kind in ("pointer", "function"):
        d = np.dtype(np.uintp)
    elif kind == "array":
        d = np.dtype((_dtype(ctype.item), (ctype.length,)))
        # nested arrays: numpy folds (3,) of (3,) into (3, 3)
    elif kind == "struct":
        names, formats, offsets = [], [], []
        for name, field in ctype.fields:
            names.append(name)
            formats.append(_dtype(field.type))
            offsets.append(field.offset)
        d = np.dtype({"names": names, "formats": formats, "offsets": offsets,
                      "itemsize": ffi.sizeof(ctype)})
    else:
        raise TypeError(f"boomtab: no NumPy dtype for C type {ctype.cname}")
    if d.itemsize != ffi.sizeof(ctype):
        raise TypeError(f"boomtab: dtype of {ctype.cname} is {d.itemsize} B, C says "
                        f"{ffi.sizeof(ctype)}")
    return d


def struct_dtype(name):
    return _dtype(ffi.typeof(name))


STATE = struct_dtype("bt_state")
EVAL_RESULT = struct_dtype("bt_eval_result")
INVERT_RESULT = struct_dtype("bt_invert_result")
