"""Compute base class and the ``c_ID`` / ``c_ID[i]`` / ``f_ID[i]`` / ``v_name`` references.

A compute produces some of: a global scalar, a global vector, a per-atom vector/array, a local
vector/array (one row per contact, say). What it provides is declared by class attributes so
that thermo and dumps can check a reference before a run:

* ``scalar``: :meth:`compute_scalar` gives a float;
* ``vector_size``: :meth:`compute_vector` gives that many values (0 = no vector);
* ``peratom_cols``: None (no per-atom data), 0 (a per-atom vector) or k (k columns);
  :meth:`compute_peratom` gives the values per particle *row* (``sim.state`` order), so that
  they can be read next to any other per-atom array; atoms outside the group get 0, as LAMMPS;
* ``local_cols``: None, 0 or k; :meth:`compute_local` gives one row per local item, in a fixed
  order (see the compute's doc).

``extensive`` marks sums over atoms (``thermo_modify norm yes`` divides them by the atom count).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError, unknown

_REF = re.compile(r"^([cfv])_([^\[\]]+)(?:\[(\d+)\])?$")


@dataclass(frozen=True)
class Reference:
    kind: str            # 'c' compute, 'f' fix, 'v' variable
    name: str
    index: int | None    # 1-based, as written

    def __str__(self) -> str:
        return f"{self.kind}_{self.name}" + (f"[{self.index}]" if self.index is not None else "")


def parse_reference(word: str) -> Reference | None:
    """``c_ID``, ``c_ID[2]``, ``f_ID[1]``, ``v_name`` → Reference; anything else → None."""
    m = _REF.match(word)
    if m is None:
        return None
    index = int(m.group(3)) if m.group(3) is not None else None
    if index is not None and index < 1:
        raise InputError(f"index in '{word}' must be >= 1", token=word)
    return Reference(m.group(1), m.group(2), index)


def get_compute(sim, name: str, word: str | None = None):
    if name not in sim.computes:
        if word is None:
            raise unknown("compute ID", name, sim.computes)
        raise InputError(f"'{word}' refers to compute '{name}', which is not defined",
                         token=name, allowed=sorted(sim.computes))
    return sim.computes[name]


class Compute:
    style = ""
    scalar = False
    vector_size = 0
    peratom_cols: int | None = None
    local_cols: int | None = None
    extensive = False

    def __init__(self, id: str, group: str = "all"):
        self.id = id
        self.group = group

    def check(self, sim) -> None:
        sim.group_bit(self.group)

    def compute_scalar(self, sim) -> float:
        raise InputError(f"compute {self.id} ({self.style}) has no global scalar")

    def compute_vector(self, sim) -> np.ndarray:
        raise InputError(f"compute {self.id} ({self.style}) has no global vector")

    def compute_peratom(self, sim) -> np.ndarray:
        raise InputError(f"compute {self.id} ({self.style}) has no per-atom values")

    def compute_local(self, sim) -> np.ndarray:
        raise InputError(f"compute {self.id} ({self.style}) has no local values")

    def peratom_by_id(self, sim) -> np.ndarray:
        """Per-atom values of every particle ordered by particle id (as ``sim.extract``)."""
        values = self.compute_peratom(sim)
        return values[np.argsort(sim.state.id, kind="stable")]

    def describe(self) -> str:
        return f"compute {self.id} {self.group} {self.style}"


def global_value(sim, ref: Reference, word: str) -> tuple[float, bool]:
    """A global scalar or vector element of a compute or fix: (value, extensive)."""
    if ref.kind == "c":
        c = get_compute(sim, ref.name, word)
        check_global(c, ref, word)
        if ref.index is None:
            return float(c.compute_scalar(sim)), c.extensive
        return float(c.compute_vector(sim)[ref.index - 1]), c.extensive
    if ref.kind == "f":
        fix = sim.fixes.get(ref.name)
        if fix is None:
            raise InputError(f"'{word}' refers to fix '{ref.name}', which is not defined",
                             token=word, allowed=sorted(sim.fixes))
        ext = bool(getattr(fix, "extensive", False))
        if ref.index is None:
            if not hasattr(fix, "compute_scalar"):
                raise InputError(f"fix {ref.name} provides no global scalar for '{word}'", token=word)
            return float(fix.compute_scalar(sim)), ext
        if not hasattr(fix, "compute_vector"):
            raise InputError(f"fix {ref.name} provides no global vector for '{word}'", token=word)
        vec = fix.compute_vector(sim)
        if ref.index > len(vec):
            raise InputError(f"'{word}': fix {ref.name} has only {len(vec)} values", token=word)
        return float(vec[ref.index - 1]), ext
    raise InputError(f"'{word}' is not a compute or fix reference", token=word)


def check_global(c: Compute, ref: Reference, word: str) -> None:
    if ref.index is None and not c.scalar:
        hint = f" (it has a vector of {c.vector_size}: use {word}[1] ...)" if c.vector_size else ""
        raise InputError(f"'{word}': compute {c.id} ({c.style}) has no global scalar{hint}",
                         token=word)
    if ref.index is not None and not 1 <= ref.index <= c.vector_size:
        what = (f"its global vector has {c.vector_size} values" if c.vector_size
                else "it has no global vector")
        raise InputError(f"'{word}': compute {c.id} ({c.style}): {what}", token=word)


def check_peratom(c, ref: Reference, word: str) -> None:
    _check_columns(c, ref, word, "per-atom", getattr(c, "peratom_cols", None))


def peratom_source(sim, ref: Reference, word: str):
    """The compute (``c_ID``, ``c_ID[i]``) or fix (``f_ID``, ``f_ID[i]``: ``fix ave/atom``)
    whose per-atom values ``word`` names, checked to give them in that shape."""
    if ref.kind == "c":
        source = get_compute(sim, ref.name, word)
    else:
        source = sim.fixes.get(ref.name)
        if source is None:
            raise InputError(f"'{word}' refers to fix '{ref.name}', which is not defined",
                             token=word, allowed=sorted(sim.fixes))
    check_peratom(source, ref, word)
    return source


def check_local(c: Compute, ref: Reference, word: str) -> None:
    _check_columns(c, ref, word, "local", c.local_cols)


def _check_columns(c: Compute, ref: Reference, word: str, kind: str, cols) -> None:
    """A reference c_ID / c_ID[i] (f_ID / f_ID[i]) must match the compute's (fix's) per-atom
    or local output shape."""
    what, p = ("compute", "c") if isinstance(c, Compute) else ("fix", "f")
    if cols is None:
        style = getattr(c, "style", "") or type(c).__name__
        raise InputError(f"'{word}': {what} {c.id} ({style}) has no {kind} values", token=word)
    if cols == 0 and ref.index is not None:
        raise InputError(f"'{word}': {what} {c.id} gives a {kind} vector: write {p}_{c.id}",
                         token=word)
    if cols and (ref.index is None or not 1 <= ref.index <= cols):
        raise InputError(f"'{word}': {what} {c.id} gives {cols} {kind} columns: "
                         f"write {p}_{c.id}[1] .. {p}_{c.id}[{cols}]", token=word)


def column(values: np.ndarray, ref: Reference) -> np.ndarray:
    """One column of a per-atom or local result for a checked reference."""
    return values if values.ndim == 1 else values[:, ref.index - 1]
