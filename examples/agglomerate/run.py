"""Impact of a bonded JKR agglomerate on a wall at several speeds: fragments and broken bonds.

    cd examples/agglomerate && python run.py [--speeds 0.125 0.25 0.5 1 2 4]   -> results.json
    python plot.py                                                       -> agglomerate.png

Runs in.agglomerate once per speed (`jkrdem run in.agglomerate -var v V --threads 1`), each in
runs/v<V>/, and reads what it writes with compute pair/gran/local (ids, overlap, bond state):
bonds_start.txt after step 1 (the bonds just made), bonds_end.txt 8 ms after impact.

- broken-bond fraction: 1 - (intact bonds at the end) / (bonds made in step 1).
- fragments: connected components of the particles over the intact bonds (a sphere that has
  lost all its bonds is a fragment of one). Printed: their number, how many hold at least 2
  spheres, and the largest one's share of the spheres.
- clusters: the same over intact bonds or touching contacts (overlap > 0 or held in the JKR
  neck), i.e. with the pieces that adhesion holds together again after the bonds broke.
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SPEEDS = [0.125, 0.25, 0.5, 1.0, 2.0, 4.0]


def read_local(path: Path) -> np.ndarray:
    lines = path.read_text().splitlines()
    head = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ENTRIES"))
    return np.loadtxt(lines[head + 1:], ndmin=2).reshape(-1, 4)   # id1 id2 delta bond


def components(n: int, pairs: np.ndarray) -> np.ndarray:
    """Component label of each particle 1..n (index 0..n-1) over the edges ``pairs`` (ids)."""
    parent = np.arange(n)

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i
    for a, b in pairs.astype(int) - 1:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
    return np.array([find(i) for i in range(n)])


def describe(n: int, pairs: np.ndarray) -> dict:
    labels = components(n, pairs)
    sizes = np.bincount(np.unique(labels, return_inverse=True)[1])
    return {"count": len(sizes), "multi": int(np.sum(sizes >= 2)),
            "largest": float(sizes.max() / n), "sizes": sorted(map(int, sizes), reverse=True)}


def analyse(run: Path, n: int) -> dict:
    start, end = read_local(run / "bonds_start.txt"), read_local(run / "bonds_end.txt")
    made = int(np.sum(start[:, 3] == 1))
    intact = end[end[:, 3] == 1]
    touching = end          # every row: an intact bond or a contact (pair/gran/local lists both)
    frag, clus = describe(n, intact[:, :2]), describe(n, touching[:, :2])
    return {"bonds_made": made, "bonds_intact": len(intact),
            "broken_fraction": 1.0 - len(intact) / made, "fragments": frag, "clusters": clus}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=float, nargs="+", default=SPEEDS)
    args = ap.parse_args(argv)
    exe = Path(sys.executable).with_name("jkrdem")
    exe = str(exe) if exe.exists() else "jkrdem"
    n = int(next(line.split()[0] for line in (HERE / "agglomerate.data").read_text().splitlines()
                 if line.strip().endswith("atoms")))
    out = {}
    print(f"{'v (m/s)':>8} {'bonds':>6} {'broken':>7} {'fragments':>9} {'>=2':>4} "
          f"{'largest':>8} {'clusters':>8} {'largest':>8} {'wall s':>7}")
    for v in args.speeds:
        run = HERE / "runs" / f"v{v:g}"
        run.mkdir(parents=True, exist_ok=True)
        shutil.copy(HERE / "agglomerate.data", run / "agglomerate.data")
        t0 = time.perf_counter()
        subprocess.run([exe, "run", str(HERE / "in.agglomerate"), "-var", "v", f"{v:g}",
                        "--threads", "1", "--quiet", "--log", "log.jkrdem"], cwd=run, check=True)
        wall = time.perf_counter() - t0
        r = analyse(run, n)
        r["wall_s"] = wall
        out[f"{v:g}"] = r
        f, c = r["fragments"], r["clusters"]
        print(f"{v:8g} {r['bonds_made']:6d} {r['broken_fraction']:7.3f} {f['count']:9d} "
              f"{f['multi']:4d} {f['largest']:8.3f} {c['count']:8d} {c['largest']:8.3f} "
              f"{wall:7.1f}")
    (HERE / "results.json").write_text(json.dumps(out, indent=1))
    print("fragments: components over intact bonds; clusters: over intact bonds or touching "
          "contacts; largest: share of the 400 spheres -> results.json")
    return out


if __name__ == "__main__":
    main()
