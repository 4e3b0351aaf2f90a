"""Dynamic angle of repose of in.drum, from its particle dumps (post/drum.pvd).

    python plot.py [post/drum.pvd] [--spin-start 0.42]    -> drum.png, prints the angle

For every snapshot after the drum started turning: in columns 6 mm (two diameters) wide along x,
the free surface is the highest particle top (z + r) below which the next 6 mm hold at least a
third of a dense packing (so particles in flight over the bed, or stuck to the wall above it,
do not count). A straight line z = a x + b is fitted to the surface points that lie at least
10 mm (0.2 R) inside the drum wall, the central part of the chord; the angle of repose is
atan(-a) (the drum turns about +y, so its wall moves along -x at the bottom and lifts the bed on
the -x side). The printed value is the mean over the snapshots of the steady part (from 0.6 s
after the start of the rotation), with its standard deviation.
"""
from __future__ import annotations

import argparse
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

R_DRUM = 0.05          # meshes/drum.stl
DEPTH = 0.02           # drum length along y
COLUMN = 0.006         # column width and depth of the density window (two diameters)
PACKING = 0.55         # dense bed, for the expected count in a window


def series(pvd: Path) -> list[tuple[float, Path]]:
    root = ET.parse(pvd).getroot()
    return [(float(d.get("timestep")), pvd.parent / d.get("file")) for d in root.iter("DataSet")]


def surface_points(x: np.ndarray, z: np.ndarray, r: np.ndarray) -> np.ndarray:
    """(x, z) of the free surface, one point per column."""
    top = z + r
    v_p = 4.0 / 3.0 * math.pi * float(np.mean(r)) ** 3
    need = max(3, int(PACKING * COLUMN * DEPTH * COLUMN / v_p / 3))
    edges = np.arange(-R_DRUM, R_DRUM + 1e-12, COLUMN)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        t = np.sort(top[(x >= lo) & (x < hi)])[::-1]
        for k, zt in enumerate(t):
            # particles with top in [zt - COLUMN, zt]: t is descending, so they follow k
            below = np.searchsorted(-t, -(zt - COLUMN), side="right") - k
            if below >= need:
                out.append((0.5 * (lo + hi), zt))
                break
    return np.array(out).reshape(-1, 2)


def fit(points: np.ndarray) -> tuple[float, float, np.ndarray]:
    """Slope and intercept of the line through the central surface points, and those points."""
    keep = np.hypot(points[:, 0], points[:, 1]) < R_DRUM - 0.2 * R_DRUM
    p = points[keep]
    if len(p) < 3:
        return math.nan, math.nan, p
    a, b = np.polyfit(p[:, 0], p[:, 1], 1)
    return float(a), float(b), p


def main(argv=None) -> float:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pvd", nargs="?", default="post/drum.pvd")
    ap.add_argument("--spin-start", type=float, default=0.35,
                    help="time the drum starts turning (s); in.drum: 10000 steps of 3.5e-5 s")
    ap.add_argument("--steady-after", type=float, default=0.6,
                    help="seconds of rotation before the surface is taken as steady")
    args = ap.parse_args(argv)
    times, angles, last = [], [], None
    for t, path in series(Path(args.pvd)):
        if t <= args.spin_start + 1e-9:
            continue
        m = meshio.read(path)
        x, z = m.points[:, 0], m.points[:, 2]
        pts = surface_points(x, z, m.point_data["radius"])
        a, b, used = fit(pts)
        times.append(t - args.spin_start)
        angles.append(math.degrees(math.atan(-a)))
        last = (x, z, pts, used, a, b, t)
    if not times:
        raise SystemExit(f"{args.pvd}: no snapshot after the start of the rotation")
    times, angles = np.array(times), np.array(angles)
    steady = times >= args.steady_after
    if not steady.any():
        steady = times == times.max()
    mean, std = float(np.mean(angles[steady])), float(np.std(angles[steady]))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    ax1.plot(times, angles, "o-", ms=3)
    ax1.axvspan(times[steady].min(), times.max(), color="0.9", label="steady: averaged")
    ax1.axhline(mean, color="k", lw=0.8, label=f"mean {mean:.1f}°")
    ax1.set_xlabel("time since the drum started turning (s)")
    ax1.set_ylabel("angle of the free surface (°)")
    ax1.legend()
    x, z, pts, used, a, b, t = last
    ax2.add_patch(plt.Circle((0, 0), R_DRUM * 1e3, fill=False, color="0.5"))
    ax2.scatter(x * 1e3, z * 1e3, s=2, c="0.6")
    ax2.plot(pts[:, 0] * 1e3, pts[:, 1] * 1e3, "b.", label="surface")
    xs = np.array([used[:, 0].min(), used[:, 0].max()])
    ax2.plot(xs * 1e3, (a * xs + b) * 1e3, "r-", label=f"fit: {math.degrees(math.atan(-a)):.1f}°")
    ax2.set_aspect("equal")
    ax2.set_xlabel("x (mm)")
    ax2.set_ylabel("z (mm)")
    ax2.set_title(f"last snapshot: {t - args.spin_start:.2f} s of rotation")
    ax2.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig("drum.png", dpi=120)
    print(f"dynamic angle of repose {mean:.1f} deg (std {std:.1f} over {int(steady.sum())} "
          f"snapshots, {times[steady].min():.2f} to {times.max():.2f} s of rotation) -> drum.png")
    return mean


if __name__ == "__main__":
    main()
