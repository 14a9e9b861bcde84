"""Tables and the library's calls on them, over NumPy arrays."""

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from . import _dtypes
from ._ffi import MACROS, ffi, lib, loop
from .errors import Error, check
from .results import EvalResult, InvertResult, LocateResult

SEVERED = lib.BT_MODE_SEVERED
UNDEPLOYED = lib.BT_MODE_UNDEPLOYED
MAX_BOOMS = MACROS["BT_MAX_BOOMS"]
# A table file is a few tens of KiB (one with pair grids, a few MiB); the
# bound keeps a wrong path (a disk image, /dev/zero) from being read whole.
MAX_TABLE_BYTES = 64 << 20


class Table:
    """One validated table (bt_table_load), a view of bytes it keeps.

    Table.load(path) or Table.from_bytes(data).  Booms are 0-based, as in
    the C library (the command line counts from 1).  Read-only; may be
    shared by threads."""

    def __init__(self, data, source="<bytes>"):
        self._bytes = bytes(data)  # immutable: the view below stays valid
        self._buf = ffi.from_buffer(self._bytes)
        self._t = ffi.new("bt_table *")
        self.source = source
        rc = lib.bt_table_load(self._t, self._buf, len(self._bytes))
        if rc != lib.BT_OK:
            t = self._t
            where = f" (at byte {t.fail_offset}"
            if t.fail_index != 0xFFFFFFFF:  # BT_NO_INDEX; section: header 0, boom 1, pair 2
                where += f", section {t.fail_section}.{t.fail_index}"
            if t.fail_mode != 0xFFFFFFFF:
                where += f", curve {t.fail_mode}.{t.fail_quantity}"
            raise Error(rc, source, detail=where + ")")

    @classmethod
    def load(cls, path):
        path = os.fspath(path)
        size = os.stat(path).st_size
        if size > MAX_TABLE_BYTES:
            raise ValueError(f"{path}: {size} bytes, more than any table ({MAX_TABLE_BYTES})")
        with open(path, "rb") as f:
            return cls(f.read(MAX_TABLE_BYTES + 1), source=path)

    @classmethod
    def from_bytes(cls, data, source="<bytes>"):
        return cls(data, source)

    # ------------------------------------------------------------ header
    @property
    def boom_count(self):
        return int(self._t.boom_count)

    @property
    def pair_count(self):
        return int(self._t.pair_count)

    @property
    def fuel_fraction(self):
        return float(self._t.fuel_fraction)

    @property
    def total_mass_kg(self):
        return float(self._t.total_mass_kg)

    @property
    def spacecraft_name(self):
        return ffi.string(self._t.spacecraft_name).decode("utf-8", "replace")

    @property
    def spacecraft_hash(self):
        return int(self._t.spacecraft_hash)

    @property
    def generator_version(self):
        return ffi.string(self._t.generator_version).decode("utf-8", "replace")

    @property
    def boom_lengths_m(self):
        return np.array([self._t.boom[k].length_m for k in range(self.boom_count)])

    def __len__(self):
        return len(self._bytes)

    def __repr__(self):
        return (f"<boomtab.Table {self.source}: {self.spacecraft_name}, {self.boom_count} booms, "
                f"fuel {self.fuel_fraction:.2f}, {len(self)} bytes>")

    # ------------------------------------------------------------ calls
    def eval(self, fractions, modes=None, ref_boom=0, errors="raise", out=None, threads=None):
        """Mass properties (bt_eval) of one boom state or an array of them.

        fractions: (n_booms,) for one state -> EvalResult, or (N, n_booms) ->
        structured array of EVAL_DTYPE (fields cm_m, inertia, ...).  modes:
        SEVERED/UNDEPLOYED per boom, broadcast to fractions (default severed);
        ref_boom: 0-based reference boom for phi1/phi2, scalar or (N,).
        errors="raise" raises boomtab.Error at the first failing state;
        errors="status" returns (results, status array) instead, the rows
        that failed zero.  out: an EVAL_DTYPE array of N to fill (reused
        between calls it saves the allocation, which dominates on machines
        with slow page faults); threads: worker threads (default: one per
        CPU), each running the C loop on its share of the states."""
        batch = _StateBatch(fractions, modes, ref_boom)

        def call(st, lo, hi, res, status):
            return loop.btpy_eval_many(self._t, st, hi - lo, res, status)

        out, status = batch.run(call, out, threads)
        return _finish(out, status, batch.single, errors, EvalResult, f"eval {self.source}")

    def invert(self, boom, phi_rad, sigma_phi_rad, mode=SEVERED, errors="raise"):
        """Break location (bt_invert) of boom `boom` (0-based) from the net MPA
        change phi_rad with 1-sigma sigma_phi_rad (Delta PHI = 3 sigma_phi;
        a PHI from two MPAs of 3-sigma S each has sigma_phi = 2 S / 3).
        Scalars -> InvertResult; arrays (broadcast together) -> structured
        array of INVERT_DTYPE."""
        b, m, p, s = np.broadcast_arrays(np.asarray(boom), np.asarray(mode),
                                         np.asarray(phi_rad, float), np.asarray(sigma_phi_rad, float))
        single = b.ndim == 0
        b, m = _as_index(b, "boom"), _as_int(m, "mode")
        p, s = np.ascontiguousarray(p.ravel()), np.ascontiguousarray(s.ravel())
        n = p.size
        out, status = np.zeros(n, _dtypes.INVERT_RESULT), np.zeros(n, np.intc)
        if n:
            loop.btpy_invert_many(self._t, _ptr("uint32_t[]", b), _ptr("int[]", m),
                                  _ptr("double[]", p), _ptr("double[]", s), n,
                                  _ptr("bt_invert_result[]", out, True), _ptr("int[]", status, True))
        return _finish(out, status, single, errors, InvertResult, f"invert {self.source}")

    def locate(self, before, after, **options):
        """bt_locate on this one table: see boomtab.locate."""
        return locate([self], before, after, **options)


# ---------------------------------------------------------------- arrays
def _ptr(cdecl, array, writable=False):
    return ffi.from_buffer(cdecl, array, require_writable=writable)


def _as_int(a, what):
    a = np.asarray(a)
    if a.dtype.kind not in "iub":
        raise TypeError(f"{what}: integers expected, got {a.dtype}")
    if a.size and (a.min() < -(2 ** 31) or a.max() >= 2 ** 31):
        raise ValueError(f"{what}: outside the range of a C int")
    return np.ascontiguousarray(a.ravel(), np.intc)


def _as_index(a, what):
    a = np.asarray(a)
    if a.dtype.kind not in "iu":
        raise TypeError(f"{what}: 0-based integer indices expected, got {a.dtype}")
    if a.size and (a.min() < 0 or a.max() >= 2 ** 32):
        raise ValueError(f"{what}: indices are 0-based and non-negative")
    return np.ascontiguousarray(a.ravel(), np.uint32)


def _finish(out, status, single, errors, record_type, where):
    if errors not in ("raise", "status"):
        raise ValueError("errors: 'raise' or 'status'")
    bad = np.flatnonzero(status != lib.BT_OK)
    if bad.size and errors == "raise":
        raise Error(status[bad[0]], where, index=None if single else int(bad[0]))
    if bad.size:
        out[bad] = np.zeros(1, out.dtype)
    if single:
        if status[0] != lib.BT_OK:  # errors="status" on one state
            return None, int(status[0])
        return record_type.from_record(out[0]) if errors == "raise" else (
            record_type.from_record(out[0]), 0)
    return out if errors == "raise" else (out, status)


def make_states(fractions, modes=None, ref_boom=0):
    """A structured array of bt_state (STATE_DTYPE) from boom fractions
    (n_booms,) or (N, n_booms), modes broadcast to them, ref_boom scalar or
    (N,).  Booms past n_booms are intact, as bt_state_init sets them.
    Returns (states, single)."""
    b = _StateBatch(fractions, modes, ref_boom)
    s = b._buffer(b.n)
    if b.n:
        b._fill(s, 0, b.n)
    return s, b.single


class _StateBatch:
    """States built chunk by chunk into one small reused buffer per thread
    (an array of N bt_state would cost more to allocate than to evaluate),
    the results written straight into the output array."""

    CHUNK = 4096

    def __init__(self, fractions, modes, ref_boom):
        f = np.asarray(fractions, dtype=float)
        if f.ndim not in (1, 2):
            raise ValueError(f"fractions: shape (n_booms,) or (N, n_booms), got {f.shape}")
        self.single = f.ndim == 1
        self.f = f.reshape(-1, f.shape[-1])
        self.n, self.nb = self.f.shape
        if not 1 <= self.nb <= MAX_BOOMS:
            raise ValueError(f"fractions: {self.nb} booms per state, the library takes "
                             f"1..{MAX_BOOMS}")
        self.m = None if modes is None else _as_int(
            np.broadcast_to(np.asarray(modes), self.f.shape), "modes").reshape(self.f.shape)
        self.ref = _as_index(np.broadcast_to(np.asarray(ref_boom), (self.n,)), "ref_boom")

    def _buffer(self, size):
        s = np.zeros(size, _dtypes.STATE)
        s["n_booms"] = self.nb
        s["boom"]["fraction"] = 1.0
        s["boom"]["mode"] = SEVERED
        return s

    def _fill(self, s, lo, hi):
        k = hi - lo
        boom = s["boom"][:k]
        boom["fraction"][:, :self.nb] = self.f[lo:hi]
        if self.m is not None:
            boom["mode"][:, :self.nb] = self.m[lo:hi]
        s["ref_boom"][:k] = self.ref[lo:hi]
        return _ptr("bt_state[]", s)

    def run(self, call, out, threads):
        n = self.n
        if out is None:
            # np.empty, not np.zeros: NumPy backs large empty arrays with huge pages,
            # calloc (zeros) with small ones, 20-40 times slower to fault in here.
            out = np.empty(n, _dtypes.EVAL_RESULT)
        elif not (isinstance(out, np.ndarray) and out.dtype == _dtypes.EVAL_RESULT and
                  out.shape == (n,) and out.flags.c_contiguous and out.flags.writeable):
            raise ValueError(f"out: a writable contiguous array of {n} EVAL_DTYPE expected")
        status = np.empty(n, np.intc)
        ranges = [(lo, min(lo + self.CHUNK, n)) for lo in range(0, n, self.CHUNK)]
        workers = max(1, min(threads or os.cpu_count() or 1, len(ranges)))

        def work(part):
            s = self._buffer(min(self.CHUNK, n))
            for lo, hi in part:
                call(self._fill(s, lo, hi), lo, hi, _ptr("bt_eval_result[]", out[lo:hi], True),
                     _ptr("int[]", status[lo:hi], True))

        if workers == 1:
            work(ranges)
        else:  # contiguous shares, one per thread; the C calls run without the GIL
            per = -(-len(ranges) // workers)
            with ThreadPoolExecutor(workers) as pool:
                list(pool.map(work, [ranges[i:i + per] for i in range(0, len(ranges), per)]))
        return out, status


def _table_array(tables):
    tables = list(tables)
    for t in tables:
        if not isinstance(t, Table):
            raise TypeError(f"tables: boomtab.Table expected, got {type(t).__name__}")
    return tables, ffi.new("const bt_table *[]", [t._t for t in tables] or [ffi.NULL])


def eval_fuel(tables, fuel, fractions, modes=None, ref_boom=0, errors="raise", out=None,
              threads=None):
    """Mass properties at fuel fill fraction `fuel` (bt_eval_fuel: cubic
    interpolation across tables of one spacecraft at several fuel states).
    fuel: scalar or (N,), broadcast to the states; otherwise as Table.eval."""
    tables, tp = _table_array(tables)
    batch = _StateBatch(fractions, modes, ref_boom)
    if batch.single and np.ndim(fuel) != 0:
        raise ValueError("fuel: one state takes one fuel fraction")
    fu = np.ascontiguousarray(np.broadcast_to(np.asarray(fuel, float), (batch.n,)))

    def call(st, lo, hi, res, status):
        return loop.btpy_eval_fuel_many(tp, len(tables), _ptr("double[]", fu[lo:hi]), st, hi - lo,
                                        res, status)

    out, status = batch.run(call, out, threads)
    return _finish(out, status, batch.single, errors, EvalResult, "eval_fuel")


def _vec3(v, what):
    a = np.asarray(v, float)
    if a.shape != (3,):
        raise ValueError(f"{what}: a 3-vector x, y, z expected, got shape {a.shape}")
    return ffi.new("double[3]", a.tolist())


def locate(tables, before, after, sigma_rad, fuel=None, fuel_sigma=0.0, prior_no_break=None,
           model_sigma_rad=None):
    """Which boom broke, where, how sure (bt_locate) from the MPA before and
    after (3-vectors, need not be unit).  sigma_rad: MPA 1-sigma per axis of
    each observation; fuel: nominal fill fraction (default: the first
    table's); fuel_sigma: its 1-sigma; prior_no_break, model_sigma_rad:
    default bt_locate_options_init's.  Returns LocateResult; a shift no
    hypothesis fits raises Error BT_E_NO_FIT with .result filled."""
    tables, tp = _table_array(tables)
    o = ffi.new("bt_locate_options *")
    lib.bt_locate_options_init(o)
    o.mpa_sigma_rad = sigma_rad
    o.fuel_fraction = tables[0].fuel_fraction if (fuel is None and tables) else \
        (o.fuel_fraction if fuel is None else fuel)
    o.fuel_sigma = fuel_sigma
    if prior_no_break is not None:
        o.prior_no_break = prior_no_break
    if model_sigma_rad is not None:
        o.model_sigma_rad = model_sigma_rad
    r = ffi.new("bt_locate_result *")
    rc = lib.bt_locate(tp, len(tables), _vec3(before, "before"), _vec3(after, "after"), o, r)
    if rc == lib.BT_E_NO_FIT:
        raise Error(rc, "locate", result=LocateResult.from_c(r))
    check(rc, "locate")
    return LocateResult.from_c(r)


def phi_from_mpa(before, after):
    """The angle between two MPA directions, rad (bt_phi_from_mpa)."""
    phi = ffi.new("double *")
    check(lib.bt_phi_from_mpa(_vec3(before, "before"), _vec3(after, "after"), phi),
          "phi_from_mpa")
    return phi[0]


def load_tables(paths):
    """Table.load of every path, in the order given."""
    return [Table.load(p) for p in paths]


def sigma_phi_from_mpa_3sigma(s_rad):
    """The 1-sigma of PHI for two MPAs of 3-sigma s each (the paper's Delta PHI
    = 2 s, sigma_phi = 2 s / 3), as `boomtab invert --phi-3sigma-deg 2s` or
    `--sigma-deg s/3` (the MPA 1-sigma per transverse axis) takes it."""
    return 2.0 * s_rad / 3.0


