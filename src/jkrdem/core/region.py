"""Geometric regions (LAMMPS ``region ID block|sphere|cylinder ...``), in box units.

A region answers two questions: which points lie inside (``contains``, boundary included, as
LAMMPS) and what axis-aligned box encloses it (``bounds``, used by ``create_box``). A region
with LAMMPS's ``move``/``rotate`` keywords (:func:`moving`) answers them for where its
equal-style variables put it at the current step; it reaches the variables through
``sim.variables`` (the script layer registers them there), never by importing the script layer.
"""
from __future__ import annotations

import weakref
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


# -- moving regions (LAMMPS ``move v_x v_y v_z`` / ``rotate v_theta Px Py Pz Rx Ry Rz``) ----
@dataclass(frozen=True)
class Motion:
    """Where a region is at a step: its definition rotated by θ (radians) about the axis
    through ``point`` along ``axis``, then displaced by (dx, dy, dz), as LAMMPS. ``move`` holds
    three equal-style variable names or None (LAMMPS ``NULL``); ``angle`` one name or None."""

    move: tuple[str | None, str | None, str | None] = (None, None, None)
    angle: str | None = None
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def __post_init__(self):
        if all(m is None for m in self.move) and self.angle is None:
            raise InputError("a region motion needs a move or a rotate variable")
        if self.angle is not None and not np.linalg.norm(self.axis) > 0:
            raise InputError(f"region rotate: the axis must be a nonzero vector, got "
                             f"{' '.join(f'{a:g}' for a in self.axis)}", token=str(self.axis[-1]))

    @property
    def variables(self) -> list[str]:
        return [v for v in (*self.move, self.angle) if v is not None]


def rotation(axis, angle: float) -> np.ndarray:
    """Right-handed rotation matrix by ``angle`` radians about ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


class _Moving:
    """A region that reads, at every use, as its definition placed where the variables put it
    at the current step (``sim.step``, as the variables see it), evaluated once per step as
    LAMMPS does. ``contains`` and ``bounds`` hold for any motion. The defining coordinates
    (``lo``/``hi``, ``center``, ``c1``/``c2`` ...) read as those of the moved region, so code
    written for the static styles (insertion) follows the motion; a rotating block or
    cylinder is no longer axis-aligned and has no such coordinates (reading one is an
    InputError naming the region), while a rotating sphere stays a sphere."""

    def __init__(self, base, motion: Motion, sim, rid: str = "region"):
        set_ = object.__setattr__       # the static styles are frozen dataclasses
        set_(self, "_base", base)
        set_(self, "_motion", motion)
        set_(self, "_sim", weakref.ref(sim))
        set_(self, "_rid", rid)
        set_(self, "_cache", (None, None))

    @property
    def base(self):
        return self._base

    @property
    def motion(self) -> Motion:
        return self._motion

    def check_variables(self, defined_only: bool = False) -> None:
        """Every variable is defined and equal-style (LAMMPS checks at the run's init);
        ``defined_only``: those defined so far (at the region command)."""
        store = self._store()
        for name in self._motion.variables:
            if defined_only and name not in store:
                continue
            style = store.style(name)       # an undefined one: InputError with did-you-mean
            if style != "equal":
                raise InputError(f"region {self._rid}: variable '{name}' is {style}-style; move "
                                 "and rotate need equal-style variables", token=f"v_{name}")

    def _store(self):
        sim = self._sim()
        store = None if sim is None else sim.variables
        if store is None:
            raise InputError(f"region {self._rid} moves with variables, which only an input "
                             "script (or Simulation.command) defines", token=self._rid)
        return store

    def placement(self) -> tuple[np.ndarray | None, np.ndarray]:
        """(R or None, d): a point p of the definition is at R (p − P) + P + d now."""
        sim = self._sim()
        key = None if sim is None else (sim.step, sim.time)
        cached_key, value = self._cache
        if key is not None and key == cached_key:
            return value
        self.check_variables()
        store = self._store()
        m = self._motion
        d = np.array([0.0 if v is None else store.number(v) for v in m.move])
        rot = None if m.angle is None else rotation(m.axis, store.number(m.angle))
        if not np.all(np.isfinite(d)) or (rot is not None and not np.all(np.isfinite(rot))):
            raise InputError(f"region {self._rid}: its move/rotate variables are not finite at "
                             f"step {sim.step}", token=self._rid)
        value = (rot, d)
        object.__setattr__(self, "_cache", (key, value))
        return value

    def to_world(self, p) -> np.ndarray:
        rot, d = self.placement()
        p = np.asarray(p, dtype=np.float64)
        if rot is None:
            return p + d
        point = np.asarray(self._motion.point)
        return (p - point) @ rot.T + point + d

    def to_local(self, x) -> np.ndarray:
        rot, d = self.placement()
        x = _points(x) - d
        if rot is None:
            return x
        point = np.asarray(self._motion.point)
        return (x - point) @ rot + point

    def contains(self, x) -> np.ndarray:
        return self._base.contains(self.to_local(x))

    def now(self):
        """The static region this one is at the current step, or None where it is none (a
        rotating block or cylinder)."""
        rot, d = self.placement()
        b = self._base
        if isinstance(b, Sphere):
            return Sphere(self.to_world(np.array(b.center)), b.radius)
        if rot is not None:
            return None
        if isinstance(b, Block):
            return Block(np.add(b.lo, d), np.add(b.hi, d))
        a = AXES.index(b.axis)
        i, j = b._across
        return Cylinder(b.axis, b.c1 + d[i], b.c2 + d[j], b.radius, b.lo + d[a], b.hi + d[a])

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        rot, _ = self.placement()
        b = self._base
        if rot is None or isinstance(b, Sphere):
            return self.now().bounds()
        if isinstance(b, Block):
            corners = np.array(np.meshgrid(*zip(b.lo, b.hi), indexing="ij")).reshape(3, -1).T
            w = self.to_world(corners)
            return w.min(axis=0), w.max(axis=0)
        # a rotated cylinder: its end discs' centres plus r·sqrt(1 − u_k²) along each axis k
        a = AXES.index(b.axis)
        i, j = b._across
        ends = np.zeros((2, 3))
        ends[:, i], ends[:, j], ends[:, a] = b.c1, b.c2, (b.lo, b.hi)
        w = self.to_world(ends)
        u = (w[1] - w[0]) / np.linalg.norm(w[1] - w[0])
        half = b.radius * np.sqrt(np.clip(1.0 - u * u, 0.0, 1.0))
        return w.min(axis=0) - half, w.max(axis=0) + half

    def __getattr__(self, name):
        # only for what the instance lacks: the static style's defining coordinates
        if name.startswith("_"):
            raise AttributeError(name)
        region = self.now()
        if region is None:
            style = type(self._base).__name__.lower()
            raise InputError(f"region {self._rid} rotates: a rotating {style} is not "
                             f"axis-aligned, so its '{name}' is not defined; insertion into it "
                             "is not supported (a moving one, or a rotating sphere, is)",
                             token=self._rid)
        return getattr(region, name)

    def __setattr__(self, name, value):
        raise AttributeError(f"region {self._rid} is read-only")

    def __eq__(self, other):
        return self is other

    def __hash__(self):
        return id(self)

    def __repr__(self):
        return f"Moving({self._base!r}, {self._motion!r})"


class MovingBlock(_Moving, Block):
    pass


class MovingSphere(_Moving, Sphere):
    pass


class MovingCylinder(_Moving, Cylinder):
    pass


_MOVING = {Block: MovingBlock, Sphere: MovingSphere, Cylinder: MovingCylinder}


def moving(region, motion: Motion, sim, rid: str = "region"):
    """``region`` with ``motion`` (LAMMPS ``move``/``rotate``), placed from ``sim.variables``.
    The result is an instance of the region's style, so every use of the style sees it."""
    cls = _MOVING.get(type(region))
    if cls is None:
        raise InputError(f"region {rid}: a {type(region).__name__} region cannot move",
                         token=rid, allowed=["block", "cylinder", "sphere"])
    return cls(region, motion, sim, rid)
