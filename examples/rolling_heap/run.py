"""Angle of repose with and without rolling friction (in.rolling_heap).

    cd examples/rolling_heap && python run.py [--cases off:0 cdt:0.1 cdt:0.25 epsd2:0.25]
    python plot.py                                           -> rolling_heap.png

Runs in.rolling_heap once per case (`jkrdem run in.rolling_heap -var rf MODEL -var mur MU
--threads 1`; each writes heap_MODEL_MU.txt) and fits the heap's two flanks: the surface
profile h(x) is the highest particle top (z + r) in columns one diameter wide over the whole
periodic depth; from the heap's top outward, a straight line is fitted where h lies between
20% and 80% of the heap's height (leaving out the rounded top edge and the foot). The angle
is the mean of the two flanks, the height the 90% quantile of h over the former column; the run-out is the distance from the centre that holds 99% of
the spheres. Results go to results.json.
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
CASES = ["off:0", "cdt:0.1", "cdt:0.25", "epsd2:0.25"]
LOW, HIGH = 0.2, 0.8



def heap_angles(p: dict) -> dict:
    """Left and right flank angles (degrees) of the quasi-2D heap (as
    examples/coarse_graining/analysis.py)."""
    x, z, r = p["x"], p["z"], p["radius"]
    d = 2.0 * float(np.mean(r))
    top = z + r
    centre = float(np.mean(x))
    k = np.floor((x - centre) / d).astype(int)
    prof = np.array([((c + 0.5) * d, top[k == c].max()) for c in np.unique(k)])
    # the heap's height: over the former column (|x| < 30 mm), 90% of its columns lie lower
    height = float(np.quantile(prof[np.abs(prof[:, 0]) < 0.03, 1], 0.9))
    out = {"height": height, "profile": prof, "fits": [],
           "runout": float(np.quantile(np.abs(x - centre), 0.99))}
    angles = []
    for side in (-1, 1):
        s = prof[prof[:, 0] * side > 0]
        s = s[np.argsort(side * s[:, 0])]
        inner = np.flatnonzero(s[:, 1] > HIGH * height)
        s = s[inner[-1] + 1 if len(inner) else 0:]
        f = s[(s[:, 1] >= LOW * height) & (s[:, 1] <= HIGH * height)]
        if len(f) < 3:
            angles.append(math.nan)
            out["fits"].append((f, math.nan, math.nan))
            continue
        a, b = np.polyfit(f[:, 0], f[:, 1], 1)
        angles.append(math.degrees(math.atan(abs(a))))
        out["fits"].append((f, float(a), float(b)))
    out["left"], out["right"] = angles
    out["angle"] = float(np.nanmean(angles))
    return out


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", default=CASES, help="MODEL:MU ...")
    args = ap.parse_args(argv)
    exe = Path(sys.executable).with_name("jkrdem")
    exe = str(exe) if exe.exists() else "jkrdem"
    out = {}
    print(f"{'rolling friction':<18} {'angle':>6} {'left':>6} {'right':>6} {'height':>7} "
          f"{'run-out':>8} {'wall s':>7}")
    for case in args.cases:
        rf, mur = case.split(":")
        t0 = time.perf_counter()
        subprocess.run([exe, "run", "in.rolling_heap", "-var", "rf", rf, "-var", "mur", mur,
                        "--threads", "1", "--quiet", "--log", f"log_{rf}_{mur}.jkrdem"],
                       cwd=HERE, check=True)
        wall = time.perf_counter() - t0
        p = read_dump(HERE / f"heap_{rf}_{mur}.txt")
        h = heap_angles(p)
        name = "none" if rf == "off" else f"{rf} mu_r = {mur}"
        out[case] = {"label": name, "angle": h["angle"], "left": h["left"],
                     "right": h["right"], "height": h["height"], "runout": h["runout"],
                     "particles": len(p["x"]), "wall_s": wall}
        print(f"{name:<18} {h['angle']:6.1f} {h['left']:6.1f} {h['right']:6.1f} "
              f"{h['height'] * 1e3:5.1f}mm {h['runout'] * 1e3:6.0f}mm {wall:7.0f}")
    (HERE / "results.json").write_text(json.dumps(out, indent=1))
    print("angle: mean of the two flank fits (degrees); height: heap top; run-out: 99% of the "
          "spheres lie within it -> results.json")
    return out


if __name__ == "__main__":
    main()
