"""The time step has no Python-level loop over particles or contacts: the number of Python
lines executed per step does not grow with the number of particles (counted with sys.settrace,
so a loop hidden anywhere in the Python layers would show up)."""
import sys

import numpy as np

import jkrdem
from helpers import make_sim


def _lines_per_step(n_side: int) -> float:
    sim = make_sim("model jkr/general tangential history", boundary=("p", "p", "f"),
                   lo=(0, 0, 0), hi=(n_side * 2.2e-3, n_side * 2.2e-3, 0.03))
    g = (np.stack(np.meshgrid(*[np.arange(n_side)] * 2, np.arange(3), indexing="ij"), -1)
         .reshape(-1, 3) + 0.5) * 2.2e-3
    sim.add_particles(g, radius=1e-3, density=2500.0)
    sim.add_fix(jkrdem.PlaneWall("floor", "model jkr/general", "zplane", 0.0, 1))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", 9.81))
    sim.dt = 1e-5
    sim.run(0)
    sim.neighbor.check = False      # rebuild every step, so the rebuild path is counted too
    sim.advance()                  # first call may load kernels from the cache (Python code)
    count = 0

    def tracer(frame, event, arg):
        nonlocal count
        if event == "line":
            count += 1
        return tracer

    sys.settrace(tracer)
    try:
        for _ in range(5):
            sim.advance()
    finally:
        sys.settrace(None)
    return count / 5


def test_python_work_per_step_is_independent_of_particle_count():
    # 108 and 1200 particles: both above 64 per thread, so both take the same code path
    # (one force buffer per thread, or writing straight into f on one core)
    small = _lines_per_step(6)
    large = _lines_per_step(20)
    assert large == small


def _lines_per_quiet_step(copies: int, tmp_path) -> float:
    """Python lines of a step in which none of ``copies`` insertion fixes, timestep checks or
    dumps (all every 1000 steps) is due."""
    sim = jkrdem.Simulation("si", quiet=True)
    for line in ("atom_style granular", "boundary f f f", "units si",
                 "region reg block -0.01 0.01 -0.01 0.01 0 0.04 units box", "create_box 1 reg",
                 "neighbor 0.0003 bin",
                 "fix m1 all property/global youngsModulus peratomtype 5.e6",
                 "fix m2 all property/global poissonsRatio peratomtype 0.3",
                 "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3",
                 "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
                 "pair_style gran model hertz tangential history", "pair_coeff * *",
                 "timestep 0.000005",
                 "fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0",
                 "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0",
                 "region rain block -0.008 0.008 -0.008 0.008 0.02 0.035 units box",
                 "fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 "
                 "radius constant 0.0007",
                 "fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0",
                 "fix integr all nve/sphere"):
        sim.command(line)
    for k in range(copies):
        sim.command(f"fix ins{k} all insert/rate/region seed {32452843 + 2 * k} "
                    "distributiontemplate pdd1 nparticles 1000 particlerate 100000 "
                    "insert_every 1000 overlapcheck yes vel constant 0. 0. -0.3 region rain")
        sim.command(f"fix ts{k} all check/timestep/gran 1000 0.1 0.1")
        sim.command(f"dump d{k} all custom 1000 {tmp_path}/d{k}_*.txt id x y z")
    sim.command("run 1")       # set-up and the first insertion
    sim.advance()
    count = 0

    def tracer(frame, event, arg):
        nonlocal count
        if event == "line":
            count += 1
        return tracer

    sys.settrace(tracer)
    try:
        for _ in range(5):
            sim.advance()
    finally:
        sys.settrace(None)
    assert sim.state.n > 0
    return count / 5


def test_python_work_per_step_is_independent_of_scheduled_fixes_and_outputs(tmp_path):
    one = _lines_per_quiet_step(1, tmp_path / "one")
    many = _lines_per_quiet_step(8, tmp_path / "many")
    assert many == one
