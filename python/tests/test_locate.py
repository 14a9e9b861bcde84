"""boomtab.locate against `boomtab locate --json` on the same MPAs, tables
and options."""

import numpy as np
import pytest

import boomtab
from conftest import DEG, table_path, tool_json

RTOL = 1e-12
MODES = {"severed": boomtab.SEVERED, "undeployed": boomtab.UNDEPLOYED}


def _mpa(table, fractions, modes=None):
    return table.eval(fractions, modes).mpa


def _compare(tables, fuels, before, after, sigma_deg, fuel, fuel_sigma, model_sigma_deg):
    args = ["locate"]
    for f in fuels:
        args += ["--table", table_path(f)]
    args += ["--before", ",".join(map(repr, before)), "--after", ",".join(map(repr, after)),
             "--sigma-deg", repr(sigma_deg), "--fuel", repr(fuel), "--fuel-sigma",
             repr(fuel_sigma), "--model-sigma-deg", repr(model_sigma_deg),
             "--min-probability", "0"]
    j = tool_json(*args)
    r = boomtab.locate(tables, before, after, sigma_rad=sigma_deg / DEG, fuel=fuel,
                       fuel_sigma=fuel_sigma, model_sigma_rad=model_sigma_deg / DEG)
    assert isinstance(r, boomtab.LocateResult)
    np.testing.assert_allclose(r.no_break_probability, j["no_break_probability"], rtol=RTOL,
                               atol=1e-300)
    np.testing.assert_allclose(r.chi2_no_break, j["chi2_no_break"], rtol=RTOL)
    np.testing.assert_allclose(r.shift, j["shift_rad"], rtol=RTOL, atol=1e-18)
    assert len(r.candidates) == len(j["candidates"]) == 8
    for c, cj in zip(r.candidates, j["candidates"]):
        assert (c.boom + 1, c.mode) == (cj["boom"], MODES[cj["mode"]])
        assert c.mode_name == cj["mode"]
        np.testing.assert_allclose([c.probability, c.x_m, c.f_b, c.chi2_min],
                                   [cj["probability"], cj["x_m"], cj["f_b"], cj["chi2_min"]],
                                   rtol=RTOL, atol=1e-300)
        seg = np.array(cj["interval_m"], float).reshape(-1, 2)
        np.testing.assert_allclose(c.segments_m, seg, rtol=RTOL, atol=1e-12)
        assert c.merged == cj["segments_merged"]
    return r


def test_one_table_matches_the_tool(table):
    before = _mpa(table, [1, 1, 1, 1])
    after = _mpa(table, [1, 0.5093, 1, 1])
    r = _compare([table], [0.3], before, after, 0.001, 0.3, 0.0, 0.0001)
    assert r.candidates[0].boom == 1 and r.no_break_probability < 1e-6


def test_three_tables_with_fuel_uncertainty_match_the_tool():
    tables = boomtab.load_tables(table_path(f) for f in (0.2, 0.3, 0.4))
    t = tables[1]
    before = _mpa(t, [1, 1, 1, 1])
    after = _mpa(t, [1, 1, 0.97, 1], [0, 0, boomtab.UNDEPLOYED, 0])
    r = _compare(tables, [0.2, 0.3, 0.4], before, after, 0.001, 0.31, 0.01, 0.0001)
    assert r.candidates[0].boom == 2
    assert (r.table_lo, r.table_hi) == (1, 2)


def test_no_fit_raises_with_the_filled_result(table):
    before = [0, 0, 1.0]
    after = [0.3, -0.2, 1.0]  # a 20 deg shift: no boom can do that
    with pytest.raises(boomtab.Error) as e:
        boomtab.locate([table], before, after, sigma_rad=1e-5)
    assert e.value.name == "BT_E_NO_FIT"
    assert isinstance(e.value.result, boomtab.LocateResult) and len(e.value.result.candidates) == 8


def test_locate_errors(table):
    with pytest.raises(boomtab.Error) as e:
        boomtab.locate([table], [0, 0, 1], [0, 0, -1], sigma_rad=1e-5)
    assert e.value.name == "BT_E_DIRECTION"
    with pytest.raises(boomtab.Error) as e:
        boomtab.locate([table], [0, 0, 1], [0, 0, 1], sigma_rad=0)
    assert e.value.name == "BT_E_SIGMA"
    with pytest.raises(boomtab.Error) as e:
        boomtab.locate([], [0, 0, 1], [0, 0, 1], sigma_rad=1e-5)
    assert e.value.name == "BT_E_SET_COUNT"
    with pytest.raises(ValueError):
        boomtab.locate([table], [0, 1], [0, 0, 1], sigma_rad=1e-5)
    r = table.locate([0, 0, 1], [0, 0, 1], sigma_rad=1e-5)  # no shift: no break
    assert r.no_break_probability > 0.5
