"""Wet and dry column collapse: angle of repose against liquid content (in.column_collapse).

    cd examples/column_collapse && python run.py [--liquid 0 0.0001 0.001 0.005 0.02]
        -> results.json, column_collapse.png, the table on the screen

Runs in.column_collapse once per liquid content (`jkrdem run in.column_collapse -var liquid PHI
--threads 1`; 0 is the dry case, `cohesion off`; each run writes collapse_PHI.txt) and measures
the angle of repose of each heap with `heap_angle`:

The heap's axis is the vertical through the particles' centre of mass. Around it the heap is
cut into 8 sectors of 45 degrees; in each, the surface height h(rho) at the distance rho from
the axis is the highest particle top (z + r) in radial bins one mean diameter wide. The flank
points are those of h(rho) outward of the sector's highest bin where h lies between 20% and 80%
of the heap's height H and at least 1.5 diameters above the floor (leaving out the rounded top
and the single layer of spheres that ran out over the floor, whose tops lie one diameter up).
One straight line with one slope for all sectors and an intercept of its own for each (least
squares; a heap that is not quite round has its flanks at different rho) gives the angle,
atan(-slope). Each sector's own fit (where 3 or more points lie on its flank) gives the spread:
the mean and standard deviation of the sector angles are reported beside it. H is the 90%
quantile of the particle tops within two diameters of the axis (a single sphere perched on the
top does not set it); the run-out is the distance from the axis within which 99% of the spheres
lie. tests/test_column_collapse.py imports this module and measures its smaller heaps with the
same `heap_angle`.
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from jkrdem.io.dump_read import read_dump

HERE = Path(__file__).resolve().parent
LIQUID = ["0", "0.0001", "0.001", "0.005", "0.02"]
SECTORS = 8
LOW, HIGH = 0.2, 0.8           # fitted part of the flank, as fractions of the heap height



def profile(rho: np.ndarray, top: np.ndarray, width: float) -> np.ndarray:
    """(rho, h): the highest top in each radial bin that holds a particle."""
    k = np.floor(rho / width).astype(int)
    out = [((b + 0.5) * width, top[k == b].max()) for b in np.unique(k)]
    return np.array(out).reshape(-1, 2)


def flank_points(prof: np.ndarray, height: float, diameter: float) -> np.ndarray:
    """The points of h(rho) on the flank: outward of the top, between LOW and HIGH of the
    height and at least 1.5 diameters above the floor (above the tops of a single layer of
    spheres run out over the floor, at one diameter)."""
    peak = int(np.argmax(prof[:, 1]))
    p = prof[peak:]
    keep = (p[:, 1] >= max(LOW * height, 1.5 * diameter)) & (p[:, 1] <= HIGH * height)
    return p[keep]


def line(p: np.ndarray) -> tuple[float, float]:
    """Slope and intercept of a straight line through the points (NaN for fewer than 3)."""
    if len(p) < 3:
        return math.nan, math.nan
    a, b = np.polyfit(p[:, 0], p[:, 1], 1)
    return float(a), float(b)


def common_slope(groups: list[np.ndarray]) -> tuple[float, np.ndarray]:
    """One slope for all the groups of points, each with its own intercept (least squares):
    the sectors' flanks share the angle but may lie at different distances from the axis when
    the heap is not round. Groups of one point fix only their intercept; NaN when fewer than
    3 points remain in groups of two or more."""
    groups = [g for g in groups if len(g) >= 2]
    if sum(len(g) for g in groups) < 3:
        return math.nan, np.array([])
    rows = sum(len(g) for g in groups)
    A = np.zeros((rows, 1 + len(groups)))
    h = np.zeros(rows)
    i = 0
    for k, g in enumerate(groups):
        A[i:i + len(g), 0] = g[:, 0]
        A[i:i + len(g), 1 + k] = 1.0
        h[i:i + len(g)] = g[:, 1]
        i += len(g)
    sol = np.linalg.lstsq(A, h, rcond=None)[0]
    return float(sol[0]), sol[1:]


def angle_of(slope: float) -> float:
    return math.degrees(math.atan(-slope)) if math.isfinite(slope) else math.nan


def heap_angle(p: dict, sectors: int = SECTORS) -> dict:
    """Angle of repose (degrees) of the heap in the dump columns p (x, y, z, radius): one line
    fitted to the flank points of all sectors together, with each sector's own fit (its angle,
    NaN where fewer than 3 points lie on its flank) for the spread, the height H, the run-out
    and the profiles."""
    x, y, z, r = p["x"], p["y"], p["z"], p["radius"]
    dx, dy = x - float(np.mean(x)), y - float(np.mean(y))
    rho = np.hypot(dx, dy)
    phi = np.mod(np.arctan2(dy, dx), 2 * np.pi)
    top = z + r
    d = 2.0 * float(np.mean(r))
    height = float(np.quantile(top[rho < 2 * d], 0.9))
    fits, pooled = [], []
    for s in range(sectors):
        sel = (phi >= s * 2 * np.pi / sectors) & (phi < (s + 1) * 2 * np.pi / sectors)
        prof = profile(rho[sel], top[sel], d)
        used = flank_points(prof, height, d)
        fits.append((prof, used) + line(used))
        pooled.append(used)
    a, intercepts = common_slope(pooled)
    pooled = np.concatenate(pooled)
    angles = np.array([angle_of(f[2]) for f in fits])
    ok = np.isfinite(angles)
    return {"angle": angle_of(a), "slope": a, "intercepts": intercepts, "points": len(pooled),
            "sectors": [float(v) for v in angles],
            "sector_mean": float(np.mean(angles[ok])) if ok.any() else math.nan,
            "std": float(np.std(angles[ok])) if ok.sum() > 1 else math.nan,
            "height": height, "runout": float(np.quantile(rho, 0.99)), "particles": len(r),
            "rho": rho, "fits": fits, "pooled": pooled}


def jkrdem_args(liquid: str, extra: tuple[str, ...] = (), log: str | None = None) -> list[str]:
    """The arguments of `jkrdem` that run in.column_collapse with liquid content LIQUID (and
    extra `-var NAME VALUE` pairs): also what tests/test_column_collapse.py runs in-process."""
    return (["run", str(HERE / "in.column_collapse"), "-var", "liquid", liquid, *extra,
             "--threads", "1", "--quiet"] + (["--log", log] if log else []))


def run_case(liquid: str, cwd: Path = HERE) -> tuple[dict, float]:
    """Run one case in cwd; the final dump's columns and the wall-clock time."""
    exe = Path(sys.executable).with_name("jkrdem")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "jkrdem"]
    t0 = time.perf_counter()
    subprocess.run(cmd + jkrdem_args(liquid, log=f"log_{liquid}.jkrdem"), cwd=cwd, check=True)
    return read_dump(Path(cwd) / f"collapse_{liquid}.txt"), time.perf_counter() - t0


def plot(res: dict, dumps: dict, path: Path) -> None:
    """Cross-sections of the heaps (left) and the angle against the liquid content (right)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(res)
    fig = plt.figure(figsize=(12, 1.05 * n + 1.6))
    grid = fig.add_gridspec(n, 2, width_ratios=[2.7, 1])
    for i, (liq, r) in enumerate(res.items()):
        ax = fig.add_subplot(grid[i, 0])
        p = dumps[liq]
        h = heap_angle(p)
        d = 2.0 * float(np.mean(p["radius"]))
        x, y = p["x"] - p["x"].mean(), p["y"] - p["y"].mean()
        cut = np.abs(y) < 1.5 * d
        ax.scatter(x[~cut] * 1e3, p["z"][~cut] * 1e3, s=1.0, c="0.75", lw=0)
        ax.scatter(x[cut] * 1e3, p["z"][cut] * 1e3, s=1.2, c="0.25", lw=0)
        for s, (prof, used, _, _) in enumerate(h["fits"]):
            side = 1 if math.cos((s + 0.5) * 2 * math.pi / SECTORS) >= 0 else -1
            ax.plot(side * used[:, 0] * 1e3, used[:, 1] * 1e3, ".", color="C0", ms=2.5)
        if len(h["pooled"]) and math.isfinite(h["slope"]):
            b = float(np.mean(h["intercepts"]))
            rr = np.array([h["pooled"][:, 0].min(), h["pooled"][:, 0].max()])
            for side in (-1, 1):
                ax.plot(side * rr * 1e3, (h["slope"] * rr + b) * 1e3, "-", color="C3", lw=1.5)
        ax.set_aspect("equal")
        ax.set_xlim(-100, 100)
        ax.set_ylim(0, 20)
        ax.set_yticks([0, 10, 20])
        ax.set_ylabel("z (mm)", fontsize=8)
        ax.tick_params(labelsize=8)
        ax.text(0.01, 0.72, f"{r['label']}: {r['angle']:.1f}° (sectors {r['sector_mean']:.1f}° "
                f"± {r['std']:.1f}°), H = {r['height'] * 1e3:.1f} mm", transform=ax.transAxes,
                fontsize=8)
        if i == 0:
            ax.set_title(f"collapsed columns of {r['particles']} spheres, side view (centres; "
                         "dark: the slice |y| < 3 mm)\nblue: the 8 sectors' flank points h(ρ), "
                         "folded onto ±x; red: the fitted flank", fontsize=9)
        if i == n - 1:
            ax.set_xlabel("x − centre (mm)", fontsize=8)
        else:
            ax.set_xticklabels([])
    ax = fig.add_subplot(grid[:, 1])
    wet = [r for r in res.values() if r["liquid"] > 0]
    ax.errorbar([r["liquid"] for r in wet], [r["angle"] for r in wet],
                [r["std"] for r in wet], fmt="o-", color="C0", capsize=3,
                label="wet: easo/capillary/viscous")
    for r in res.values():
        if r["liquid"] == 0:
            ax.axhline(r["angle"], color="C1", ls="--",
                       label=f"dry (cohesion off): {r['angle']:.1f}°")
            ax.axhspan(r["angle"] - r["std"], r["angle"] + r["std"], color="C1", alpha=0.15)
    ax.set_xscale("log")
    ax.set_ylim(0, None)
    ax.set_xlabel("liquid content φ (liquid / particle volume)")
    ax.set_ylabel("angle of repose (°)")
    ax.set_title("angle of repose; bars: std of the 8 sectors", fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--liquid", nargs="+", default=LIQUID, help="liquid contents (0: dry)")
    args = ap.parse_args(argv)
    out, dumps = {}, {}
    start = time.perf_counter()
    print(f"{'liquid content':<16} {'angle':>6} {'sectors':>12} {'height':>7} {'run-out':>8} "
          f"{'wall s':>7}")
    for liq in args.liquid:
        p, wall = run_case(liq)
        h = heap_angle(p)
        label = "dry" if float(liq) == 0 else f"phi = {liq}"
        out[liq] = {"label": label, "liquid": float(liq), "angle": h["angle"],
                    "sector_mean": h["sector_mean"], "std": h["std"], "sectors": h["sectors"],
                    "flank_points": h["points"], "height": h["height"], "runout": h["runout"],
                    "particles": h["particles"], "wall_s": wall}
        dumps[liq] = p
        print(f"{label:<16} {h['angle']:6.1f} {h['sector_mean']:6.1f} ±{h['std']:4.1f} "
              f"{h['height'] * 1e3:5.1f}mm {h['runout'] * 1e3:6.1f}mm {wall:7.0f}", flush=True)
    (HERE / "results.json").write_text(json.dumps(out, indent=1))
    plot(out, dumps, HERE / "column_collapse.png")
    print("angle: one flank slope fitted to the 8 sectors (degrees); sectors: mean ± std of the "
          "sectors' own fits; height: heap top; run-out: 99% of the spheres lie within it "
          "-> results.json, column_collapse.png")
    print(f"total {time.perf_counter() - start:.0f} s")
    return out


if __name__ == "__main__":
    main()
