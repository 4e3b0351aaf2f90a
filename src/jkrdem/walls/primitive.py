"""Primitive walls (``fix ID all wall/gran model ... primitive type T xplane|yplane|zplane P``
and ``... xcylinder|ycylinder|zcylinder R c1 c2``).

A wall is a contact partner of infinite radius and mass with its own material type; it uses
the same composed contact kernel as particle pairs. Its per-particle contact history is a
per-atom field of the particle state, so it follows every reorder of the particles.
"""
from __future__ import annotations

import numpy as np

from ..contact import drivers, precompile, registry
from ..contact.compose import compose_model
from ..contact.history import ACTIVE, row_length
from ..contact.model import ContactModel, parse_model
from ..contact.table import build_table
from ..contact.wall_shapes import CYLINDER, PLANE
from ..core.errors import InputError, finite_number, unknown
from ..integrate.fixes import Fix

PLANES = {"xplane": 0, "yplane": 1, "zplane": 2}
CYLINDERS = {"xcylinder": 0, "ycylinder": 1, "zcylinder": 2}


def wall_model(model: ContactModel | str, wall_id: str) -> ContactModel:
    """The wall's contact model, refused when a chosen sub-model declares no wall support
    (``cohesion bond``: bonds form between particles only)."""
    model = parse_model(model) if isinstance(model, str) else model
    for decl in registry.chosen(model):
        if not decl.walls:
            allowed = [n for n in registry.names(decl.slot) if registry.get(decl.slot, n).walls]
            raise InputError(f"wall {wall_id}: '{decl.slot} {decl.name}' acts between particles "
                             "only; give the wall the model without it"
                             + (" (walls never bond)" if decl.name == "bond" else ""),
                             token=decl.name, allowed=allowed)
    return model


class PrimitiveWall(Fix):
    """What every primitive wall shares: model, material type, coefficient table, history."""

    adds_force_only = True

    def __init__(self, id: str, model: ContactModel | str, material_type: int, group: str):
        super().__init__(id, group)
        self.model = wall_model(model, id)
        self.material_type = int(material_type)
        self.coef = None
        self._kernels = None
        self._walls: list[PrimitiveWall] = [self]
        self._waited = True
        self._chunk_for = None
        self._address = drivers.ChunkAddress()

    @property
    def history_field(self) -> str:
        return f"wallhist:{self.id}"

    @property
    def wall_material_types(self) -> tuple[int, ...]:
        """Material types the start-up summary reports the wall contact for."""
        return (self.material_type,)

    def setup(self, sim) -> None:
        if not 1 <= self.material_type <= sim.ntypes:
            raise InputError(f"wall {self.id}: material type {self.material_type} is not one of "
                             f"the box's types 1..{sim.ntypes}", token=str(self.material_type))
        self.coef = build_table(self.model, sim.materials, sim.ntypes)
        self._kernels = compose_model(self.model)
        self.fuse([self])           # until fuse_primitive_walls groups the walls of a run
        width = row_length(self.model)      # only the columns this model's kernel uses
        s = sim.state
        if s.has_field(self.history_field) and s.field(self.history_field).shape[1] != width:
            s.remove_field(self.history_field)
        if not s.has_field(self.history_field):
            s.add_field(self.history_field, (width,))

    def remove(self, sim) -> None:
        sim.state.remove_field(self.history_field)

    def contact_count(self, sim) -> int:
        """Particles in contact with this wall at the last force evaluation (its history)."""
        if not sim.state.has_field(self.history_field):
            return 0
        return int(np.count_nonzero(sim.state.field(self.history_field)[:, ACTIVE]))

    # -- one kernel call for all primitive walls of one model ---------------------------
    def wall_row(self) -> tuple[int, int, tuple[float, float, float], np.ndarray]:
        """(shape, axis, parameters, velocity) of this wall for ``_primitive_chunk``."""
        raise NotImplementedError

    def fuse(self, walls: list["PrimitiveWall"]) -> None:
        """This wall computes the contacts of ``walls`` (itself first) in one pass; an empty
        list: another wall does this one's."""
        self._walls = walls
        self._hists_for = None
        if walls:
            rows = [w.wall_row() for w in walls]
            self._shape = np.array([r[0] for r in rows], dtype=np.int64)
            self._axis = np.array([r[1] for r in rows], dtype=np.int64)
            self._params = np.array([r[2] for r in rows], dtype=np.float64)
            self._wall_v = np.array([r[3] for r in rows], dtype=np.float64)
            self._types = np.array([w.material_type for w in walls], dtype=np.int64)

    def kernel_args(self, sim, update: bool) -> tuple:
        s = sim.state
        key = (s.layout_version, s.n)
        if self._hists_for != key:      # views of the history fields, made again when rows move
            self._hists = tuple(s.field(w.history_field) for w in self._walls)
            self._hists_for = key
        hists = self._hists
        return (s.x, s.v, s.omega, s.radius, s.mass, s.type, self._shape, self._axis,
                self._params, self._types, self._wall_v, hists, self.coef, sim.dt, update,
                sim.threads_now, s.f, s.torque)

    def precompile_requests(self, sim) -> list:
        if not self._walls:
            return []
        self._waited = False
        return [(self._kernels, "_primitive_chunk",
                 drivers.primitive_chunk_args(*self.kernel_args(sim, True)))]

    def idle_in(self, hook: str, sim) -> bool:
        return hook == "post_force" and not self._walls     # another wall computes this one

    def post_force(self, sim, update: bool) -> None:
        if not self._walls:
            return
        if not self._waited:
            precompile.wait_for(self._kernels, "_primitive_chunk")
            self._waited = True
        args = self.kernel_args(sim, update)
        # the chunk's address goes with the argument types it was compiled for: the history
        # views are made again when rows move, and their tuple grows with the fused walls
        key = (self._kernels, self._hists_for, len(self._walls))
        if self._chunk_for != key:
            self._chunk = self._address.get(self._kernels._primitive_chunk,
                                            drivers.primitive_chunk_args(*args))
            self._chunk_for = key
        drivers.primitive_walls_forces(self._chunk, *args)


def fuse_primitive_walls(fixes) -> None:
    """Group the primitive walls by contact model: the first of each group computes the
    group's contacts in one pass over the particles (one kernel launch per model, not per wall),
    wall after wall in declaration order."""
    groups: dict[str, list[PrimitiveWall]] = {}
    for fix in fixes:
        if isinstance(fix, PrimitiveWall):
            groups.setdefault(fix.model.describe(), []).append(fix)
    for walls in groups.values():
        walls[0].fuse(walls)
        for other in walls[1:]:
            other.fuse([])


class PlaneWall(PrimitiveWall):
    """Plane x[axis] = position; particles on either side are pushed away from it."""

    def __init__(self, id: str, model: ContactModel | str, plane: str, position: float,
                 material_type: int, group: str = "all"):
        super().__init__(id, model, material_type, group)
        if plane not in PLANES:
            raise unknown("primitive wall", plane, PLANES)
        self.plane = plane
        self.axis = PLANES[plane]
        self.position = finite_number(position, f"{plane} position")
        self.velocity = np.zeros(3)

    def setup(self, sim) -> None:
        super().setup(sim)
        ax = self.axis
        lo, hi = float(sim.box.lo[ax]), float(sim.box.hi[ax])
        if not sim.box.shrink_wrapped[ax] and not lo <= self.position <= hi:
            sim.warn(f"wall {self.id}: {self.plane} {self.position:g} lies outside the box "
                     f"({'xyz'[ax]} from {lo:g} to {hi:g}): no particle inside the box touches it")

    def wall_row(self):
        return PLANE, self.axis, (self.position, 0.0, 0.0), self.velocity


class CylinderWall(PrimitiveWall):
    """Cylinder of radius R around the axis line through (c1, c2) (the two other coordinates in
    x, y, z order, as LIGGGHTS: ``zcylinder R cx cy``). Inside, particles are pushed towards the
    axis; outside, away from it."""

    def __init__(self, id: str, model: ContactModel | str, cylinder: str, radius: float,
                 c1: float, c2: float, material_type: int, group: str = "all"):
        super().__init__(id, model, material_type, group)
        if cylinder not in CYLINDERS:
            raise unknown("primitive wall", cylinder, CYLINDERS)
        if not finite_number(radius, f"{cylinder} radius") > 0:
            raise InputError(f"{cylinder} radius must be positive, got {radius}", token=str(radius))
        self.cylinder = cylinder
        self.axis = CYLINDERS[cylinder]
        self.radius = float(radius)
        self.center = (finite_number(c1, f"{cylinder} centre"),
                       finite_number(c2, f"{cylinder} centre"))

    def wall_row(self):
        return CYLINDER, self.axis, (self.radius, *self.center), np.zeros(3)
