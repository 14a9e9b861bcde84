"""Table.invert and phi_from_mpa against `boomtab invert --json`."""

import numpy as np
import pytest

import boomtab
from conftest import DEG, table_path, tool_json

RTOL = 1e-12


def _cli(boom, phi_deg, sigma_deg, undeployed=False):
    # sigma_deg: the MPA 3-sigma; the tool's --sigma-deg is the 1-sigma, so
    # the Delta PHI = 2 x 3-sigma goes in as such.
    args = ["invert", "--table", table_path(0.3), "--boom", boom + 1, "--phi-deg", repr(phi_deg),
            "--phi-3sigma-deg", repr(2 * sigma_deg)]
    return tool_json(*args, *(["--undeployed"] if undeployed else []))


def _assert_same(r, j):
    np.testing.assert_allclose([r["x_m"], r["f_b"], r["dx_3sigma_m"]],
                               [j["x_m"], j["f_b"], j["dx_3sigma_m"]], rtol=RTOL, atol=1e-12)
    np.testing.assert_allclose(r["interval_m"], j["interval_m"], rtol=RTOL, atol=1e-12)
    np.testing.assert_allclose(r["dphi"] * DEG, j["dphi_deg"], rtol=RTOL)
    np.testing.assert_allclose(r["dphi_dx"] * DEG, j["dphi_dx_deg_per_m"], rtol=RTOL, atol=1e-15)
    assert bool(r["clipped"]) == j["clipped"]


CASES = [(0, 0.5, 0.003, False), (1, 0.05, 0.003, False), (2, 1.2, 0.01, True),
         (3, 0.0001, 0.003, False), (0, 0.9, 0.001, True)]


@pytest.mark.parametrize("boom,phi_deg,sigma_deg,undeployed", CASES)
def test_invert_matches_the_tool(table, boom, phi_deg, sigma_deg, undeployed):
    mode = boomtab.UNDEPLOYED if undeployed else boomtab.SEVERED
    r = table.invert(boom, phi_deg / DEG, boomtab.sigma_phi_from_mpa_3sigma(sigma_deg / DEG), mode)
    assert isinstance(r, boomtab.InvertResult)
    _assert_same(r.__dict__, _cli(boom, phi_deg, sigma_deg, undeployed))


def test_invert_over_arrays(table):
    b = np.array([c[0] for c in CASES])
    phi = np.array([c[1] for c in CASES]) / DEG
    sig = boomtab.sigma_phi_from_mpa_3sigma(np.array([c[2] for c in CASES]) / DEG)
    mode = np.array([int(c[3]) for c in CASES])
    rs = table.invert(b, phi, sig, mode)
    assert rs.dtype == boomtab.INVERT_DTYPE
    for r, c in zip(rs, CASES):
        _assert_same(r, _cli(*c))


def test_invert_errors(table):
    with pytest.raises(boomtab.Error) as e:
        table.invert(0, 3.0, 1e-6)  # far outside the curve
    assert e.value.name == "BT_E_NO_SOLUTION"
    with pytest.raises(boomtab.Error) as e:
        table.invert(np.array([0, 7]), 0.01, 1e-5)
    assert e.value.name == "BT_E_BOOM_INDEX" and e.value.index == 1
    with pytest.raises(boomtab.Error) as e:
        table.invert(0, 0.01, -1.0)
    assert e.value.name == "BT_E_SIGMA"
    with pytest.raises(ValueError):
        table.invert(-1, 0.01, 1e-5)


def test_phi_from_mpa_matches_the_tools_before_after(table):
    before, after = [0.0002, -0.0001, 1.0], [0.0131, 0.0077, 0.9998]
    # The made-up shift is not boom 1's direction: --force (flagged in the JSON).
    j = tool_json("invert", "--table", table_path(0.3), "--boom", 1, "--force",
                  "--before", ",".join(map(repr, before)), "--after", ",".join(map(repr, after)))
    assert j["consistency"]["consistent"] is False
    phi = boomtab.phi_from_mpa(before, after)
    np.testing.assert_allclose(phi * DEG, j["phi_deg"], rtol=1e-14)
    r = table.invert(0, phi, boomtab.sigma_phi_from_mpa_3sigma(0.003 / DEG))
    _assert_same(r.__dict__, j)
    with pytest.raises(boomtab.Error) as e:
        boomtab.phi_from_mpa([0, 0, 0], after)
    assert e.value.name == "BT_E_ZERO_VECTOR"
