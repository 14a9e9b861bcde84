"""boomtab: the boomtab C library from Python, over NumPy arrays.

    import boomtab
    t = boomtab.Table.load("tables/mms-like-f0.30.btab")
    r = t.eval([0.5, 1, 1, 1])                 # one state -> EvalResult
    rs = t.eval(fractions_N_by_4)               # N states  -> structured array
    x = t.invert(0, phi_rad, sigma_phi_rad)     # -> InvertResult
    L = boomtab.locate(tables, before, after, sigma_rad=1.745e-5)

The library is opened with cffi in ABI mode; its declarations are derived
from boomtab.h when the package is built (build_header.py).  Every status
other than BT_OK is raised as boomtab.Error (code, name, message).  Booms
are 0-based, as in the C library.
"""

from . import _dtypes
from ._ffi import LIBRARY_PATH, MACROS, ffi, lib
from .data import data_dir, default_table_paths
from .errors import CODES, STATUS_NAMES, Error, strerror
from .results import EvalResult, InvertResult, LocateCandidate, LocateResult
from .table import (MAX_BOOMS, SEVERED, UNDEPLOYED, Table, eval_fuel, load_tables, locate,
                    make_states, phi_from_mpa, sigma_phi_from_mpa_3sigma)

__version__ = MACROS["BT_VERSION_STRING"]
STATE_DTYPE = _dtypes.STATE
EVAL_DTYPE = _dtypes.EVAL_RESULT
INVERT_DTYPE = _dtypes.INVERT_RESULT


def load_default_tables():
    """Every table of the data directory (data_dir()), sorted by fuel."""
    return sorted(load_tables(default_table_paths()), key=lambda t: t.fuel_fraction)


__all__ = [
    "CODES", "EVAL_DTYPE", "Error", "EvalResult", "INVERT_DTYPE", "InvertResult", "LIBRARY_PATH",
    "LocateCandidate", "LocateResult", "MACROS", "MAX_BOOMS", "SEVERED", "STATE_DTYPE",
    "STATUS_NAMES", "Table", "UNDEPLOYED", "data_dir", "default_table_paths", "eval_fuel", "ffi",
    "lib", "load_default_tables", "load_tables", "locate", "make_states", "phi_from_mpa",
    "sigma_phi_from_mpa_3sigma", "strerror",
]
