#!/usr/bin/env python3
"""A flight-dynamics analysis in a few lines of Python on the boomtab tables:
the MPA shift of every break location of boom 1 at once (one vectorised
eval), then one simulated break located with noise (locate) and inverted
(invert), as a ground team would after an anomaly.

    PYTHONPATH=build/python python3 examples/python/break_location.py   (source tree)
    python3 examples/python/break_location.py                           (installed)
"""

import math

import numpy as np

import boomtab

DEG = 180 / math.pi
tables = boomtab.load_default_tables()  # PREFIX/share/boomtab, BOOMTAB_DATA or tables/
fuel = 0.3
t = min(tables, key=lambda x: abs(x.fuel_fraction - fuel))
L = t.boom_lengths_m[0]
print(f"{t.spacecraft_name}: {t.boom_count} booms of {L:.1f} m, {len(tables)} tables "
      f"(fuel {tables[0].fuel_fraction:.1f}..{tables[-1].fuel_fraction:.1f}) from {boomtab.data_dir()}")

# 1. MPA change against break location of boom 1: 1000 states, one call
x = np.linspace(0, L, 1000)
states = np.ones((x.size, t.boom_count))
states[:, 0] = x / L
r = boomtab.eval_fuel(tables, fuel, states)  # structured array: r["mpa"], r["cm_m"], ...
intact = boomtab.eval_fuel(tables, fuel, np.ones(t.boom_count))
phi = np.degrees(np.arccos(np.clip(r["mpa"] @ intact.mpa, -1, 1)))
for xm in (1, 29.5, 56):
    print(f"  break at {xm:5.1f} m: MPA moves {np.interp(xm, x, phi):.4f} deg")

# 2. a break at 40 m, observed with 0.001 deg of MPA noise per axis
rng = np.random.default_rng(3)
sigma = 0.001 / DEG
broken = np.ones(t.boom_count)
broken[0] = 40.0 / L
after = boomtab.eval_fuel(tables, fuel, broken).mpa + rng.normal(0, sigma, 3)
before = intact.mpa + rng.normal(0, sigma, 3)
res = boomtab.locate(tables, before, after, sigma_rad=sigma, fuel=fuel, fuel_sigma=0.01,
                     model_sigma_rad=1e-4 / DEG)
print(f"locate (truth: boom 1 severed at 40 m): no break p = {res.no_break_probability:.1e}")
for c in res.candidates[:2]:  # on the main wire both modes fit the same shift, at nearby X
    sets = ", ".join(f"[{lo:.2f}, {hi:.2f}]" for lo, hi in c.segments_m)
    print(f"  boom {c.boom + 1} {c.mode_name:10s} p = {c.probability:.3f}  X = {c.x_m:.2f} m  "
          f"99.73 % set {sets} m")

# 3. the paper's Eq. 35 from the net MPA change alone
phi_obs = boomtab.phi_from_mpa(before, after)
inv = t.invert(0, phi_obs, boomtab.sigma_phi_from_mpa_3sigma(3 * sigma))
print(f"invert: PHI = {phi_obs * DEG:.4f} deg -> X = {inv.x_m:.2f} m +- {inv.dx_3sigma_m:.2f} m (3 sigma)")

# 4. every library status is a boomtab.Error with the code and bt_strerror's text
try:
    t.eval([0.5, 0.5, 0.5, 1.0])
except boomtab.Error as e:
    print(f"three booms short: {e.name} ({e.code}): {e.message}")
