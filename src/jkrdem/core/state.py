"""Particle state as a structure of arrays with growable capacity.

All per-particle arrays live in one place so that a reorder (spatial sort at a neighbour
rebuild) or a growth permutes every one of them, including the per-atom fields that other
parts register (primitive-wall contact history, for instance). Public attributes are views
of the first ``n`` rows, so kernels receive contiguous arrays without copies.
"""
from __future__ import annotations

import numpy as np

from .errors import InputError

# name -> (trailing shape, dtype)
_CORE_FIELDS = {
    "id": ((), np.int64),
    "type": ((), np.int32),
    "mask": ((), np.int32),       # group membership bits (bit 0 = group 'all')
    "x": ((3,), np.float64),
    "v": ((3,), np.float64),
    "omega": ((3,), np.float64),
    "f": ((3,), np.float64),
    "torque": ((3,), np.float64),
    "radius": ((), np.float64),
    "density": ((), np.float64),
    "mass": ((), np.float64),
    "image": ((3,), np.int32),    # periodic image counts, as LAMMPS ix iy iz
}


class ParticleState:
    """Structure-of-arrays particle store.

    >>> s = ParticleState()
    >>> ids = s.add(x=[[0, 0, 0], [1, 0, 0]], radius=0.5, density=1000.0)
    >>> s.n, list(ids)
    (2, [1, 2])
    """

    def __init__(self, capacity: int = 64):
        self.n = 0
        self.layout_version = 0   # bumped whenever rows move, so index-based lists know to rebuild
        self._next_id = 1
        self._arrays: dict[str, np.ndarray] = {}
        self._fields: dict[str, tuple[tuple[int, ...], type]] = {}
        self._capacity = 0
        for name, (shape, dtype) in _CORE_FIELDS.items():
            self._fields[name] = (shape, dtype)
        self._grow(max(capacity, 1))

    # -- storage -------------------------------------------------------------------------
    def _grow(self, capacity: int) -> None:
        for name, (shape, dtype) in self._fields.items():
            new = np.zeros((capacity,) + shape, dtype=dtype)
            old = self._arrays.get(name)
            if old is not None:
                new[: self.n] = old[: self.n]
            self._arrays[name] = new
        self._capacity = capacity
        self._refresh_views()

    def reserve(self, capacity: int) -> None:
        if capacity > self._capacity:
            self._grow(max(capacity, 2 * self._capacity))

    def add_field(self, name: str, shape: tuple[int, ...] = (), dtype=np.float64) -> np.ndarray:
        """Register an extra per-atom array (zero-initialised) that moves with the particles."""
        if name in self._fields:
            raise ValueError(f"per-atom field {name!r} exists already")
        self._fields[name] = (tuple(shape), dtype)
        self._arrays[name] = np.zeros((self._capacity,) + tuple(shape), dtype=dtype)
        return self.field(name)

    def remove_field(self, name: str) -> None:
        if name in _CORE_FIELDS:
            raise ValueError(f"cannot remove core field {name!r}")
        self._fields.pop(name, None)
        self._arrays.pop(name, None)

    def has_field(self, name: str) -> bool:
        return name in self._fields

    def field(self, name: str) -> np.ndarray:
        return self._arrays[name][: self.n]

    def field_names(self) -> list[str]:
        return list(self._fields)

    def field_spec(self, name: str) -> tuple[tuple[int, ...], type]:
        """(trailing shape, dtype) of a per-atom array."""
        return self._fields[name]

    def _refresh_views(self) -> None:
        # core fields as plain attributes (views of the first n rows): the step loop reads them
        # several times per step, so they must cost no more than an attribute lookup
        for name in _CORE_FIELDS:
            setattr(self, name, self._arrays[name][: self.n])

    # -- particles -----------------------------------------------------------------------
    def add(self, x, radius, density, *, type=1, v=None, omega=None, ids=None,
            mask: int = 1) -> np.ndarray:
        """Append particles; scalars broadcast. Returns their ids."""
        x = np.atleast_2d(np.asarray(x, dtype=np.float64))
        if x.shape[1] != 3:
            raise InputError(f"positions must have 3 components, got shape {x.shape}")
        k = x.shape[0]
        radius = np.broadcast_to(np.asarray(radius, dtype=np.float64), (k,))
        density = np.broadcast_to(np.asarray(density, dtype=np.float64), (k,))
        # NaN fails every comparison: refused here, not at a kernel's first division
        for name, values in (("radius", radius), ("density", density)):
            bad = ~((values > 0.0) & np.isfinite(values))
            if bad.any():
                raise InputError(f"{name} must be a positive finite number, got "
                                 f"{float(values[np.argmax(bad)])!r}", token=name)
        for name, values in (("position", x), ("velocity", v), ("angular velocity", omega)):
            if values is not None and not np.isfinite(np.asarray(values, dtype=np.float64)).all():
                raise InputError(f"every {name} component must be finite (no nan or inf)",
                                 token=name)
        self.reserve(self.n + k)
        s = slice(self.n, self.n + k)
        a = self._arrays
        if ids is None:
            ids = np.arange(self._next_id, self._next_id + k, dtype=np.int64)
        else:
            ids = np.asarray(ids, dtype=np.int64)
            if ids.shape != (k,) or np.any(ids <= 0):
                raise InputError("ids must be positive, one per particle")
            if np.intersect1d(ids, self.id).size or np.unique(ids).size != k:
                raise InputError("particle ids must be unique")
        a["id"][s] = ids
        a["type"][s] = np.broadcast_to(np.asarray(type, dtype=np.int32), (k,))
        a["mask"][s] = mask
        a["x"][s] = x
        a["v"][s] = 0.0 if v is None else np.broadcast_to(np.asarray(v, dtype=np.float64), (k, 3))
        a["omega"][s] = 0.0 if omega is None else np.broadcast_to(np.asarray(omega, dtype=np.float64), (k, 3))
        a["f"][s] = 0.0
        a["torque"][s] = 0.0
        a["radius"][s] = radius
        a["density"][s] = density
        a["image"][s] = 0
        for name in self._fields:
            if name not in _CORE_FIELDS:
                a[name][s] = 0
        self.n += k
        self._refresh_views()
        self.layout_version += 1
        self.update_mass(s)
        self._next_id = max(self._next_id, int(ids.max()) + 1)
        return ids

    def rows_of(self, rows) -> dict[str, np.ndarray]:
        """Every per-atom array (registered fields too) at ``rows``: all a particle takes along
        when it moves to another MPI rank."""
        return {name: self._arrays[name][: self.n][rows] for name in self._fields}

    def append_rows(self, data: dict[str, np.ndarray]) -> None:
        """Append particles given as :meth:`rows_of` gives them (ids kept; fields the data
        lacks start at zero)."""
        k = int(np.asarray(data["id"]).shape[0])
        if k == 0:
            return
        self.reserve(self.n + k)
        s = slice(self.n, self.n + k)
        for name in self._fields:
            self._arrays[name][s] = data[name] if name in data else 0
        self.n += k
        self._refresh_views()
        self.layout_version += 1
        self._next_id = max(self._next_id, int(np.max(data["id"])) + 1)

    def with_extra_rows(self, extra: int, names) -> dict[str, np.ndarray]:
        """Views of the core arrays ``names`` over the first n + ``extra`` rows: the rows past
        n hold ghost copies of other ranks' particles (``domain/``), overwritten by any
        append and never part of ``n``."""
        self.reserve(self.n + extra)
        return {name: self._arrays[name][: self.n + extra] for name in names}

    @property
    def next_id(self) -> int:
        """The id the next added particle gets."""
        return self._next_id

    @next_id.setter
    def next_id(self, value: int) -> None:
        self._next_id = int(value)

    def update_mass(self, where=slice(None)) -> None:
        """mass = density * volume of the sphere (after radius or density changed)."""
        r = self.radius[where]
        self.mass[where] = self.density[where] * (4.0 / 3.0) * np.pi * r ** 3

    def permute(self, order: np.ndarray) -> None:
        """Reorder every per-atom array so that new row k is old row order[k]."""
        for name, arr in self._arrays.items():
            arr[: self.n] = arr[: self.n][order]
        self.layout_version += 1

    def swap(self, a: np.ndarray, b: np.ndarray) -> None:
        """Rows ``a[k]`` and ``b[k]`` trade places, every per-atom field with them (``a`` and
        ``b`` disjoint): a few rows move instead of all of them."""
        for arr in self._arrays.values():
            arr[a], arr[b] = arr[b], arr[a]
        self.layout_version += 1

    def remove(self, rows, keep_order: bool = True) -> None:
        """Delete the particles at ``rows``; every per-atom field (group bits, wall histories,
        fix data) goes with its particle. The others keep their order unless not
        ``keep_order``: then the last survivors fill the holes, which moves a few rows instead
        of all of them (MPI migration, where a rank's leavers are spread through its rows)."""
        gone = np.zeros(self.n, dtype=bool)
        gone[np.asarray(rows, dtype=np.int64)] = True
        if not gone.any():
            return
        left = self.n - int(gone.sum())
        if keep_order:
            keep = np.flatnonzero(~gone)
            self.permute(np.concatenate([keep, np.flatnonzero(gone)]))
        else:
            holes = np.flatnonzero(gone[:left])
            movers = left + np.flatnonzero(~gone[left:])
            for arr in self._arrays.values():
                arr[holes] = arr[movers]
            self.layout_version += 1
        self.n = left
        self._refresh_views()

    def renumber(self) -> np.ndarray:
        """Ids become 1..N in the order of the old ids (LAMMPS ``compress yes``); returns the
        old ids in increasing order (old id ``old[k]`` is now ``k + 1``)."""
        old = np.sort(self.id)
        new = np.empty(self.n, dtype=np.int64)
        new[np.argsort(self.id, kind="stable")] = np.arange(1, self.n + 1)
        self.id[:] = new
        self._next_id = self.n + 1
        return old

    def index_of(self, ids) -> np.ndarray:
        """Current row of each id (raises InputError for unknown ids)."""
        ids = np.asarray(ids, dtype=np.int64)
        order = np.argsort(self.id, kind="stable")
        pos = np.searchsorted(self.id, ids, sorter=order)
        pos = np.minimum(pos, self.n - 1)
        rows = order[pos] if self.n else pos
        if self.n == 0 or np.any(self.id[rows] != ids):
            raise InputError("unknown particle id")
        return rows

    def by_id(self, name: str) -> np.ndarray:
        """Copy of a per-atom array ordered by particle id."""
        return self.field(name)[np.argsort(self.id, kind="stable")].copy()
