"""Per-atom attributes by their LAMMPS names (dump columns, ``compute reduce`` and
``compute property/atom`` inputs), read for given particle rows."""
from __future__ import annotations

import numpy as np

from ..core.errors import unknown

_VEC = {"x": ("x", 0), "y": ("x", 1), "z": ("x", 2),
        "vx": ("v", 0), "vy": ("v", 1), "vz": ("v", 2),
        "fx": ("f", 0), "fy": ("f", 1), "fz": ("f", 2),
        "omegax": ("omega", 0), "omegay": ("omega", 1), "omegaz": ("omega", 2),
        "tqx": ("torque", 0), "tqy": ("torque", 1), "tqz": ("torque", 2),
        "ix": ("image", 0), "iy": ("image", 1), "iz": ("image", 2)}
_SCALAR = {"id": "id", "type": "type", "radius": "radius", "mass": "mass", "density": "density"}
_DERIVED = ("diameter", "xu", "yu", "zu", "xs", "ys", "zs")

ATTRIBUTES = tuple(["id", "type"] + list(_VEC) + ["xu", "yu", "zu", "xs", "ys", "zs",
                                                   "radius", "diameter", "mass", "density"])
INTEGER_ATTRIBUTES = frozenset(("id", "type", "ix", "iy", "iz"))


def check_attribute(name: str, what: str = "per-atom attribute") -> str:
    if name not in ATTRIBUTES:
        raise unknown(what, name, ATTRIBUTES)
    return name


def atom_values(sim, name: str, rows: np.ndarray) -> np.ndarray:
    """Values of attribute ``name`` for the particles at ``rows`` (a copy, same order)."""
    s = sim.state
    if name in _SCALAR:
        return getattr(s, _SCALAR[name])[rows].copy()
    if name in _VEC:
        field, d = _VEC[name]
        return getattr(s, field)[rows, d].copy()
    if name == "diameter":
        return 2.0 * s.radius[rows]
    if name in ("xu", "yu", "zu"):
        d = "xyz".index(name[0])
        return s.x[rows, d] + s.image[rows, d] * sim.box.length[d]
    if name in ("xs", "ys", "zs"):
        d = "xyz".index(name[0])
        return (s.x[rows, d] - sim.box.lo[d]) / sim.box.length[d]
    raise unknown("per-atom attribute", name, ATTRIBUTES)


def rows_by_id(sim, group: str = "all") -> np.ndarray:
    """Rows of the particles in ``group``, ordered by particle id."""
    rows = sim.group_rows(group)
    return rows[np.argsort(sim.state.id[rows], kind="stable")]
