"""Simulation box with per-axis boundary style, as LAMMPS/LIGGGHTS ``boundary x y z``.

Styles: ``p`` periodic, ``f`` fixed (a particle leaving it stops the run), ``s`` shrink-wrapped
and ``m`` shrink-wrapped with the initial bounds as minimum (the box follows the particles).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import InputError, unknown

BOUNDARY_STYLES = ("p", "f", "s", "m")


@dataclass
class Box:
    lo: np.ndarray
    hi: np.ndarray
    boundary: tuple[str, str, str] = ("p", "p", "p")
    initial_lo: np.ndarray = field(init=False)
    initial_hi: np.ndarray = field(init=False)

    def __post_init__(self):
        self.lo = np.array(self.lo, dtype=np.float64).reshape(3)
        self.hi = np.array(self.hi, dtype=np.float64).reshape(3)
        self.boundary = tuple(parse_boundary(self.boundary))
        # beyond ±1e100 m the positions' round-off exceeds any particle size: contacts would be
        # missed or the cell grid overflow, so such a box is a mistake
        if not (np.isfinite(self.lo).all() and np.isfinite(self.hi).all()) or \
                np.abs(np.concatenate([self.lo, self.hi])).max() > 1e100:
            raise InputError(f"box bounds {self.lo.tolist()} to {self.hi.tolist()} must be finite "
                             "numbers within ±1e100", token="box")
        if np.any(self.hi <= self.lo):
            raise InputError(f"box upper bounds {self.hi.tolist()} must exceed lower bounds {self.lo.tolist()}")
        self.initial_lo = self.lo.copy()
        self.initial_hi = self.hi.copy()

    @property
    def periodic(self) -> np.ndarray:
        return np.array([b == "p" for b in self.boundary])

    @property
    def fixed(self) -> np.ndarray:
        return np.array([b == "f" for b in self.boundary])

    @property
    def shrink_wrapped(self) -> np.ndarray:
        return np.array([b in ("s", "m") for b in self.boundary])

    @property
    def length(self) -> np.ndarray:
        return self.hi - self.lo

    def volume(self) -> float:
        return float(np.prod(self.length))

    def shrink_wrap(self, x: np.ndarray, radius: np.ndarray) -> None:
        """Make shrink-wrapped axes enclose every particle centre, as LAMMPS and LIGGGHTS wrap
        the atom coordinates (not the spheres), padded by 1e-4 of the initial length as LAMMPS
        pads them (one particle or a flat layer still spans a box); ``m`` never below the
        initial bounds. ``radius`` is unused: the faces are no walls."""
        if x.shape[0] == 0:
            return
        for ax, style in enumerate(self.boundary):
            if style not in ("s", "m"):
                continue
            pad = 1e-4 * float(self.initial_hi[ax] - self.initial_lo[ax])
            lo = float(np.min(x[:, ax])) - pad
            hi = float(np.max(x[:, ax])) + pad
            if style == "m":
                lo = min(lo, self.initial_lo[ax])
                hi = max(hi, self.initial_hi[ax])
            self.lo[ax], self.hi[ax] = lo, hi


def parse_boundary(styles) -> list[str]:
    styles = list(styles)
    if len(styles) != 3:
        raise InputError(f"boundary needs 3 styles (x y z), got {len(styles)}")
    for s in styles:
        if s not in BOUNDARY_STYLES:
            raise unknown("boundary style", s, BOUNDARY_STYLES)
    return styles
