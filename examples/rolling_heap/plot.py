"""Plot the heaps of run.py: surface profiles, flank fits and angles.

    python plot.py            (after python run.py)  -> rolling_heap.png
"""
from __future__ import annotations

import json

import numpy as np
from run import HERE, heap_angles, read_dump


def main() -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    res = json.loads((HERE / "results.json").read_text())
    fig, axes = plt.subplots(len(res), 1, figsize=(11, 1.15 * len(res) + 0.7), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, (case, r) in zip(axes, res.items()):
        rf, mur = case.split(":")
        p = read_dump(HERE / f"heap_{rf}_{mur}.txt")
        h = heap_angles(p)
        ax.scatter(p["x"] * 1e3, p["z"] * 1e3, s=0.6, c="0.6")
        prof = h["profile"]
        ax.plot(prof[:, 0] * 1e3, prof[:, 1] * 1e3, "-", color="C0", lw=0.8)
        for f, a, b in h["fits"]:
            if len(f) >= 3:
                xs = np.array([f[:, 0].min(), f[:, 0].max()])
                ax.plot(xs * 1e3, (a * xs + b) * 1e3, "-", color="C3", lw=2)
        ax.set_aspect("equal")
        ax.set_ylim(0, 40)
        ax.set_ylabel("z (mm)")
        ax.text(0.01, 0.85, f"rolling friction: {r['label']}: angle {r['angle']:.1f}° "
                f"(flanks {r['left']:.1f}° / {r['right']:.1f}°), run-out "
                f"{r['runout'] * 1e3:.0f} mm", transform=ax.transAxes, fontsize=9)
    axes[-1].set_xlabel("x (mm)")
    axes[0].set_title(f"collapsed column of {r['particles']} JKR spheres (side view, whole "
                      "depth); red: flank fits")
    fig.tight_layout()
    fig.savefig(HERE / "rolling_heap.png", dpi=110)
    print("-> rolling_heap.png")


if __name__ == "__main__":
    main()
