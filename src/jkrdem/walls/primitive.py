"""Primitive walls (``fix ID all wall/gran model ... primitive type T xplane|yplane|zplane P``
and ``... xcylinder|ycylinder|zcylinder R c1 c2``).

A wall is a contact partner of infinite radius and mass with its own material type; it uses
the same composed contact kernel as particle pairs. Its per-particle contact history is a
per-atom field of the particle state, so it follows every reorder of the particles.
"""
from __future__ import annotations

import numpy as np

from ..contact import precompile
from ..contact.compose import compose_model
from ..contact.history import row_length
from ..contact.model import ContactModel, parse_model
from ..contact.table import build_table
from ..core.errors import InputError, unknown
from ..integrate.fixes import Fix

PLANES = {"xplane": 0, "yplane": 1, "zplane": 2}
CYLINDERS = {"xcylinder": 0, "ycylinder": 1, "zcylinder": 2}


def wall_model(model: ContactModel | str, wall_id: str) -> ContactModel:
    """The wall's contact model; bonds form between particles only, so a wall refuses them."""
    model = parse_model(model) if isinstance(model, str) else model
    if model.cohesion == "bond":
        raise InputError(f"wall {wall_id}: 'cohesion bond' acts between particles only; give the "
                         "wall the model without it (walls never bond)", token="bond",
                         allowed=["off", "sjkr", "sjkr2"])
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
        self._kernel = None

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
        self._kernel = getattr(self._kernels, self.kernel_name)
        width = row_length(self.model)      # only the columns this model's kernel uses
        s = sim.state
        if s.has_field(self.history_field) and s.field(self.history_field).shape[1] != width:
            s.remove_field(self.history_field)
        if not s.has_field(self.history_field):
            s.add_field(self.history_field, (width,))

    def remove(self, sim) -> None:
        sim.state.remove_field(self.history_field)

    # the composed kernel this wall calls and its arguments (subclasses say which)
    kernel_name = ""

    def kernel_args(self, sim, update: bool) -> tuple:
        raise NotImplementedError

    def precompile_requests(self, sim) -> list:
        self._waited = False
        return [(self._kernels, self.kernel_name, self.kernel_args(sim, True))]

    def post_force(self, sim, update: bool) -> None:
        if not getattr(self, "_waited", True):
            precompile.wait_for(self._kernels, self.kernel_name)
            self._waited = True
        self._kernel(*self.kernel_args(sim, update))


class PlaneWall(PrimitiveWall):
    """Plane x[axis] = position; particles on either side are pushed away from it."""

    def __init__(self, id: str, model: ContactModel | str, plane: str, position: float,
                 material_type: int, group: str = "all"):
        super().__init__(id, model, material_type, group)
        if plane not in PLANES:
            raise unknown("primitive wall", plane, PLANES)
        self.plane = plane
        self.axis = PLANES[plane]
        self.position = float(position)
        self.velocity = np.zeros(3)

    kernel_name = "plane_wall_forces"

    def kernel_args(self, sim, update: bool) -> tuple:
        s = sim.state
        return (s.x, s.v, s.omega, s.radius, s.mass, s.type, self.axis, self.position,
                self.material_type, self.velocity, s.field(self.history_field), self.coef,
                sim.dt, update, s.f, s.torque)


class CylinderWall(PrimitiveWall):
    """Cylinder of radius R around the axis line through (c1, c2) (the two other coordinates in
    x, y, z order, as LIGGGHTS: ``zcylinder R cx cy``). Inside, particles are pushed towards the
    axis; outside, away from it."""

    def __init__(self, id: str, model: ContactModel | str, cylinder: str, radius: float,
                 c1: float, c2: float, material_type: int, group: str = "all"):
        super().__init__(id, model, material_type, group)
        if cylinder not in CYLINDERS:
            raise unknown("primitive wall", cylinder, CYLINDERS)
        if radius <= 0:
            raise InputError(f"{cylinder} radius must be positive, got {radius}", token=str(radius))
        self.cylinder = cylinder
        self.axis = CYLINDERS[cylinder]
        self.radius = float(radius)
        self.center = (float(c1), float(c2))

    kernel_name = "cylinder_wall_forces"

    def kernel_args(self, sim, update: bool) -> tuple:
        s = sim.state
        return (s.x, s.v, s.omega, s.radius, s.mass, s.type, self.axis, self.radius,
                self.center[0], self.center[1], self.material_type, s.field(self.history_field),
                self.coef, sim.dt, update, s.f, s.torque)
