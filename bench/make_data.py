"""Generate the benchmark data files once (LAMMPS data format, read by both codes):
jkr-bed-100k (the shipped settled 10k bed tiled 5 × 2, as LAMMPS ``replicate 5 2 1``) and
pour-20k (dilute jittered lattice, volume fraction 0.05, at rest)."""
from __future__ import annotations

import math
import shutil

import numpy as np

from jkrdem.io.lammps_data import SphereData, read_sphere_data, tile, write_sphere_data
from workloads import DATA_DIR, SHIPPED_10K

RADIUS, DENSITY = 1e-3, 2500.0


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


def main() -> None:
    DATA_DIR.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(SHIPPED_10K, DATA_DIR / "jkr-bed-10k.data")
    if not (DATA_DIR / "jkr-bed-100k.data").exists():
        write_sphere_data(DATA_DIR / "jkr-bed-100k.data", tile(read_sphere_data(SHIPPED_10K), 5, 2))
    if not (DATA_DIR / "pour-20k.data").exists():
        write_sphere_data(DATA_DIR / "pour-20k.data", pour())
    print(f"benchmark data in {DATA_DIR}")


if __name__ == "__main__":
    main()
