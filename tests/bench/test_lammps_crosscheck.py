"""Same physics as LAMMPS on the benchmark bed (issue: benchmarks, point 3).

With damping and friction off, jkrdem's ``jkr/general`` with ``breakAt pulloff`` and LAMMPS
``pair granular jkr`` (γ = surface energy, w = 2γ) must give the same per-particle forces, at
the start and after 100 steps; and LAMMPS ``hertz/material`` likewise for ``hertz``. Runs when
the optional LAMMPS wheel is importable, else is skipped saying what to install.
"""
import sys
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[2] / "bench"
sys.path.insert(0, str(BENCH))

import lammps_env  # noqa: E402
import workloads  # noqa: E402

try:
    LAMMPS = lammps_env.import_lammps()
except ImportError as exc:  # pragma: no cover - depends on the environment
    LAMMPS = None
    REASON = str(exc)
else:
    REASON = ""

DATA = workloads.SHIPPED_10K
if LAMMPS is not None and not DATA.exists():
    LAMMPS, REASON = None, f"benchmark bed {DATA} not found (set JKRDEM_BENCH_10K)"
pytestmark = pytest.mark.skipif(LAMMPS is None, reason=REASON)


def _lammps_forces(model: str, steps: int):
    lmp = LAMMPS(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    for line in workloads.lammps_lines(DATA, model, crosscheck=True):
        lmp.command(line)
    lmp.command(f"run {steps}")
    n = lmp.get_natoms()
    ids = np.array(lmp.numpy.extract_atom("id")[:n], dtype=np.int64)
    order = np.argsort(ids)
    f = np.array(lmp.numpy.extract_atom("f")[:n])[order]
    x = np.array(lmp.numpy.extract_atom("x")[:n])[order]
    lmp.close()
    return f, x


def _jkrdem_forces(model: str, steps: int):
    sim = workloads.build(DATA, model, crosscheck=True)
    sim.run(steps)
    return sim.extract("f"), sim.extract("x")


@pytest.mark.parametrize("model", ["jkr", "hertz"])
@pytest.mark.parametrize("steps", [0, 100])
def test_forces_equal_lammps(model, steps):
    f_ref, x_ref = _lammps_forces(model, steps)
    f, x = _jkrdem_forces(model, steps)
    scale = np.max(np.abs(f_ref))
    # positions agree to round-off (same velocity Verlet), so the forces may be compared;
    # wrapped coordinates: compare modulo the periodic box
    box = np.array([0.044, 0.044, np.inf])
    dx = np.abs(x - x_ref)
    dx = np.minimum(dx, np.where(np.isfinite(box), box - dx, dx))
    assert np.max(dx) < 1e-12
    rel = np.abs(f - f_ref) / scale
    assert np.max(rel) <= 1e-9, f"max relative force difference {np.max(rel):.3g}"
    assert scale > 1e-6          # a real, loaded bed
