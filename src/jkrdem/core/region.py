"""Geometric regions (LAMMPS ``region ID block|sphere|cylinder ...``), in box units.

A region answers two questions: which points lie inside (``contains``, boundary included, as
LAMMPS) and what axis-aligned box encloses it (``bounds``, used by ``create_box``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError

AXES = ("x", "y", "z")


def _points(x) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] != 3:
        raise InputError(f"region test points must have shape (n, 3), got {x.shape}")
    return x


@dataclass(frozen=True)
class Block:
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def __post_init__(self):
        object.__setattr__(self, "lo", tuple(float(v) for v in self.lo))
        object.__setattr__(self, "hi", tuple(float(v) for v in self.hi))
        for ax, a, b in zip(AXES, self.lo, self.hi):
            if not a < b:
                raise InputError(f"block {ax}lo {a:g} must be below {ax}hi {b:g}", token=str(b))

    def contains(self, x) -> np.ndarray:
        x = _points(x)
        return np.all((x >= np.array(self.lo)) & (x <= np.array(self.hi)), axis=1)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array(self.lo), np.array(self.hi)


@dataclass(frozen=True)
class Sphere:
    center: tuple[float, float, float]
    radius: float

    def __post_init__(self):
        object.__setattr__(self, "center", tuple(float(v) for v in self.center))
        if not self.radius > 0:
            raise InputError(f"sphere radius must be positive, got {self.radius:g}",
                             token=str(self.radius))

    def contains(self, x) -> np.ndarray:
        d = _points(x) - np.array(self.center)
        return np.einsum("ij,ij->i", d, d) <= self.radius ** 2

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        c = np.array(self.center)
        return c - self.radius, c + self.radius


@dataclass(frozen=True)
class Cylinder:
    """Axis ``x|y|z``; (c1, c2) is the axis position in the other two coordinates in x, y, z
    order (axis z: x, y; axis y: x, z; axis x: y, z), as LAMMPS."""

    axis: str
    c1: float
    c2: float
    radius: float
    lo: float
    hi: float

    def __post_init__(self):
        if self.axis not in AXES:
            raise InputError(f"cylinder axis must be x, y or z, got '{self.axis}'",
                             token=self.axis, allowed=AXES)
        if not self.radius > 0:
            raise InputError(f"cylinder radius must be positive, got {self.radius:g}",
                             token=str(self.radius))
        if not self.lo < self.hi:
            raise InputError(f"cylinder lo {self.lo:g} must be below hi {self.hi:g}",
                             token=str(self.hi))

    @property
    def _across(self) -> tuple[int, int]:
        a = AXES.index(self.axis)
        return tuple(k for k in range(3) if k != a)

    def contains(self, x) -> np.ndarray:
        x = _points(x)
        a = AXES.index(self.axis)
        i, j = self._across
        r2 = (x[:, i] - self.c1) ** 2 + (x[:, j] - self.c2) ** 2
        return (r2 <= self.radius ** 2) & (x[:, a] >= self.lo) & (x[:, a] <= self.hi)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = np.zeros(3), np.zeros(3)
        a = AXES.index(self.axis)
        i, j = self._across
        lo[a], hi[a] = self.lo, self.hi
        lo[i], hi[i] = self.c1 - self.radius, self.c1 + self.radius
        lo[j], hi[j] = self.c2 - self.radius, self.c2 + self.radius
        return lo, hi
