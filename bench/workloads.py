"""The benchmark workloads of shared/bench/README.md, for jkrdem, built from the same LAMMPS
data files LAMMPS reads (identical initial state, zero contact history)."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

import jkrdem
from jkrdem.io.lammps_data import SphereData, read_sphere_data

HERE = Path(__file__).resolve().parent
DATA_DIR = HERE / "data"


def _shipped_bed() -> Path:
    """The settled 10k bed of shared/bench (beside the checkout, as CI lays it out), or where
    $JKRDEM_BENCH_10K points."""
    candidates = [os.environ.get("JKRDEM_BENCH_10K"),
                  Path(__file__).resolve().parents[2] / "shared" / "bench" / "data" / "jkr-bed-10k.data",
                  "/work/shared/bench/data/jkr-bed-10k.data"]
    for c in candidates:
        if c and Path(c).exists():
            return Path(c)
    return Path(candidates[1])


SHIPPED_10K = _shipped_bed()
DT = 1.712273e-5          # 20% of the Rayleigh time
SKIN = 2e-4
GAMMA = 0.05              # JKR surface energy (LAMMPS 'jkr ... 0.05'); w = 2γ
ETA_N0 = 8.47763e7        # LAMMPS viscoelastic damping giving e = 0.5 head-on (Hertz, 0.1 m/s)

MODELS = {
    "jkr": "model jkr/general tangential history",
    "hertz": "model hertz tangential history",
}


def build(data: str | Path | SphereData, model: str, *, crosscheck: bool = False,
          threads: int | None = None) -> jkrdem.Simulation:
    """jkrdem set-up of a bench workload from a data file (or data already in memory).
    ``crosscheck``: no damping, no friction and ``breakAt pulloff``, the configuration compared
    force by force with LAMMPS."""
    d = data if isinstance(data, SphereData) else read_sphere_data(data)
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.threads = threads
    sim.create_box(d.lo, d.hi, d.ntypes, boundary=("p", "p", "f"))
    sim.state.add(d.x, d.radius, d.density, type=d.type, v=d.v, omega=d.omega, ids=d.id)
    sim.state.image[:] = d.image
    sim.set_property("youngsModulus", "peratomtype", [1e7] * d.ntypes)
    sim.set_property("poissonsRatio", "peratomtype", [0.25] * d.ntypes)
    sim.set_property("coefficientRestitution", "peratomtypepair",
                     np.full((d.ntypes,) * 2, 1.0 if crosscheck else 0.5))
    sim.set_property("coefficientFriction", "peratomtypepair",
                     np.full((d.ntypes,) * 2, 0.0 if crosscheck else 0.5))
    text = MODELS[model]
    if model == "jkr":
        sim.set_property("cohesionEnergyDensity", "peratomtypepair", np.full((d.ntypes,) * 2, GAMMA))
        if crosscheck:
            text += " settings breakAt pulloff"
    sim.set_pair_model(text)
    sim.add_fix(jkrdem.PlaneWall("floor", text, "zplane", 0.0, material_type=1))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("grav", 9.81, (0, 0, -1)))
    sim.set_neighbor(SKIN)
    sim.dt = DT
    return sim


def lammps_lines(data_file: str | Path, model: str, *, crosscheck: bool = False) -> list[str]:
    """The LAMMPS set-up of the same workload (as shared/bench/lammps/bench.in)."""
    eta = 0.0 if crosscheck else ETA_N0
    normal = f"jkr 1e7 {eta} 0.25 {GAMMA}" if model == "jkr" else f"hertz/material 1e7 {eta} 0.25"
    tangential = "tangential linear_nohistory 0.0 0.0" if crosscheck else "tangential mindlin NULL 1.0 0.5"
    coeff = f"{normal} damping viscoelastic {tangential}"
    return [
        "units si", "atom_style sphere", "atom_modify map array", "boundary p p f",
        "comm_modify vel yes", "newton on", f"read_data {data_file}",
        "pair_style granular", f"pair_coeff * * {coeff}",
        f"neighbor {SKIN} bin", "neigh_modify delay 0 every 1 check yes", f"timestep {DT}",
        "fix nve all nve/sphere", "fix grav all gravity 9.81 vector 0 0 -1",
        f"fix floor all wall/gran granular {coeff} zplane 0.0 NULL",
    ]
