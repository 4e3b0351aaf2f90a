"""Mesh walls against primitive walls: the same 100k JKR bed in a box closed by 5 primitive
planes, and in a box mesh of ~10k triangles (open top), cost per particle-step.

    NUMBA_NUM_THREADS=1 python bench/mesh_walls.py --threads 1          # -> bench/results/mesh.json
    python bench/mesh_walls.py --threads 1 --steps 100 --repeats 3 --tile 5 2 --out /tmp/m.json

Acceptance target (issue 5): the mesh box costs ≤ 1.3× the primitive box per step.

Workload: the shipped settled 10k bed (shared/bench) tiled 5 × 2 in memory (100k particles,
0.22 × 0.088 m, bed 35 mm deep), model and material as the jkr-bed benchmark (`jkr/general`,
`tangential history`, E = 10 MPa, γ = 0.05, Δt = 20% of the Rayleigh time, skin 0.2 mm). The
periodic bed is put in a fixed box: side walls at x = -r, x = Lx + r, y = -r, y = Ly + r (one
radius outside the old periodic faces, so no particle starts overlapping a side wall; the
particles at the sides lose their periodic neighbours and relax a little, the same in both
cases) and the floor at z = 0, where the bed rests. Primitive case: 5 `PlaneWall`s. Mesh case:
one `MeshWall` on :func:`jkrdem.walls.shapes.box` of the same five faces (open top), cut into
cells of about 3.3 mm (≈ 1.7 diameters) for ~10k triangles. The walls' material type is the
particles' (type 1), as the jkr-bed floor.

Both simulations live in the same process: each is set up and warmed up (kernels compiled,
forces, list and triangle candidates built), then timed A B A B A B (``--repeats`` pairs of
``--steps`` steps each, alternating so both see the same machine), medians reported. For the
profile, the walls' ``post_force`` and the triangle candidate rebuild
(``neighbor/triangles.py:triangle_candidates``) are timed from outside, per call.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402

import jkrdem  # noqa: E402
from jkrdem.io.lammps_data import SphereData, read_sphere_data, tile  # noqa: E402
from jkrdem.walls import MeshSurface, MeshWall, PlaneWall, TriangleMesh, shapes  # noqa: E402
import jkrdem.walls.mesh_wall as mesh_wall_module  # noqa: E402
from workloads import DT, GAMMA, MODELS, SHIPPED_10K, SKIN  # noqa: E402
from machine_info import machine  # noqa: E402

TARGET_RATIO = 1.3
MODEL = MODELS["jkr"]


def bed(nx: int, ny: int) -> SphereData:
    return tile(read_sphere_data(SHIPPED_10K), nx, ny)


def walls_box(d: SphereData) -> tuple[np.ndarray, np.ndarray]:
    """The closed box (lo, hi): side walls one radius outside the periodic faces, floor at 0."""
    r = float(d.radius.max())
    lo = np.array([d.lo[0] - r, d.lo[1] - r, 0.0])
    hi = np.array([d.hi[0] + r, d.hi[1] + r, d.hi[2]])
    return lo, hi


def mesh_cells(lo, hi, triangles: int) -> tuple[int, int, int]:
    """Cells per edge (per axis) of an open-top box mesh of about ``triangles`` triangles with
    square-ish cells: 2 (nx ny + 2 ny nz + 2 nx nz) = triangles."""
    L = np.asarray(hi) - np.asarray(lo)
    area = L[0] * L[1] + 2 * L[1] * L[2] + 2 * L[0] * L[2]
    h = np.sqrt(2 * area / triangles)
    return tuple(int(k) for k in np.maximum(1, np.rint(L / h)))


def build(d: SphereData, walls: str, triangles: int, threads: int | None):
    lo, hi = walls_box(d)
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.threads = threads
    margin = 2 * float(d.radius.max())
    sim.create_box(lo - [margin, margin, 0.0], hi + [margin, margin, 0.0], d.ntypes,
                   boundary=("f", "f", "f"))
    sim.state.add(d.x, d.radius, d.density, type=d.type, v=d.v, omega=d.omega, ids=d.id)
    sim.set_property("youngsModulus", "peratomtype", [1e7])
    sim.set_property("poissonsRatio", "peratomtype", [0.25])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[0.5]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[0.5]])
    sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[GAMMA]])
    sim.set_pair_model(MODEL)
    info = {}
    if walls == "planes":
        planes = [("xlo", "xplane", lo[0]), ("xhi", "xplane", hi[0]), ("ylo", "yplane", lo[1]),
                  ("yhi", "yplane", hi[1]), ("floor", "zplane", 0.0)]
        for wid, plane, pos in planes:
            sim.add_fix(PlaneWall(wid, MODEL, plane, float(pos), material_type=1))
        info["walls"] = "5 primitive planes"
    else:
        n = mesh_cells(lo, hi, triangles)
        tris = shapes.box(lo, hi, n, open_top=True)
        sim.add_fix(MeshSurface("box", TriangleMesh(tris, 1, name="box")))
        sim.add_fix(MeshWall("walls", MODEL, ["box"]))
        edge = (hi - lo) / np.array(n)
        info.update(walls="box mesh, open top", triangles=int(len(tris)),
                    cells_per_edge=list(n), cell_mm=[round(float(e) * 1e3, 3) for e in edge])
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("grav", 9.81, (0, 0, -1)))
    sim.set_neighbor(SKIN)
    sim.dt = DT
    return sim, info


class Timers:
    """Seconds spent in the walls' post_force and in triangle candidate rebuilds, per sim."""

    def __init__(self):
        self.wall_s = 0.0
        self.cand_s = 0.0
        self.cand_calls = 0

    def wrap_walls(self, sim):
        for fix in sim.fixes.values():
            if isinstance(fix, (PlaneWall, MeshWall)):
                inner = fix.post_force

                def timed(s, update, _inner=inner):
                    t = time.perf_counter()
                    _inner(s, update)
                    self.wall_s += time.perf_counter() - t
                fix.post_force = timed

    def reset(self):
        self.wall_s = self.cand_s = 0.0
        self.cand_calls = 0


_ACTIVE: list[Timers] = []
_original_candidates = mesh_wall_module.triangle_candidates


def _timed_candidates(*args, **kw):
    t = time.perf_counter()
    out = _original_candidates(*args, **kw)
    if _ACTIVE:
        _ACTIVE[0].cand_s += time.perf_counter() - t
        _ACTIVE[0].cand_calls += 1
    return out


mesh_wall_module.triangle_candidates = _timed_candidates


def timed_run(sim, timers: Timers, steps: int) -> dict:
    timers.reset()
    _ACTIVE[:] = [timers]
    builds0 = sim.neighbor.builds
    c = time.process_time()
    t = time.perf_counter()
    sim.run(steps)
    wall = time.perf_counter() - t
    cpu = time.process_time() - c
    _ACTIVE.clear()
    n = sim.state.n
    per = 1e9 / (n * steps)
    row = {"seconds": wall, "ns_per_particle_step": wall * per,
           "cpu_ns_per_particle_step": cpu * per, "loadavg_1min": os.getloadavg()[0],
           "walls_ns_per_particle_step": timers.wall_s * per,
           "list_builds": sim.neighbor.builds - builds0}
    if timers.cand_calls:
        row.update(candidate_rebuilds=timers.cand_calls,
                   candidates_ns_per_particle_step=timers.cand_s * per)
    return row


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--steps", type=int, default=200, help="steps per timed run")
    p.add_argument("--repeats", type=int, default=3, help="A B pairs")
    p.add_argument("--warmup", type=int, default=20, help="steps before timing, per case")
    p.add_argument("--triangles", type=int, default=10_000)
    p.add_argument("--tile", nargs=2, type=int, default=(5, 2), help="copies of the 10k bed")
    p.add_argument("--out", type=Path, default=HERE / "results" / "mesh.json")
    args = p.parse_args(argv)
    started = machine()
    d = bed(*args.tile)
    cases = {}
    for name in ("planes", "mesh"):
        t = time.perf_counter()
        sim, info = build(d, name, args.triangles, args.threads)
        sim.run(0)
        timers = Timers()
        timers.wrap_walls(sim)
        sim.run(args.warmup)            # compiles on a cold cache; settles the side relaxation
        cases[name] = {"sim": sim, "timers": timers, "info": info, "rows": [],
                       "setup_s": time.perf_counter() - t}
        print(f"{name}: {sim.state.n} particles, {info}, set-up + warm-up "
              f"{cases[name]['setup_s']:.1f} s", flush=True)
    for k in range(args.repeats):
        for name in ("planes", "mesh"):
            c = cases[name]
            row = timed_run(c["sim"], c["timers"], args.steps)
            c["rows"].append(row)
            print(f"  repeat {k + 1} {name:6s}: {row['ns_per_particle_step']:.0f} ns/particle-step "
                  f"(CPU {row['cpu_ns_per_particle_step']:.0f}; walls {row['walls_ns_per_particle_step']:.0f}, list builds "
                  f"{row['list_builds']}, candidate rebuilds {row.get('candidate_rebuilds', '-')})",
                  flush=True)
    out = {"machine": started, "args": {k: str(v) for k, v in vars(args).items()},
           "model": MODEL, "dt": DT, "skin": SKIN, "target_ratio": TARGET_RATIO}
    for name, c in cases.items():
        rows = c["rows"]
        out[name] = {"n": c["sim"].state.n, **c["info"], "runs": rows,
                     "ns_per_particle_step_median": statistics.median(
                         r["ns_per_particle_step"] for r in rows),
                     "cpu_ns_per_particle_step_median": statistics.median(
                         r["cpu_ns_per_particle_step"] for r in rows),
                     "walls_ns_per_particle_step_median": statistics.median(
                         r["walls_ns_per_particle_step"] for r in rows),
                     "wall_contacts": int(_wall_contacts(c["sim"]))}
    ratios = [m["ns_per_particle_step"] / p_["ns_per_particle_step"]
              for p_, m in zip(out["planes"]["runs"], out["mesh"]["runs"])]
    out["ratio_per_pair"] = ratios
    cpu_ratios = [m["cpu_ns_per_particle_step"] / p_["cpu_ns_per_particle_step"]
                  for p_, m in zip(out["planes"]["runs"], out["mesh"]["runs"])]
    out["cpu_ratio_per_pair"] = cpu_ratios
    out["cpu_ratio_median"] = statistics.median(cpu_ratios)
    out["ratio_median"] = statistics.median(ratios)
    out["ratio_of_medians"] = (out["mesh"]["ns_per_particle_step_median"]
                               / out["planes"]["ns_per_particle_step_median"])
    out["meets_target"] = out["ratio_median"] <= TARGET_RATIO
    print(f"planes {out['planes']['ns_per_particle_step_median']:.0f} ns/particle-step, mesh "
          f"{out['mesh']['ns_per_particle_step_median']:.0f}: ratio {out['ratio_median']:.3f} "
          f"(pairs {', '.join(f'{r:.3f}' for r in ratios)}; target <= {TARGET_RATIO}); on CPU "
          f"time {out['cpu_ratio_median']:.3f} (pairs {', '.join(f'{r:.3f}' for r in cpu_ratios)})",
          flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1))
    print(f"results written to {args.out}")
    return out


def _wall_contacts(sim) -> int:
    total = 0
    for fix in sim.fixes.values():
        if isinstance(fix, MeshWall):
            total += fix.contact_count()
        elif isinstance(fix, PlaneWall):
            from jkrdem.contact.history import ACTIVE
            total += int(np.count_nonzero(sim.state.field(fix.history_field)[:, ACTIVE]))
    return total


if __name__ == "__main__":
    main()
