"""Table.eval and eval_fuel against `boomtab eval --json` on the same
inputs, over arrays, and their errors."""

import numpy as np
import pytest

import boomtab
from conftest import table_path, tool_json

RTOL = 1e-13  # the same library on the same inputs: agreement to rounding of the JSON

STATES = [  # (fractions, undeployed booms 0-based, ref boom 0-based)
    ([1, 1, 1, 1], [], 0),
    ([0.5093, 1, 1, 1], [], 0),
    ([1, 0.02, 1, 1], [], 1),
    ([1, 1, 0.97, 1], [2], 0),
    ([1, 1, 1, 0.0], [3], 3),
    ([0.999, 1, 1, 1], [0], 2),
]


def _cli(fuel, fractions, undeployed, ref):
    args = ["eval", "--table", table_path(fuel), "--booms", ",".join(map(str, fractions)),
            "--ref-boom", ref + 1]
    if undeployed:
        args += ["--undeployed", ",".join(str(k + 1) for k in undeployed)]
    return tool_json(*args)


def _modes(undeployed, n=4):
    m = [boomtab.SEVERED] * n
    for k in undeployed:
        m[k] = boomtab.UNDEPLOYED
    return m


def _assert_equal_records(a, b):
    """Field by field (struct padding left out), bit for bit."""
    for name in boomtab.EVAL_DTYPE.names:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def _assert_same(py, j):
    np.testing.assert_allclose(py["cm_m"], j["cm_m"], rtol=RTOL, atol=1e-15)
    np.testing.assert_allclose(py["inertia"], j["inertia_kgm2"], rtol=RTOL)
    np.testing.assert_allclose(py["principal_moments"], j["principal_moments_kgm2"], rtol=RTOL)
    np.testing.assert_allclose(py["mpa"], j["mpa"], rtol=RTOL, atol=1e-15)
    np.testing.assert_allclose([py["phi1_deg"], py["phi2_deg"]], [j["phi1_deg"], j["phi2_deg"]],
                               rtol=RTOL, atol=1e-14)
    assert py["n_shortened"] == j["booms_shortened"]


@pytest.mark.parametrize("fractions,undeployed,ref", STATES)
def test_one_state_matches_the_tool(table, fractions, undeployed, ref):
    r = table.eval(fractions, _modes(undeployed), ref_boom=ref)
    assert isinstance(r, boomtab.EvalResult)
    _assert_same(r.__dict__, _cli(0.3, fractions, undeployed, ref))


def test_an_array_of_states_matches_the_tool_row_by_row(table):
    f = np.array([s[0] for s in STATES], float)
    m = np.array([_modes(s[1]) for s in STATES])
    ref = np.array([s[2] for s in STATES])
    rs = table.eval(f, m, ref_boom=ref)
    assert rs.dtype == boomtab.EVAL_DTYPE and rs.shape == (len(STATES),)
    for row, (fr, und, rb) in zip(rs, STATES):
        _assert_same(row, _cli(0.3, fr, und, rb))


def test_vectorised_equals_one_by_one_and_threads_do_not_matter(table):
    rng = np.random.default_rng(7)
    n = 3 * 4096 + 17  # several chunks and a partial one
    f = np.ones((n, 4))
    k = rng.integers(0, 4, n)
    f[np.arange(n), k] = rng.uniform(0, 1, n)
    modes = np.zeros((n, 4), int)
    modes[np.arange(n), k] = rng.integers(0, 2, n)
    one = table.eval(f, modes, threads=1)
    two = table.eval(f, modes, threads=2)
    _assert_equal_records(one, two)
    for i in rng.choice(n, 40, replace=False):
        r = table.eval(f[i], modes[i])
        np.testing.assert_array_equal(r.mpa, one[i]["mpa"])
        np.testing.assert_array_equal(r.inertia, one[i]["inertia"])
    out = \
        np.frombuffer(b"\xab" * (n * boomtab.EVAL_DTYPE.itemsize), boomtab.EVAL_DTYPE).copy()
    assert table.eval(f, modes, out=out) is out
    _assert_equal_records(out, one)


def test_errors_name_the_status_and_the_state(table):
    f = np.ones((5, 4))
    f[3, 2] = 1.5
    with pytest.raises(boomtab.Error) as e:
        table.eval(f)
    assert e.value.name == "BT_E_FRACTION" and e.value.index == 3
    assert e.value.code == boomtab.lib.BT_E_FRACTION
    assert boomtab.strerror(e.value.code) in str(e.value)
    res, status = table.eval(f, errors="status")
    assert list(status) == [0, 0, 0, boomtab.lib.BT_E_FRACTION, 0]
    assert not res[3]["mpa"].any() and res[4]["mpa"][2] > 0.99
    cases = [([0.5, 0.5, 0.5, 1], {}, "BT_E_UNSUPPORTED"),
             ([0.5, 0.5, 1, 1], {}, "BT_E_NO_PAIR_GRID"),  # shipped tables hold no pair grids
             ([1, 1, 1], {}, "BT_E_BOOM_COUNT"),
             ([1, 1, 1, np.nan], {}, "BT_E_INPUT_NONFINITE"),
             ([1, 1, 1, 1], {"modes": [0, 0, 7, 0]}, "BT_E_MODE"),
             ([1, 1, 1, 1], {"ref_boom": 4}, "BT_E_BOOM_INDEX")]
    for fr, kw, name in cases:
        with pytest.raises(boomtab.Error) as e:
            table.eval(fr, **kw)
        assert e.value.name == name and e.value.index is None, (fr, kw)
    with pytest.raises(ValueError):
        table.eval(np.ones(9))  # more booms than a bt_state holds
    with pytest.raises(TypeError):
        table.eval([1, 1, 1, 1], modes=[0.5, 0, 0, 0])


def test_load_errors_carry_the_library_status(tmp_path):
    good = table_path(0.3).read_bytes()
    bad = bytearray(good)
    bad[len(bad) // 2] ^= 0xFF
    with pytest.raises(boomtab.Error) as e:
        boomtab.Table.from_bytes(bytes(bad))
    assert e.value.name == "BT_E_CRC"
    with pytest.raises(boomtab.Error) as e:
        boomtab.Table.from_bytes(good[:-1])
    assert e.value.name in ("BT_E_TRUNCATED", "BT_E_SIZE_MISMATCH")
    p = tmp_path / "x.btab"
    p.write_bytes(b"not a table at all, but long enough to have a header" * 4)
    with pytest.raises(boomtab.Error) as e:
        boomtab.Table.load(p)
    assert e.value.name == "BT_E_BAD_MAGIC" and str(p) in str(e.value)
    t = boomtab.Table.from_bytes(bytearray(good))  # copied: the caller may reuse its buffer
    assert t.boom_count == 4 and t.fuel_fraction == pytest.approx(0.3)


def test_eval_fuel_on_a_table_is_that_table_and_between_is_lagrange(fuel_tables):
    t3 = fuel_tables[2]
    f = np.array([[0.5093, 1, 1, 1], [1, 1, 0.3, 1]])
    on = boomtab.eval_fuel(fuel_tables, t3.fuel_fraction, f)
    _assert_equal_records(on, t3.eval(f))
    # between tables: CM is the Lagrange-weighted sum over the 4 nearest tables
    fuel = 0.347
    near = sorted(fuel_tables, key=lambda t: abs(t.fuel_fraction - fuel))[:4]
    x = np.array([t.fuel_fraction for t in near])
    w = [np.prod([(fuel - x[j]) / (x[i] - x[j]) for j in range(4) if j != i]) for i in range(4)]
    cm = sum(wi * t.eval(f)["cm_m"] for wi, t in zip(w, near))
    got = boomtab.eval_fuel(fuel_tables, fuel, f)
    np.testing.assert_allclose(got["cm_m"], cm, rtol=1e-12, atol=1e-15)
    # fuel per state, and out of range
    per = boomtab.eval_fuel(fuel_tables, [t3.fuel_fraction, fuel], f)
    _assert_equal_records(per[:1], on[:1])
    _assert_equal_records(per[1:], got[1:])
    with pytest.raises(boomtab.Error) as e:
        boomtab.eval_fuel(fuel_tables, 0.05, f)
    assert e.value.name == "BT_E_FUEL_RANGE" and e.value.index == 0
    with pytest.raises(boomtab.Error) as e:
        boomtab.eval_fuel([t3, t3], 0.3, f[0])
    assert e.value.name == "BT_E_SET_FUEL_DUPLICATE" and e.value.index is None
