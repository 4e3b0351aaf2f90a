"""Static angle of repose of in.heap, from its last particle dump (post/heap.pvd).

    python plot.py [post/heap.pvd]       -> heap.png, prints the angle

The heap's axis is the vertical through the particles' centre of mass. Around it, the heap is
cut into 8 sectors of 45 degrees; in each sector the surface height h(ρ) at the distance ρ from
the axis is the highest particle top (z + r) in radial bins of one diameter. A straight line is
fitted to h(ρ) on the flank, outward of the top, where h lies between 20% and 80% of the heap's
height and at least two diameters above the floor (leaving out the rounded top and the foot,
where one or two layers of particles have run out over the floor); the sector's angle is
atan(-slope). The printed angle is the mean over the sectors, with their standard
deviation.
"""
from __future__ import annotations

import argparse
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

SECTORS = 8
LOW, HIGH = 0.2, 0.8           # fitted part of the flank, as fractions of the heap height


def last_snapshot(pvd: Path) -> tuple[float, Path]:
    sets = list(ET.parse(pvd).getroot().iter("DataSet"))
    return float(sets[-1].get("timestep")), pvd.parent / sets[-1].get("file")


def profile(rho: np.ndarray, top: np.ndarray, width: float) -> np.ndarray:
    """(ρ, h): the highest top in each radial bin that holds a particle."""
    k = np.floor(rho / width).astype(int)
    out = [((b + 0.5) * width, top[k == b].max()) for b in np.unique(k)]
    return np.array(out).reshape(-1, 2)


def flank_fit(prof: np.ndarray, height: float, diameter: float):
    """Slope and intercept of h(ρ) on the flank (LOW..HIGH of the height and above two
    diameters, outward of the top)."""
    peak = int(np.argmax(prof[:, 1]))
    p = prof[peak:]
    keep = (p[:, 1] >= max(LOW * height, 2 * diameter)) & (p[:, 1] <= HIGH * height)
    p = p[keep]
    if len(p) < 3:
        return math.nan, math.nan, p
    a, b = np.polyfit(p[:, 0], p[:, 1], 1)
    return float(a), float(b), p


def main(argv=None) -> float:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pvd", nargs="?", default="post/heap.pvd")
    args = ap.parse_args(argv)
    t, path = last_snapshot(Path(args.pvd))
    m = meshio.read(path)
    x, r = m.points, m.point_data["radius"]
    centre = x[:, :2].mean(axis=0)
    dx, dy = x[:, 0] - centre[0], x[:, 1] - centre[1]
    rho = np.hypot(dx, dy)
    phi = np.mod(np.arctan2(dy, dx), 2 * np.pi)
    top = x[:, 2] + r
    height = float(top.max())
    width = 2 * float(r.mean())
    angles, fits = [], []
    for s in range(SECTORS):
        sel = (phi >= s * 2 * np.pi / SECTORS) & (phi < (s + 1) * 2 * np.pi / SECTORS)
        prof = profile(rho[sel], top[sel], width)
        a, b, used = flank_fit(prof, height, width)
        angles.append(math.degrees(math.atan(-a)))
        fits.append((prof, used, a, b))
    angles = np.array(angles)
    mean, std = float(np.nanmean(angles)), float(np.nanstd(angles))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2), gridspec_kw={"width_ratios": [3, 2]})
    ax1.scatter(rho * 1e3, x[:, 2] * 1e3, s=1, c="0.75", label="particles (all sectors)")
    for s, (prof, used, a, b) in enumerate(fits):
        ax1.plot(prof[:, 0] * 1e3, prof[:, 1] * 1e3, ".", ms=3, color=f"C{s % 10}")
        if len(used) >= 3:
            xs = np.array([used[:, 0].min(), used[:, 0].max()])
            ax1.plot(xs * 1e3, (a * xs + b) * 1e3, "-", lw=1, color=f"C{s % 10}")
    ax1.set_xlabel("distance from the heap axis ρ (mm)")
    ax1.set_ylabel("height (mm)")
    ax1.set_aspect("equal")
    ax1.set_xlim(0, 1e3 * float(np.quantile(rho, 0.99)))
    ax1.set_title(f"surface profiles and flank fits of {SECTORS} sectors, t = {t:.2f} s")
    ax2.bar(np.arange(1, SECTORS + 1), angles, color="C0")
    ax2.axhline(mean, color="k", lw=0.8)
    ax2.set_xlabel("sector")
    ax2.set_ylabel("angle of repose (°)")
    ax2.set_title(f"mean {mean:.1f}° ± {std:.1f}°")
    fig.tight_layout()
    fig.savefig("heap.png", dpi=120)
    print(f"static angle of repose {mean:.1f} deg (std {std:.1f} over {SECTORS} sectors; heap "
          f"{height * 1e3:.1f} mm high, {len(r)} particles, t = {t:.2f} s) -> heap.png")
    return mean


if __name__ == "__main__":
    main()
