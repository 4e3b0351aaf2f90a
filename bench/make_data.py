"""Generate the benchmark data files once (LAMMPS data format, read by both codes) into
bench/data/ (gitignored); each is skipped when it exists already.

- jkr-bed-10k: the settled bed shipped in shared/bench (copied); jkr-bed-20k (tiled 2 × 1, the
  monodisperse bed of the intruder's and psd's N) and jkr-bed-100k (tiled 5 × 2, as LAMMPS
  ``replicate 5 2 1``).
- pour-20k: 20,000 spheres on a dilute jittered lattice (volume fraction 0.05), at rest.
- intruder-20k: 20,000 spheres of d = 2 mm and one of d = 20 mm in a 61.6 × 61.6 mm periodic
  box: a jittered lattice (spacing 2.2 mm) with the sites around the intruder removed, settled by
  LAMMPS (lammps_inputs/settle.in: frictionless Hertz with the intruder held, then Hertz with
  friction), about 6 CPU-minutes, once.
- psd-20k: the settled polydisperse JKR bed, unpacked from the committed beds/psd-20k.data.gz
  (``--regenerate-psd`` makes it again: random sequential packing of lognormal radii, then
  LAMMPS settling and relaxing, about 15-20 CPU-minutes).
- small-2k: 2000 spheres on a jittered lattice (spacing 3 mm, volume fraction 0.155) in a closed
  30 × 30 mm box, at rest.
- drum-turning.restart: the rotating drum of examples/drum, filled, settled and turned for 0.3 s
  by jkrdem (workloads.drum_prepare_lines), the start of both timed drum cases.
"""
from __future__ import annotations

import argparse
import gzip
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from jkrdem.io.lammps_data import SphereData, read_sphere_data, tile, write_sphere_data
import workloads
from workloads import BEDS_DIR, DATA_DIR, SHIPPED_10K

RADIUS, DENSITY = 1e-3, 2500.0
HERE = Path(__file__).resolve().parent


def _spheres(lo, hi, x, radius, v=None) -> SphereData:
    n = x.shape[0]
    zeros = np.zeros((n, 3))
    return SphereData(1, np.asarray(lo, float), np.asarray(hi, float), np.arange(1, n + 1),
                      np.ones(n, np.int32), np.asarray(radius, float), np.full(n, DENSITY), x,
                      np.zeros((n, 3), np.int32), zeros.copy() if v is None else v, zeros.copy())


def _lattice(nx, ny, nz, pitch, rng, jitter):
    g = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"),
                 -1).reshape(-1, 3)
    g = g[np.lexsort((g[:, 0], g[:, 1], g[:, 2]))]
    x = (g + 0.5) * np.asarray(pitch, float)
    return x + rng.uniform(-jitter, jitter, x.shape)


def pour(n: int = 20_000, fraction: float = 0.05, side: float = 0.044, seed: int = 2026) -> SphereData:
    spacing = RADIUS * (4.0 / 3.0 * math.pi / fraction) ** (1.0 / 3.0)
    per_row = int(side // spacing)
    layers = math.ceil(n / per_row ** 2)
    g = np.stack(np.meshgrid(np.arange(per_row), np.arange(per_row), np.arange(layers),
                             indexing="ij"), -1).reshape(-1, 3)[:n]
    g = g[np.lexsort((g[:, 0], g[:, 1], g[:, 2]))][:n]
    rng = np.random.default_rng(seed)
    pitch = side / per_row
    x = (g + 0.5) * np.array([pitch, pitch, spacing])
    x += rng.uniform(-0.25, 0.25, x.shape) * (pitch - 2 * RADIUS)
    hi = np.array([side, side, (layers + 1) * spacing])
    zeros = np.zeros((n, 3))
    return SphereData(1, np.zeros(3), hi, np.arange(1, n + 1), np.ones(n, np.int32),
                      np.full(n, RADIUS), np.full(n, DENSITY), x, np.zeros((n, 3), np.int32),
                      zeros.copy(), zeros.copy())


# -- intruder ---------------------------------------------------------------------------------
INTRUDER_R = 10e-3
INTRUDER_CELLS, INTRUDER_LAYERS, INTRUDER_PITCH = 28, 27, 2.2e-3
INTRUDER_Z = 16e-3          # the intruder's centre in the lattice (held there in phase A)


def intruder_start(n_small: int = 20_000, seed: int = 2027) -> SphereData:
    """Jittered lattice (spacing 2.2 mm, ±0.1 mm) of 28 × 28 × 27 sites in a 61.6 × 61.6 mm
    periodic box, the sites within 11.2 mm of the intruder's centre removed, then random sites
    removed until ``n_small`` remain; the intruder (d = 20 mm) is the last id."""
    rng = np.random.default_rng(seed)
    a, nc, nz = INTRUDER_PITCH, INTRUDER_CELLS, INTRUDER_LAYERS
    x = _lattice(nc, nc, nz, a, rng, 1e-4)
    centre = np.array([nc * a / 2, nc * a / 2, INTRUDER_Z])
    x = x[np.linalg.norm(x - centre, axis=1) > INTRUDER_R + RADIUS + 2e-4]
    if x.shape[0] < n_small:
        raise ValueError(f"only {x.shape[0]} lattice sites around the intruder")
    keep = np.sort(rng.choice(x.shape[0], n_small, replace=False))
    x = np.vstack([x[keep], centre])
    radius = np.r_[np.full(n_small, RADIUS), INTRUDER_R]
    return _spheres([0, 0, 0], [nc * a, nc * a, (nz + 2) * a], x, radius)


# -- psd --------------------------------------------------------------------------------------
PSD_MEDIAN, PSD_SIGMA, PSD_RMIN, PSD_RMAX = 1e-3, 0.35, 0.5e-3, 2.5e-3
PSD_SIDE = 0.07


def psd_radii(n: int, rng) -> np.ndarray:
    """Lognormal radii (median 1 mm, σ_ln = 0.35) truncated to [0.5, 2.5] mm by redrawing,
    rounded to 0.1 µm so that the data file holds them exactly in a few digits."""
    r = np.empty(0)
    while r.size < n:
        draw = PSD_MEDIAN * np.exp(PSD_SIGMA * rng.standard_normal(2 * n))
        r = np.r_[r, draw[(draw >= PSD_RMIN) & (draw <= PSD_RMAX)]]
    return np.round(r[:n], 7)


def _rsa_kernel():
    import numba

    @numba.njit(cache=True)
    def rsa(radii, lx, ly, height, seed, maxtry, gap):
        """Random sequential placement (largest first as given) in a box periodic in x and y,
        a floor at 0 and a ceiling at ``height``; cells of the largest diameter."""
        np.random.seed(seed)
        n = radii.shape[0]
        cell = 2.0 * radii.max() + gap
        nx, ny, nz = int(lx // cell), int(ly // cell), int(height // cell)
        hx, hy, hz = lx / nx, ly / ny, height / nz
        cap = 512
        members = np.full((nx, ny, nz, cap), -1, np.int32)
        count = np.zeros((nx, ny, nz), np.int32)
        x = np.zeros((n, 3))
        for i in range(n):
            r = radii[i]
            placed = False
            for _ in range(maxtry):
                px = np.random.random() * lx
                py = np.random.random() * ly
                pz = r + np.random.random() * (height - 2.0 * r)
                ci, cj = min(int(px / hx), nx - 1), min(int(py / hy), ny - 1)
                ck = min(int(pz / hz), nz - 1)
                ok = True
                for di in range(-1, 2):
                    if not ok:
                        break
                    a = (ci + di) % nx
                    for dj in range(-1, 2):
                        if not ok:
                            break
                        b = (cj + dj) % ny
                        for dk in range(-1, 2):
                            c = ck + dk
                            if c < 0 or c >= nz:
                                continue
                            for m in range(count[a, b, c]):
                                j = members[a, b, c, m]
                                dx = px - x[j, 0]
                                dx -= lx * np.rint(dx / lx)
                                dy = py - x[j, 1]
                                dy -= ly * np.rint(dy / ly)
                                dz = pz - x[j, 2]
                                s = r + radii[j] + gap
                                if dx * dx + dy * dy + dz * dz < s * s:
                                    ok = False
                                    break
                            if not ok:
                                break
                if ok:
                    if count[ci, cj, ck] == cap:
                        return x, i
                    x[i, 0], x[i, 1], x[i, 2] = px, py, pz
                    members[ci, cj, ck, count[ci, cj, ck]] = i
                    count[ci, cj, ck] += 1
                    placed = True
                    break
            if not placed:
                return x, i
        return x, n

    return rsa


def psd_start(n: int = 20_000, fraction: float = 0.3, seed: int = 2028) -> SphereData:
    """``n`` lognormal spheres placed at random without overlap (volume fraction ``fraction``)
    in a 70 × 70 mm periodic box above the floor, at rest, ids in order of height."""
    rng = np.random.default_rng(seed)
    radii = np.sort(psd_radii(n, rng))[::-1].copy()
    volume = float(np.sum(4.0 / 3.0 * np.pi * radii ** 3))
    height = volume / fraction / PSD_SIDE ** 2
    x, placed = _rsa_kernel()(radii, PSD_SIDE, PSD_SIDE, height, seed, 200_000, 1e-5)
    if placed < n:
        raise RuntimeError(f"random packing placed only {placed} of {n} spheres")
    order = np.argsort(x[:, 2], kind="stable")
    return _spheres([0, 0, 0], [PSD_SIDE, PSD_SIDE, height + 4 * PSD_RMAX], x[order],
                    radii[order])


def write_compact(path: Path, d: SphereData) -> None:
    """The data file with fewer digits (positions to 1e-10 m, diameters as rounded, velocities
    to 3 digits), gzipped: what is committed. Both codes read the unpacked file."""
    lines = ["LAMMPS data file: settled psd bed (bench/make_data.py)", "",
             f"{d.id.shape[0]} atoms", f"{d.ntypes} atom types", ""]
    for ax, name in enumerate("xyz"):
        lines.append(f"{float(d.lo[ax])!r} {float(d.hi[ax])!r} {name}lo {name}hi")
    lines += ["", "Atoms # sphere", ""]
    for i in range(d.id.shape[0]):
        x = d.x[i]
        lines.append(f"{d.id[i]} {d.type[i]} {2 * d.radius[i]:.7g} {d.density[i]:g} "
                     f"{x[0]:.10f} {x[1]:.10f} {x[2]:.10f} {d.image[i, 0]} {d.image[i, 1]} "
                     f"{d.image[i, 2]}")
    lines += ["", "Velocities", ""]
    for i in range(d.id.shape[0]):
        lines.append(f"{d.id[i]} " + " ".join(f"{c:.3g}" for c in (*d.v[i], *d.omega[i])))
    with gzip.open(path, "wt", compresslevel=9) as fh:
        fh.write("\n".join(lines) + "\n")


# -- small ------------------------------------------------------------------------------------
def small(n: int = 2000, per_row: int = 10, pitch: float = 3e-3, seed: int = 2029) -> SphereData:
    """``n`` spheres (r = 1 mm) on a jittered lattice, ``per_row``² per layer, ±0.25 mm jitter,
    at rest in a closed box of side per_row × pitch (walls on the box faces, open top)."""
    rng = np.random.default_rng(seed)
    layers = math.ceil(n / per_row ** 2)
    x = _lattice(per_row, per_row, layers, pitch, rng, 0.25 * (pitch - 2 * RADIUS))[:n]
    side = per_row * pitch
    return _spheres([0, 0, 0], [side, side, (layers + 1) * pitch], x, np.full(n, RADIUS))


# -- settling (LAMMPS) ------------------------------------------------------------------------
def _lammps(input_file: str, variables: dict, out: Path, what: str, ranks: int = 1) -> None:
    import lammps_env
    cmd = lammps_env.lmp_command(ranks) + ["-in", str(HERE / "lammps_inputs" / input_file)]
    for name, value in {**variables, "OUT": str(out)}.items():
        cmd += ["-var", name, str(value)]
    print(f"{what} {out.name} with LAMMPS ...", flush=True)
    proc = subprocess.run(cmd + ["-log", "none", "-nocite"], env=lammps_env.lmp_env(),
                          capture_output=True, text=True)
    if proc.returncode != 0 or not out.exists():
        raise RuntimeError(f"LAMMPS failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-2000:]}")
    print("\n".join(l for l in proc.stdout.splitlines()
                    if l.strip()[:1].isdigit() or "Loop time" in l), flush=True)


def lammps_settle(start: SphereData, out: Path, *, dt: float, na: int, nb: int, model: str,
                  coll: str, freeze: int = 0, ranks: int = 1) -> None:
    """lammps_inputs/settle.in on ``start``: ``na`` steps frictionless Hertz (particle
    ``freeze`` held), then ``nb`` steps of the full ``model``."""
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "start.data"
        write_sphere_data(src, start)
        _lammps("settle.in", {"IN": src, "DT": repr(dt), "NA": na, "NB": nb, "MODEL": model,
                              "COLL": coll, "FREEZE": freeze}, out,
                f"settling ({na} + {nb} steps)", ranks)


def lammps_relax(src: Path, out: Path, *, dt: float, steps: int, model: str, coll: str,
                 ranks: int = 1) -> None:
    """lammps_inputs/relax.in: from rest (v = ω = 0), ``steps`` steps of the full model."""
    _lammps("relax.in", {"IN": src, "DT": repr(dt), "NSTEP": steps, "MODEL": model,
                         "COLL": coll}, out, f"relaxing from rest ({steps} steps)", ranks)


def make_intruder(path: Path) -> None:
    start = intruder_start()
    lammps_settle(start, path, dt=workloads.DT, na=12_000, nb=6_000, model="hertz",
                  coll=workloads.WORKLOADS["intruder"].collections, freeze=int(start.id[-1]))


def make_psd(path: Path, packed: Path) -> None:
    """Generate, settle and pack the psd bed (``--regenerate-psd``)."""
    start = psd_start()
    dt = float(f"{workloads.rayleigh_dt(start):.7g}")     # as workloads.PSD_DT
    print(f"psd: {start.id.shape[0]} spheres, r {start.radius.min():.4g} .. "
          f"{start.radius.max():.4g} m, dt {dt:.7g} s", flush=True)
    raw = path.with_name("psd-20k.full.data")
    coll = workloads.WORKLOADS["psd"].collections
    lammps_settle(start, raw, dt=dt, na=24_000, nb=8_000, model="jkr", coll=coll)
    relax_psd(raw, path, packed, dt)


def relax_psd(raw: Path, path: Path, packed: Path, dt: float) -> None:
    """Stop the few spheres still rolling on the free surface: from rest, 3000 steps JKR."""
    relaxed = path.with_name("psd-20k.relaxed.data")
    lammps_relax(raw, relaxed, dt=dt, steps=3000, model="jkr",
                 coll=workloads.WORKLOADS["psd"].collections)
    packed.parent.mkdir(parents=True, exist_ok=True)
    write_compact(packed, read_sphere_data(relaxed))


def make_drum(path: Path) -> None:
    import jkrdem
    print("preparing the turning drum with jkrdem ...", flush=True)
    sim = jkrdem.Simulation(units="si", quiet=True)
    for line in workloads.drum_prepare_lines(path):
        sim.command(line)


def unpack(packed: Path, path: Path) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with gzip.open(packed, "rb") as src, open(tmp, "wb") as dst:
        shutil.copyfileobj(src, dst)
    tmp.replace(path)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description="write the benchmark data files to bench/data/")
    p.add_argument("--regenerate-psd", action="store_true",
                   help="pack and settle the psd bed again and rewrite beds/psd-20k.data.gz")
    p.add_argument("--only", nargs="+", help="only these files (names without .data)")
    args = p.parse_args(argv)
    DATA_DIR.mkdir(parents=True, exist_ok=True)
    want = (lambda name: args.only is None or name in args.only)
    shutil.copyfile(SHIPPED_10K, DATA_DIR / "jkr-bed-10k.data")
    for name, nx, ny in (("jkr-bed-20k", 2, 1), ("jkr-bed-100k", 5, 2)):
        if want(name) and not (DATA_DIR / f"{name}.data").exists():
            write_sphere_data(DATA_DIR / f"{name}.data", tile(read_sphere_data(SHIPPED_10K), nx, ny))
    if want("pour-20k") and not (DATA_DIR / "pour-20k.data").exists():
        write_sphere_data(DATA_DIR / "pour-20k.data", pour())
    if want("small-2k") and not (DATA_DIR / "small-2k.data").exists():
        write_sphere_data(DATA_DIR / "small-2k.data", small())
    psd, packed = DATA_DIR / "psd-20k.data", BEDS_DIR / "psd-20k.data.gz"
    if args.regenerate_psd:
        make_psd(psd, packed)
    if want("psd-20k") and (args.regenerate_psd or not psd.exists()):
        unpack(packed, psd)
    if want("intruder-20k") and not (DATA_DIR / "intruder-20k.data").exists():
        make_intruder(DATA_DIR / "intruder-20k.data")
    if want("drum-turning") and not (DATA_DIR / "drum-turning.restart").exists():
        make_drum(DATA_DIR / "drum-turning.restart")
    print(f"benchmark data in {DATA_DIR}")


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    main()
