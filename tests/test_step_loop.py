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
    sim._advance()                  # first call may load kernels from the cache (Python code)
    count = 0

    def tracer(frame, event, arg):
        nonlocal count
        if event == "line":
            count += 1
        return tracer

    sys.settrace(tracer)
    try:
        for _ in range(5):
            sim._advance()
    finally:
        sys.settrace(None)
    return count / 5


def test_python_work_per_step_is_independent_of_particle_count():
    # 108 and 1200 particles: both above 64 per thread, so both take the same code path
    # (one force buffer per thread, or writing straight into f on one core)
    small = _lines_per_step(6)
    large = _lines_per_step(20)
    assert large == small
