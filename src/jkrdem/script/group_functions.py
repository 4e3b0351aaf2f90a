"""LAMMPS group (and region) functions of equal- and atom-style formulas.

``count(ID)`` particles, ``mass(ID)`` total mass, ``xcm(ID,dim)`` / ``vcm(ID,dim)`` centre of
mass position (unwrapped: periodic images counted) and velocity, ``fcm(ID,dim)`` total force on
the group (a sum, as LAMMPS), ``bound(ID,dir)`` the least or largest coordinate of the group's
centres (in the box, as LAMMPS), ``ke(ID)`` Σ ½ m v², ``gyration(ID)`` the radius of gyration
√(Σ m |x_u − x_cm|² / M) around the unwrapped centre of mass. ``dim`` is ``x y z``, ``dir`` one
of ``xmin xmax ymin ymax zmin zmax``; every function takes a last, optional region ID: then
only the group's particles whose centre lies in the region count. Arguments are words (IDs),
not formulas. Units: those of the script (SI: m, kg, m/s, N, J).

An empty selection gives 0 (count, mass, xcm, vcm, fcm, ke, gyration, as LAMMPS) and NaN for
``bound`` (there is no extreme of nothing; as ``compute reduce min/max``).

:func:`check_call` validates the words when a formula is parsed (the group and region need
not exist yet); :func:`evaluate` computes the value of ``name(w1,w2...)`` for a simulation.
"""
from __future__ import annotations

import re

import numpy as np

from ..core.errors import InputError, unknown
from ..domain.reduce import extreme, total

DIMS = ("x", "y", "z")
DIRS = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
# name -> the words between the group ID and the optional region ID
GROUP_FUNCTIONS = {"count": (), "mass": (), "ke": (), "gyration": (),
                   "xcm": ("dim",), "vcm": ("dim",), "fcm": ("dim",), "bound": ("dir",)}
NOT_AVAILABLE = ("charge", "angmom", "torque", "inertia", "omega")
_WORD = re.compile(r"^[A-Za-z0-9_]+$")
_CALL = re.compile(r"^([a-z]+)\(([A-Za-z0-9_,]*)\)$")


def usage(name: str) -> str:
    middle = {"dim": ",x|y|z", "dir": ",xmin|xmax|ymin|ymax|zmin|zmax"}
    return f"{name}(group{''.join(middle[w] for w in GROUP_FUNCTIONS[name])}[,region])"


def check_call(name: str, words: list[str]) -> str:
    """Validate the argument words of a group function; returns its canonical text
    ``name(w1,w2...)`` (what the formula's resolver is asked for)."""
    if name in NOT_AVAILABLE:
        raise InputError(f"group function '{name}()' is not available in jkrdem", token=name,
                         allowed=sorted(GROUP_FUNCTIONS), suggestion="")
    middle = GROUP_FUNCTIONS[name]
    n_min = 1 + len(middle)
    if not n_min <= len(words) <= n_min + 1 or "" in words:
        got = len([w for w in words if w])
        raise InputError(f"{name}() takes {usage(name)} (words, not formulas), got {got} "
                         f"argument{'s' * (got != 1)}", token=f"{name}({','.join(words)})")
    for w in words:
        if not _WORD.match(w):
            raise InputError(f"argument '{w}' of {name}() must be an ID or keyword word "
                             f"(letters, digits, _): {usage(name)}", token=w)
    for kind, w in zip(middle, words[1:]):
        allowed = DIMS if kind == "dim" else DIRS
        if w not in allowed:
            raise unknown(f"{'dimension' if kind == 'dim' else 'direction'} in {name}()", w,
                          allowed)
    return f"{name}({','.join(words)})"


def parse(text: str) -> tuple[str, list[str]] | None:
    """``'xcm(all,z)'`` -> ``('xcm', ['all', 'z'])``; None if it is no group-function call."""
    m = _CALL.match(text)
    if m is None or m.group(1) not in GROUP_FUNCTIONS:
        return None
    return m.group(1), m.group(2).split(",")


def selection(sim, group: str, region: str | None) -> np.ndarray:
    """Rows of the particles in ``group`` (and with their centre in ``region``)."""
    rows = sim.group_rows(group)            # an unknown group: InputError with did-you-mean
    if region is not None:
        if region not in sim.regions:
            raise unknown("region ID", region, sim.regions)
        rows = rows[sim.regions[region].contains(sim.state.x[rows])]
    return rows


def unwrapped(sim, rows: np.ndarray) -> np.ndarray:
    """Positions with the periodic images added back (LAMMPS ``xu yu zu``)."""
    s = sim.state
    if sim.box is None:
        return s.x[rows].copy()
    return s.x[rows] + s.image[rows] * sim.box.length


def center_of_mass(sim, rows: np.ndarray) -> np.ndarray:
    """Mass-weighted mean of the unwrapped positions; zeros for no mass (as LAMMPS)."""
    m = sim.state.mass[rows]
    mass = float(total(sim, float(m.sum())))
    moment = total(sim, m @ unwrapped(sim, rows))
    if mass <= 0.0:
        return np.zeros(3)
    return moment / mass


def evaluate(sim, text: str) -> float:
    """The value of the group-function call ``text`` (e.g. ``'xcm(all,z,top)'``)."""
    if sim is None:
        raise InputError(f"'{text}' in a formula needs a simulation", token=text)
    name, words = parse(text)
    middle = GROUP_FUNCTIONS[name]
    group = words[0]
    region = words[1 + len(middle)] if len(words) > 1 + len(middle) else None
    rows = selection(sim, group, region)
    s = sim.state
    m = s.mass[rows]
    if name == "count":
        return float(total(sim, float(rows.size)))
    if name == "mass":
        return float(total(sim, float(m.sum())))
    if name == "ke":
        v = s.v[rows]
        return float(total(sim, float(0.5 * np.dot(m, np.einsum("ij,ij->i", v, v)))))
    if name == "gyration":
        cm = center_of_mass(sim, rows)
        d = unwrapped(sim, rows) - cm
        mass = float(total(sim, float(m.sum())))
        spread = float(total(sim, float(np.dot(m, np.einsum("ij,ij->i", d, d)))))
        return float(np.sqrt(spread / mass)) if mass > 0.0 else 0.0
    if name == "bound":
        d = DIMS.index(words[1][0])
        largest = words[1].endswith("max")
        col = s.x[rows, d]
        own = (col.max() if largest else col.min()) if rows.size else (
            -np.inf if largest else np.inf)
        value = float(extreme(sim, float(own), largest))
        return value if np.isfinite(value) else float("nan")
    d = DIMS.index(words[1])
    if name == "xcm":
        return float(center_of_mass(sim, rows)[d])
    if name == "fcm":
        return float(total(sim, float(s.f[rows, d].sum())))
    mass = float(total(sim, float(m.sum())))          # vcm
    momentum = float(total(sim, float(np.dot(m, s.v[rows, d]))))
    return momentum / mass if mass > 0.0 else 0.0
