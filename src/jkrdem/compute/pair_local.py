"""``compute ID group pair/gran/local keyword ...`` (LIGGGHTS): one row per particle–particle
contact, for force chains (``dump local`` and ``dump local/gran/vtk``).

Keywords and their columns, in the order given:

=================  ====================================================================
pos                x1 y1 z1 x2 y2 z2 (centres; particle 2 in the periodic image next to 1)
vel                vx1 vy1 vz1 vx2 vy2 vz2
id                 id1 id2 periodic (1 if the contact crosses a periodic boundary)
force              total contact force on particle 1 (3)
force_normal       its normal part (3)
force_tangential   its tangential part (3)
contactArea        π a² of the contact radius a (1)
delta              overlap δ = r1 + r2 − |x1 − x2|; negative while held in the JKR neck (1)
contactRadius      contact radius a (1, jkrdem)
neck               1 if the contact is held in the JKR neck (δ < 0), else 0 (1, jkrdem)
bond               1 if the pair holds an intact bond (cohesion bond), else 0 (1, jkrdem)
=================  ====================================================================

No keyword: ``pos vel id force`` (the LIGGGHTS default without the torque). Rows are ordered
by (id1, id2) with id1 < id2 — the force is the one on the lower id — and only contacts with
both particles in the group appear. With ``cohesion bond`` a bonded pair appears also while its
spheres are apart (δ < 0, neck 0, bond 1); its force then is the bond's.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from .base import Compute

KEYWORDS = {"pos": 6, "vel": 6, "id": 3, "force": 3, "force_normal": 3, "force_tangential": 3,
            "contactArea": 1, "delta": 1, "contactRadius": 1, "neck": 1, "bond": 1}
_NOT_AVAILABLE = ("torque", "torque_normal", "torque_tangential", "history", "heatFlux",
                  "heatFluxContact")
DEFAULT = ("pos", "vel", "id", "force")

_EMPTY = {"id1": np.zeros(0, np.int64), "id2": np.zeros(0, np.int64), "x1": np.zeros((0, 3)),
          "x2": np.zeros((0, 3)), "fn": np.zeros((0, 3)), "ft": np.zeros((0, 3)),
          "delta": np.zeros(0), "contact_radius": np.zeros(0), "neck": np.zeros(0, bool),
          "bond": np.zeros(0, bool)}


def contact_table(sim, group: str = "all") -> dict:
    """Every contact now with both particles in ``group``, oriented id1 < id2 (forces on id1,
    x1 the in-box centre of id1, x2 = x1 − (vector from 2 to 1)), ordered by (id1, id2).
    Keys: id1 id2 x1 x2 v1 v2 fn ft delta contact_radius neck bond periodic."""
    s = sim.state
    if sim.pair is None or s.n == 0 or sim.pair.kernels is None or \
            not sim.neighbor.describes(s):
        t = {k: v.copy() for k, v in _EMPTY.items()}
    else:
        t = sim.pair.contact_table(sim)
    id1, id2 = np.asarray(t["id1"]), np.asarray(t["id2"])
    if id1.size:
        bit = sim.group_bit(group)
        keep = (s.mask[s.index_of(id1)] & bit).astype(bool) & \
               (s.mask[s.index_of(id2)] & bit).astype(bool)
    else:
        keep = np.zeros(0, bool)
    id1, id2 = id1[keep], id2[keep]
    x1, x2 = np.asarray(t["x1"])[keep], np.asarray(t["x2"])[keep]
    fn, ft = np.asarray(t["fn"])[keep], np.asarray(t["ft"])[keep]
    delta = np.asarray(t["delta"])[keep]
    a = np.asarray(t["contact_radius"])[keep]
    neck = np.asarray(t["neck"])[keep].astype(bool)
    bond = np.asarray(t.get("bond", np.zeros(keep.size, bool)))[keep].astype(bool)
    swap = id1 > id2
    d = x1 - x2                                   # from 2 to 1
    lo = np.where(swap, id2, id1)
    hi = np.where(swap, id1, id2)
    sign = np.where(swap, -1.0, 1.0)[:, None]
    fn, ft = fn * sign, ft * sign
    d = d * sign
    rows1 = s.index_of(lo) if lo.size else np.zeros(0, np.int64)
    rows2 = s.index_of(hi) if hi.size else np.zeros(0, np.int64)
    x1n = np.where(swap[:, None], s.x[rows1], x1) if lo.size else np.zeros((0, 3))
    x2n = x1n - d
    periodic = (np.any(x2n != s.x[rows2], axis=1) if lo.size else np.zeros(0, bool))
    order = np.lexsort((hi, lo))
    out = {"id1": lo, "id2": hi, "x1": x1n, "x2": x2n, "v1": s.v[rows1], "v2": s.v[rows2],
           "fn": fn, "ft": ft, "delta": delta, "contact_radius": a, "neck": neck,
           "bond": bond, "periodic": periodic}
    return {k: np.ascontiguousarray(v[order]) for k, v in out.items()}


class PairGranLocal(Compute):
    style = "pair/gran/local"
    reads_contact_table = True      # its kernel is compiled ahead at set-up (``precompile``)

    def __init__(self, id: str, group: str, keywords: list[str]):
        super().__init__(id, group)
        for word in keywords:
            if word in _NOT_AVAILABLE:
                raise InputError(f"compute pair/gran/local keyword '{word}' is not available in "
                                 "jkrdem", token=word, allowed=list(KEYWORDS), suggestion="")
            if word not in KEYWORDS:
                if word == "verbose":     # LIGGGHTS prints which column is which: we log it
                    continue
                raise unknown("compute pair/gran/local keyword", word, KEYWORDS)
        words = [w for w in keywords if w != "verbose"]
        if len(set(words)) != len(words):
            raise InputError("compute pair/gran/local: a keyword is given twice",
                             token=next(w for w in words if words.count(w) > 1))
        self.keywords = words or list(DEFAULT)
        self.local_cols = sum(KEYWORDS[k] for k in self.keywords)
        self.labels = self._labels()
        self.local_int_cols = frozenset(k + 1 for k, n in enumerate(self.labels)
                                        if n in ("id1", "id2", "periodic", "neck", "bond"))

    def _labels(self) -> list[str]:
        names = {"pos": ["x1", "y1", "z1", "x2", "y2", "z2"],
                 "vel": ["vx1", "vy1", "vz1", "vx2", "vy2", "vz2"],
                 "id": ["id1", "id2", "periodic"],
                 "force": ["fx", "fy", "fz"], "force_normal": ["fnx", "fny", "fnz"],
                 "force_tangential": ["ftx", "fty", "ftz"], "contactArea": ["contactArea"],
                 "delta": ["delta"], "contactRadius": ["contactRadius"], "neck": ["neck"],
                 "bond": ["bond"]}
        return [n for k in self.keywords for n in names[k]]

    def table(self, sim) -> dict:
        return contact_table(sim, self.group)

    def compute_local(self, sim) -> np.ndarray:
        t = self.table(sim)
        m = t["id1"].size
        parts = []
        for k in self.keywords:
            if k == "pos":
                parts += [t["x1"], t["x2"]]
            elif k == "vel":
                parts += [t["v1"], t["v2"]]
            elif k == "id":
                parts += [t["id1"][:, None], t["id2"][:, None], t["periodic"][:, None]]
            elif k == "force":
                parts.append(t["fn"] + t["ft"])
            elif k == "force_normal":
                parts.append(t["fn"])
            elif k == "force_tangential":
                parts.append(t["ft"])
            elif k == "contactArea":
                parts.append((np.pi * t["contact_radius"] ** 2)[:, None])
            elif k == "delta":
                parts.append(t["delta"][:, None])
            elif k == "contactRadius":
                parts.append(t["contact_radius"][:, None])
            elif k == "neck":
                parts.append(t["neck"][:, None])
            elif k == "bond":
                parts.append(t["bond"][:, None])
        out = np.hstack([np.asarray(p, dtype=np.float64) for p in parts])   # all (m, k)
        assert out.shape == (m, self.local_cols)
        return out

    def describe(self) -> str:
        return f"{super().describe()} {' '.join(self.keywords)}"
