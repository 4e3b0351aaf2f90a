"""Same physics as LAMMPS on the polydisperse bench bed (psd workload).

The settled JKR bed of 20,000 lognormal spheres (r in [0.5, 2.5] mm, d_max/d_min ≈ 5) is
committed as bench/beds/psd-20k.data.gz. With damping and friction off, jkrdem's
``jkr/general`` with ``breakAt pulloff`` and LAMMPS ``pair granular jkr`` (with ``neighbor
multi`` and the bench's size collections) must give the same per-particle forces, to 1e-9 of
the largest force, at the start and after 100 steps. Runs when the optional LAMMPS wheel is
importable, else is skipped saying what to install.
"""
import gzip
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[2] / "bench"
sys.path.insert(0, str(BENCH))

import lammps_env  # noqa: E402
import workloads  # noqa: E402

PACKED = workloads.BEDS_DIR / "psd-20k.data.gz"
PSD = workloads.WORKLOADS["psd"]
STEPS = 100

try:
    LAMMPS = lammps_env.import_lammps()
except ImportError as exc:  # pragma: no cover - depends on the environment
    LAMMPS = None
    REASON = str(exc)
else:
    REASON = ""
needs_lammps = pytest.mark.skipif(LAMMPS is None, reason=REASON)


@pytest.fixture(scope="module")
def bed(tmp_path_factory):
    path = tmp_path_factory.mktemp("psd") / "psd-20k.data"
    with gzip.open(PACKED, "rb") as src, open(path, "wb") as dst:
        shutil.copyfileobj(src, dst)
    return path


def test_committed_bed_is_the_psd_workload(bed):
    from jkrdem.io.lammps_data import read_sphere_data
    d = read_sphere_data(bed)
    assert d.id.shape[0] == 20_000
    d_ratio = d.radius.max() / d.radius.min()
    assert 4.5 < d_ratio <= 5.0
    assert 0.5e-3 <= d.radius.min() and d.radius.max() <= 2.5e-3
    # the workload's time step is 20% of the Rayleigh time of the smallest sphere
    assert PSD.dt == pytest.approx(workloads.rayleigh_dt(d), rel=1e-6)
    # a settled bed: resting on the floor, at rest but for a few small spheres on its surface
    assert d.x[:, 2].min() < d.radius.max()
    speed = np.linalg.norm(d.v, axis=1)
    assert np.median(speed) < 1e-3 and np.mean(speed > 0.01) < 0.005


def _lammps(bed):
    lmp = LAMMPS(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    for line in workloads.lammps_lines(bed, "jkr", crosscheck=True, dt=PSD.dt,
                                       neighbor="multi", collections=PSD.collections):
        lmp.command(line)
    out = []
    for steps in (0, STEPS):
        lmp.command(f"run {steps}")
        n = lmp.get_natoms()
        order = np.argsort(np.array(lmp.numpy.extract_atom("id")[:n], dtype=np.int64))
        out.append((np.array(lmp.numpy.extract_atom("f")[:n])[order],
                    np.array(lmp.numpy.extract_atom("x")[:n])[order]))
    lmp.close()
    return out


def _jkrdem(bed):
    sim = workloads.build(bed, "jkr", crosscheck=True, dt=PSD.dt)
    out = []
    for steps in (0, STEPS):
        sim.run(steps)
        out.append((sim.extract("f"), sim.extract("x")))
    return out, sim.box.length.copy()


@pytest.fixture(scope="module")
def both(bed):
    mine, length = _jkrdem(bed)
    return _lammps(bed), mine, length


@needs_lammps
@pytest.mark.parametrize("at", [0, 1], ids=["step0", f"step{STEPS}"])
def test_psd_forces_equal_lammps(both, at):
    ref, mine, length = both
    f_ref, x_ref = ref[at]
    f, x = mine[at]
    scale = np.max(np.abs(f_ref))
    # positions agree to round-off (same velocity Verlet), so the forces may be compared;
    # wrapped coordinates: compare modulo the periodic box (x and y)
    dx = np.abs(x - x_ref)
    dx[:, :2] = np.minimum(dx[:, :2], length[:2] - dx[:, :2])
    assert np.max(dx) < 1e-12
    rel = np.abs(f - f_ref) / scale
    assert np.max(rel) <= 1e-9, f"max relative force difference {np.max(rel):.3g}"
    assert scale > 1e-6          # a real, loaded bed
