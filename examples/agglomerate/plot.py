"""Plot run.py's results: fragments and broken bonds against the impact speed.

    python plot.py            (after python run.py)  -> agglomerate.png

Left: broken-bond fraction and fragment count (components over intact bonds; dashed: clusters
over bonds or touching contacts) against the impact speed. Right: side views (x-z) of the
spheres 8 ms after impact at three speeds, each fragment of two or more spheres in its own
colour, single spheres grey.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from run import HERE, components, read_local


def read_final(path: Path) -> dict:
    lines = path.read_text().splitlines()
    head = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    cols = lines[head].split()[2:]
    a = np.loadtxt(lines[head + 1:], ndmin=2)
    return {c: a[:, k] for k, c in enumerate(cols)}


def main() -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    res = json.loads((HERE / "results.json").read_text())
    v = np.array([float(k) for k in res])
    order = np.argsort(v)
    v = v[order]
    rows = [res[k] for k in np.array(list(res))[order]]
    fig = plt.figure(figsize=(12, 6))
    grid = fig.add_gridspec(3, 3)
    ax = fig.add_subplot(grid[:, :2])
    ax.semilogx(v, [r["broken_fraction"] for r in rows], "o-", color="C3",
                label="broken-bond fraction")
    ax.semilogx(v, [r["fragments"]["largest"] for r in rows], "s-", color="C2",
                label="largest fragment / all spheres")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("impact speed (m/s)")
    ax.set_ylabel("fraction")
    ax2 = ax.twinx()
    ax2.loglog(v, [r["fragments"]["count"] for r in rows], "^-", color="C0",
               label="fragments (intact bonds)")
    ax2.loglog(v, [r["clusters"]["count"] for r in rows], "^--", color="C0", alpha=0.5,
               label="clusters (bonds or contacts)")
    ax2.set_ylabel("number of fragments", color="C0")
    ax2.set_xticks(v, [f"{s:g}" for s in v])
    ax2.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="center left")
    n = rows[0]["fragments"]["sizes"] and sum(rows[0]["fragments"]["sizes"])
    ax.set_title(f"agglomerate of {n} bonded JKR spheres on a wall")
    pick = [v[0], v[len(v) // 2], v[-1]] if len(v) >= 3 else list(v)
    for k, s in enumerate(pick):
        run = HERE / "runs" / f"v{s:g}"
        p = read_final(run / "final.txt")
        end = read_local(run / "bonds_end.txt")
        lab = components(len(p["x"]), end[end[:, 3] == 1][:, :2])
        _, inv, counts = np.unique(lab, return_inverse=True, return_counts=True)
        a = fig.add_subplot(grid[k, 2])
        size = counts[inv]
        # fragments by size, largest first, in colours (tab10 without its grey); singles grey
        rank = np.argsort(np.argsort(-counts, kind="stable"))[inv]
        palette = [plt.get_cmap("tab10")(i) for i in (0, 1, 2, 3, 4, 5, 6, 8, 9)]
        c = [palette[k % len(palette)] if s2 >= 2 else (0.75, 0.75, 0.75, 1)
             for k, s2 in zip(rank, size)]
        a.scatter(p["x"] * 1e3, p["z"] * 1e3, s=3, c=c)
        a.axhline(-4.7, color="k", lw=0.8)
        a.set_aspect("equal")
        a.set_xlim(-25, 25)
        a.set_ylim(-6, 30)
        a.set_title(f"{s:g} m/s: side view 8 ms after impact (x-z, mm)", fontsize=8)
        a.tick_params(labelsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "agglomerate.png", dpi=110)
    print("-> agglomerate.png")


if __name__ == "__main__":
    main()
