"""``fix check/timestep/gran`` and ``fix adapt ... atom diameter`` through the script layer."""
from __future__ import annotations

import math

import numpy as np
import pytest

from jkrdem.script.runner import ScriptRunner

SETUP = """
units si
atom_style granular
boundary f f f
region box block 0 0.1 0 0.1 0 0.1 units box
create_box 1 box
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
create_atoms 1 single 0.02 0.05 0.05 units box
create_atoms 1 single 0.08 0.05 0.05 units box
set atom 1 diameter 0.004
set atom 2 diameter 0.004
set atom 1 density 2500
set atom 2 density 2500
set atom 1 vx 1.0
set atom 2 vx -0.5
fix nve all nve/sphere
"""


def _run(text):
    import jkrdem
    sim = jkrdem.Simulation(quiet=True)
    ScriptRunner(sim).run_text(text, "in.test")
    return sim


def test_check_timestep_fractions():
    """f_ID[1] = Δt / t_Rayleigh (spec §9 formula written out here), f_ID[2] = Δt / t_Hertz at
    twice the largest speed (2 × 1 m/s head-on), the Hertz time 2.87 (m*²/(R* E*² v))^(1/5)."""
    sim = _run(SETUP + "fix ts all check/timestep/gran 10 0.1 0.1\nrun 10\n")
    r, rho, E, nu = 0.002, 2500.0, 1e7, 0.25
    G = E / (2 * (1 + nu))
    t_r = math.pi * r * math.sqrt(rho / G) / (0.1631 * nu + 0.8766)
    m = 4 / 3 * math.pi * r ** 3 * rho
    e_star = E / (2 * (1 - nu ** 2))
    t_h = 2.87 * ((m / 2) ** 2 / (r / 2 * e_star ** 2 * 2.0)) ** 0.2
    values = sim.fixes["ts"].compute_vector(sim)
    assert values[0] == pytest.approx(1e-6 / t_r, rel=1e-12)
    assert values[1] == pytest.approx(1e-6 / t_h, rel=1e-6)   # speed after 10 steps: 1 ± 1e-7


def test_check_timestep_warns_above_limit():
    sim = _run(SETUP + "fix ts all check/timestep/gran 5 0.0001 0.1\nrun 10\n")
    assert any("of the Rayleigh time (check/timestep/gran ts" in m for m in sim.messages)


def test_adapt_grows_diameter_at_constant_density():
    """Every 5 steps the diameter becomes 1.01 × itself: after 20 steps 1.01⁴, mass ∝ d³."""
    sim = _run(SETUP + "compute rad all property/atom radius\n"
               "variable d atom 1.01*2.0*c_rad\nfix grow all adapt 5 atom diameter v_d\nrun 20\n")
    d = 2 * sim.extract("radius")
    np.testing.assert_allclose(d, 0.004 * 1.01 ** 4, rtol=1e-14)
    np.testing.assert_allclose(sim.extract("mass"), 2500 * math.pi / 6 * d ** 3, rtol=1e-14)
