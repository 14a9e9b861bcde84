"""Typed results: one dataclass per library result struct, for a single
state or observation.  Array inputs give NumPy structured arrays of the
same fields instead (boomtab.EVAL_DTYPE, boomtab.INVERT_DTYPE), laid out as
the C structs.  tests/test_binding.py checks that every field of the
header's structs is here."""

from dataclasses import dataclass, field
from typing import List

import numpy as np

from ._ffi import lib


def _mode_name(mode):
    return {lib.BT_MODE_SEVERED: "severed", lib.BT_MODE_UNDEPLOYED: "undeployed"}.get(
        int(mode), str(int(mode)))


@dataclass(frozen=True)
class EvalResult:
    """bt_eval_result: mass properties of one boom state (SI units, OCS)."""

    cm_m: np.ndarray  # (3,) spacecraft CM, m
    inertia: np.ndarray  # (3, 3) inertia tensor about the CM, kg m^2
    principal_moments: np.ndarray  # (3,) descending, kg m^2
    principal_axes: np.ndarray  # (3, 3) column k: axis of moment k
    mpa: np.ndarray  # (3,) unit major principal axis, mpa[2] > 0
    phi1_deg: float  # MPA tilt about the reference boom
    phi2_deg: float
    n_shortened: int  # booms with fraction < 1

    @classmethod
    def from_record(cls, r):
        return cls(cm_m=np.array(r["cm_m"]), inertia=np.array(r["inertia"]),
                   principal_moments=np.array(r["principal_moments"]),
                   principal_axes=np.array(r["principal_axes"]), mpa=np.array(r["mpa"]),
                   phi1_deg=float(r["phi1_deg"]), phi2_deg=float(r["phi2_deg"]),
                   n_shortened=int(r["n_shortened"]))


@dataclass(frozen=True)
class InvertResult:
    """bt_invert_result: break location of one boom from the net MPA change."""

    x_m: float  # break location from the attachment, m
    f_b: float  # x_m / boom length
    dphi_dx: float  # PHI'(x_m), rad/m (<= 0)
    dphi: float  # the Delta PHI used, 3 sigma_phi, rad
    dx_3sigma_m: float  # Eq. 35 width, capped at the boom length
    interval_m: np.ndarray  # (2,) [lo, hi] from inverting PHI -+ Delta PHI
    clipped: bool  # PHI lay outside the curve (within Delta PHI): x_m at an end

    @classmethod
    def from_record(cls, r):
        return cls(x_m=float(r["x_m"]), f_b=float(r["f_b"]), dphi_dx=float(r["dphi_dx"]),
                   dphi=float(r["dphi"]), dx_3sigma_m=float(r["dx_3sigma_m"]),
                   interval_m=np.array(r["interval_m"]), clipped=bool(r["clipped"]))


@dataclass(frozen=True)
class LocateCandidate:
    """bt_locate_candidate: one hypothesis (boom, mode) of a break."""

    boom: int  # 0-based, as the library (the command line is 1-based)
    mode: int  # boomtab.SEVERED or boomtab.UNDEPLOYED
    probability: float  # posterior
    log_evidence: float
    x_m: float  # maximum-likelihood break location, m
    f_b: float  # x_m / boom length
    chi2_min: float  # shift chi2 at x_m (2 dof)
    segments_m: np.ndarray  # (n, 2) the 99.73 % likelihood-ratio set, ascending [lo, hi]
    merged: bool  # more segments than BT_LOCATE_MAX_SEGMENTS: the last ones joined

    @property
    def mode_name(self):
        return _mode_name(self.mode)

    @classmethod
    def from_c(cls, c):
        n = int(c.n_segments)
        return cls(boom=int(c.boom), mode=int(c.mode), probability=c.probability,
                   log_evidence=c.log_evidence, x_m=c.x_m, f_b=c.f_b, chi2_min=c.chi2_min,
                   segments_m=np.array([[c.segment_m[k][0], c.segment_m[k][1]] for k in range(n)]
                                       ).reshape(n, 2),
                   merged=bool(c.merged))


@dataclass(frozen=True)
class LocateResult:
    """bt_locate_result: which boom broke, where and how sure."""

    no_break_probability: float
    chi2_no_break: float
    shift: np.ndarray  # (2,) observed OCS tilt shift, rad
    table_lo: int  # indices of the tables used for the fuel
    table_hi: int
    fuel_weight: float  # weight of table_hi at the nominal fuel
    candidates: List[LocateCandidate] = field(default_factory=list)  # by probability, desc

    @classmethod
    def from_c(cls, r):
        return cls(no_break_probability=r.no_break_probability, chi2_no_break=r.chi2_no_break,
                   shift=np.array([r.shift[0], r.shift[1]]), table_lo=int(r.table_lo),
                   table_hi=int(r.table_hi), fuel_weight=r.fuel_weight,
                   candidates=[LocateCandidate.from_c(r.candidate[i])
                               for i in range(int(r.n_candidates))])
