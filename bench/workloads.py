"""The benchmark workloads of shared/bench/README.md and bench/README.md, for jkrdem, built from
the same LAMMPS data files LAMMPS reads (identical initial state, zero contact history).

``WORKLOADS`` names each one: data file, contact model, time step, walls, the LAMMPS input that
runs the same thing, and (for ``neighbor multi``) the LAMMPS collection bounds. The drum is
jkrdem alone (an STL mesh turning or a conveyor), built from a restart by script commands."""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import jkrdem
from jkrdem.io.lammps_data import SphereData, read_sphere_data

HERE = Path(__file__).resolve().parent
DATA_DIR = HERE / "data"
BEDS_DIR = HERE / "beds"          # committed beds (compressed), unpacked into DATA_DIR
REPO = HERE.parent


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
DT = 1.712273e-5          # 20% of the Rayleigh time (r = 1 mm)
PSD_DT = 8.563077e-06     # 20% of the Rayleigh time of the psd bed's smallest sphere (r = 0.5 mm)
SKIN = 2e-4
GAMMA = 0.05              # JKR surface energy (LAMMPS 'jkr ... 0.05'); w = 2γ
ETA_N0 = 8.47763e7        # LAMMPS viscoelastic damping giving e = 0.5 head-on (Hertz, 0.1 m/s)

MODELS = {
    "jkr": "model jkr/general tangential history",
    "hertz": "model hertz tangential history",
}


@dataclass(frozen=True)
class Workload:
    name: str
    data: str                   # file in DATA_DIR
    model: str                  # jkr | hertz
    dt: float = DT
    walls: str = "floor"        # floor: periodic x, y and a floor; box: 5 planes, all fixed
    lammps_input: str = "bench.in"
    collections: str = ""       # LAMMPS ``neigh_modify collection/interval`` arguments (multi)
    steps: int = 2000           # timed steps

    @property
    def path(self) -> Path:
        return DATA_DIR / self.data


WORKLOADS = {w.name: w for w in [
    *(Workload(f"{m}-bed-{size}", f"jkr-bed-{size}.data", m) for m in ("jkr", "hertz")
      for size in ("10k", "20k", "100k")),
    # one sphere of d = 20 mm in a settled bed of 20,000 of d = 2 mm (Hertz, friction 0.5)
    Workload("intruder", "intruder-20k.data", "hertz", lammps_input="intruder.in",
             collections="2 0.0021 0.0201"),
    # settled JKR bed of 20,000 lognormal spheres, r in [0.5, 2.5] mm (d_max/d_min ≈ 5)
    Workload("psd", "psd-20k.data", "jkr", dt=PSD_DT, lammps_input="psd.in",
             collections="3 0.0018 0.003 0.0051"),
    Workload("pour", "pour-20k.data", "jkr", steps=20_000),
    # 2000 JKR spheres falling from rest into a closed box (walls on 5 faces)
    Workload("small", "small-2k.data", "jkr", walls="box", lammps_input="small.in", steps=5000),
]}


def rayleigh_dt(data: SphereData, fraction: float = 0.2) -> float:
    """``fraction`` of jkrdem's Rayleigh time of the smallest sphere in ``data`` (E 1e7, ν 0.25)."""
    i = int(np.argmin(data.radius))
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.create_box((0, 0, 0), (1, 1, 1), 1, boundary=("p", "p", "f"))
    sim.add_particles([[0.5, 0.5, 0.5]], radius=float(data.radius[i]),
                      density=float(data.density[i]))
    sim.set_property("youngsModulus", "peratomtype", [1e7])
    sim.set_property("poissonsRatio", "peratomtype", [0.25])
    return fraction * float(sim.rayleigh_time())


def build(data: str | Path | SphereData, model: str, *, crosscheck: bool = False,
          threads: int | None = None, dt: float = DT, walls: str = "floor",
          neighbor: list[str] | None = None) -> jkrdem.Simulation:
    """jkrdem set-up of a bench workload from a data file (or data already in memory).
    ``crosscheck``: no damping, no friction and ``breakAt pulloff``, the configuration compared
    force by force with LAMMPS. ``walls``: ``floor`` (periodic x, y, floor at z = 0) or ``box``
    (all fixed, planes on the x and y faces of the data file's box and the floor). ``neighbor``:
    script lines (``neighbor ...``, ``neigh_modify ...``) applied after the set-up."""
    d = data if isinstance(data, SphereData) else read_sphere_data(data)
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.threads = threads
    sim.create_box(d.lo, d.hi, d.ntypes, boundary=("p", "p", "f") if walls == "floor" else "fff")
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
    sim.add_fix(jkrdem.PlaneWall("floor", text, "zplane", float(d.lo[2]), material_type=1))
    if walls == "box":
        for ax, name in enumerate("xy"):
            sim.add_fix(jkrdem.PlaneWall(f"{name}lo", text, f"{name}plane", float(d.lo[ax]),
                                         material_type=1))
            sim.add_fix(jkrdem.PlaneWall(f"{name}hi", text, f"{name}plane", float(d.hi[ax]),
                                         material_type=1))
    elif walls != "floor":
        raise ValueError(f"walls must be floor or box, got {walls!r}")
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("grav", 9.81, (0, 0, -1)))
    sim.set_neighbor(SKIN)
    for line in neighbor or ():
        sim.command(line)
    sim.dt = dt
    return sim


def build_workload(name: str, *, threads: int | None = None, neighbor: str = "default",
                   data: SphereData | None = None) -> jkrdem.Simulation:
    """jkrdem set-up of ``WORKLOADS[name]`` or of a drum case (``drum-move``, ``drum-conveyor``).
    ``neighbor``: ``default`` (jkrdem's own choice), ``bin``, or ``multi`` (with the workload's
    LAMMPS collection bounds)."""
    if name.startswith("drum-"):
        sim = jkrdem.Simulation(units="si", quiet=True)
        sim.threads = threads
        for line in drum_timed_lines(DATA_DIR / "drum-turning.restart", name[len("drum-"):]):
            sim.command(line)
        return sim
    w = WORKLOADS[name]
    lines = []
    if neighbor == "bin":
        lines = [f"neighbor {SKIN} bin"]
    elif neighbor == "multi":
        lines = [f"neighbor {SKIN} multi"]
        if w.collections:
            lines.append(f"neigh_modify collection/interval {w.collections}")
    elif neighbor != "default":
        raise ValueError(f"neighbor must be default, bin or multi, got {neighbor!r}")
    return build(w.path if data is None else data, w.model, threads=threads, dt=w.dt,
                 walls=w.walls, neighbor=lines)


def lammps_lines(data_file: str | Path, model: str, *, crosscheck: bool = False,
                 dt: float = DT, neighbor: str = "bin", collections: str = "") -> list[str]:
    """The LAMMPS set-up of the same workload (as shared/bench/lammps/bench.in), floor walls."""
    eta = 0.0 if crosscheck else ETA_N0
    normal = f"jkr 1e7 {eta} 0.25 {GAMMA}" if model == "jkr" else f"hertz/material 1e7 {eta} 0.25"
    tangential = "tangential linear_nohistory 0.0 0.0" if crosscheck else "tangential mindlin NULL 1.0 0.5"
    coeff = f"{normal} damping viscoelastic {tangential}"
    neigh = [f"neighbor {SKIN} {neighbor}"]
    if neighbor == "multi" and collections:
        # as lammps_inputs/intruder.in and psd.in: size collections, ghosts per collection
        neigh += [f"neigh_modify collection/interval {collections}",
                  "comm_modify mode multi reduce/multi"]
    return [
        "units si", "atom_style sphere", "atom_modify map array", "boundary p p f",
        "comm_modify vel yes", "newton on", f"read_data {data_file}",
        "pair_style granular", f"pair_coeff * * {coeff}",
        *neigh, "neigh_modify delay 0 every 1 check yes", f"timestep {dt}",
        "fix nve all nve/sphere", "fix grav all gravity 9.81 vector 0 0 -1",
        f"fix floor all wall/gran granular {coeff} zplane 0.0 NULL",
    ]


# -- the rotating drum (examples/drum), jkrdem alone ------------------------------------------
DRUM_STL = REPO / "examples" / "drum" / "meshes" / "drum.stl"
DRUM_PERIOD = 2.0                 # s per revolution: ω = π rad/s about +y
DRUM_OMEGA = 2.0 * math.pi / DRUM_PERIOD
DRUM_SETTLE_STEPS = 10_000        # fill and settle (0.35 s), as examples/drum/in.drum
DRUM_TURN_STEPS = 8_600           # then turn 0.30 s (54°): the bed is lifted and flowing
_DRUM_MODEL = "model jkr/general tangential history rolling_friction cdt"


def _drum_mesh_line(conveyor: bool) -> str:
    line = f"fix drum all mesh/surface/stress file {DRUM_STL} type 2"
    if conveyor:
        line += f" surface_ang_vel origin 0 0 0 axis 0 1 0 omega {DRUM_OMEGA!r}"
    return line


def _drum_fixes(conveyor: bool) -> list[str]:
    lines = [_drum_mesh_line(conveyor),
             f"fix walls all wall/gran {_DRUM_MODEL} mesh n_meshes 1 meshes drum",
             "fix integrate all nve/sphere", "fix gravity all gravity 9.81 vector 0 0 -1"]
    if not conveyor:
        lines.append("fix spin all move/mesh mesh drum rotate origin 0 0 0 axis 0 1 0 "
                     f"period {DRUM_PERIOD!r}")
    return lines


def drum_prepare_lines(restart: str | Path) -> list[str]:
    """examples/drum/in.drum without output: fill 2000 spheres, settle 10,000 steps, turn the
    drum (move/mesh rotate, period 2 s) for 8600 steps (0.30 s), write the restart."""
    return [
        "units si", "atom_style granular", "atom_modify map array", "boundary f f f",
        "newton off", "communicate single vel yes",
        "region box block -0.055 0.055 -0.012 0.012 -0.055 0.055 units box",
        "create_box 2 box", "neighbor 0.0005 bin", "neigh_modify delay 0",
        "fix m1 all property/global youngsModulus peratomtype 5e6 5e6",
        "fix m2 all property/global poissonsRatio peratomtype 0.25 0.25",
        "fix m3 all property/global coefficientRestitution peratomtypepair 2 0.4 0.4 0.4 0.4",
        "fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5",
        "fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.05 0.05 0.05 0.05",
        "fix m6 all property/global cohesionEnergyDensity peratomtypepair 2 0.05 0.02 0.02 0.02",
        f"pair_style gran {_DRUM_MODEL} settings breakAt critical", "pair_coeff * *",
        _drum_mesh_line(False),
        f"fix walls all wall/gran {_DRUM_MODEL} mesh n_meshes 1 meshes drum",
        "fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 "
        "radius constant 0.0015",
        "fix pdd all particledistribution/discrete 15485867 1 pts 1.0",
        "region inside cylinder y 0 0 0.046 -0.0085 0.0085 units box",
        "fix fill all insert/pack seed 32452843 distributiontemplate pdd maxattempt 500 "
        "insert_every once overlapcheck yes all_in yes particles_in_region 2000 region inside",
        "timestep 3.5e-5", "fix integrate all nve/sphere",
        "fix gravity all gravity 9.81 vector 0 0 -1",
        f"run {DRUM_SETTLE_STEPS}",
        "unfix fill",
        f"fix spin all move/mesh mesh drum rotate origin 0 0 0 axis 0 1 0 period {DRUM_PERIOD!r}",
        f"run {DRUM_TURN_STEPS}",
        f"write_restart {restart}",
    ]


def drum_timed_lines(restart: str | Path, motion: str) -> list[str]:
    """The turning state, then the drum either turning (``move``: ``move/mesh rotate``, the
    triangles move every step) or at rest with the same wall velocity as a conveyor
    (``conveyor``: ``surface_ang_vel``, ω = 2π/2 s about +y through the origin)."""
    if motion not in ("move", "conveyor"):
        raise ValueError(f"drum motion must be move or conveyor, got {motion!r}")
    return [f"read_restart {restart}", *_drum_fixes(motion == "conveyor")]
