"""Measurements of the coarse-graining study (used by run.py and tests/test_coarse_graining_study.py).

- ``read_dump`` (jkrdem.io.dump_read): a text dump (``write_dump all custom F id type radius x y z``) as columns.
- ``packing_profile`` / ``bulk_packing``: the solid fraction of horizontal slabs, with the exact
  part of each sphere inside the slab (spherical segments), so no binning noise from centres.
  The bulk slab reaches from ``MARGIN`` particle diameters above the floor to ``MARGIN`` diameters
  below the free surface; the surface height is where the laterally averaged solid fraction,
  read from the top down, first exceeds half the bulk value (the bed's mean surface, not its
  highest particle).
- ``heap_angles``: the two flank angles of the quasi-2D heap of in.heap2d from its surface
  profile h(x) (the highest particle top, z + r, in columns one particle diameter wide, over
  the whole periodic depth), fitted by a straight line where h lies between ``LOW`` and
  ``HIGH`` of the heap's height (leaving out the rounded top edge and the foot, where a layer or
  two runs out over the floor).
"""
from __future__ import annotations

import math

import numpy as np

from jkrdem.io.dump_read import read_dump

MARGIN = 3.0                 # bulk slab: diameters away from the floor and the free surface
LOW, HIGH = 0.2, 0.8         # fitted part of a heap flank, as fractions of the heap height



def _in_slab(z: np.ndarray, r: np.ndarray, a: float, b: float) -> np.ndarray:
    """Volume of each sphere (centre height z, radius r) between the planes z = a and z = b."""
    lo = np.clip(a - z, -r, r)
    hi = np.clip(b - z, -r, r)
    prim = lambda t: r * r * t - t ** 3 / 3.0
    return np.pi * np.maximum(prim(hi) - prim(lo), 0.0)


def packing_profile(p: dict, area: float, width: float) -> tuple[np.ndarray, np.ndarray]:
    """(slab centres, solid fraction) in slabs of ``width`` from the floor z = 0 up."""
    z, r = p["z"], p["radius"]
    edges = np.arange(0.0, float(np.max(z + r)) + width, width)
    phi = np.array([_in_slab(z, r, a, a + width).sum() for a in edges[:-1]]) / (area * width)
    return 0.5 * (edges[1:] + edges[:-1]), phi


def bulk_packing(p: dict, area: float) -> dict:
    """Bulk solid fraction of a bed on the floor z = 0 in a periodic box of ``area``."""
    z, r = p["z"], p["radius"]
    d = 2.0 * float(np.mean(r))
    zc, phi = packing_profile(p, area, d / 4)
    # first guess of the bulk value, then the surface where φ(z) falls to half of it
    guess = float(np.median(phi[(zc > MARGIN * d) & (phi > 0.3)]))
    above = np.flatnonzero(phi > 0.5 * guess)
    surface = float(zc[above[-1]])
    lo, hi = MARGIN * d, surface - MARGIN * d
    phi_bulk = float(_in_slab(z, r, lo, hi).sum() / (area * (hi - lo)))
    # spread of the slab into 4 sub-slabs (a look at the gradient, not an error bar)
    cuts = np.linspace(lo, hi, 5)
    sub = [float(_in_slab(z, r, a, b).sum() / (area * (b - a))) for a, b in zip(cuts, cuts[1:])]
    return {"phi": phi_bulk, "lo": lo, "hi": hi, "surface": surface, "diameter": d,
            "n": len(z), "n_slab": int(np.sum((z > lo) & (z < hi))), "sub": sub,
            "profile": (zc, phi)}


def heap_angles(p: dict) -> dict:
    """Left and right flank angles (degrees) of a quasi-2D heap centred near x = 0."""
    x, z, r = p["x"], p["z"], p["radius"]
    d = 2.0 * float(np.mean(r))
    top = z + r
    centre = float(np.mean(x))
    k = np.floor((x - centre) / d).astype(int)
    cols = np.unique(k)
    prof = np.array([((c + 0.5) * d, top[k == c].max()) for c in cols])
    height = float(np.quantile(prof[:, 1], 0.9))       # plateau (or crest) height
    out = {"height": height, "profile": prof, "fits": []}
    angles = []
    for side in (-1, 1):
        s = prof[prof[:, 0] * side > 0]
        s = s[np.argsort(side * s[:, 0])]               # from the axis outward
        # keep the outward part where the surface stays below HIGH x height for good
        inner = np.flatnonzero(s[:, 1] > HIGH * height)
        start = inner[-1] + 1 if len(inner) else 0
        s = s[start:]
        keep = (s[:, 1] >= LOW * height) & (s[:, 1] <= HIGH * height)
        f = s[keep]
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
