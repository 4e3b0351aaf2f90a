"""Primitive walls (``fix ID all wall/gran model ... primitive type T xplane|yplane|zplane P``).

A wall is a contact partner of infinite radius and mass with its own material type; it uses
the same composed contact kernel as particle pairs. Its per-particle contact history is a
per-atom field of the particle state, so it follows every reorder of the particles.
"""
from __future__ import annotations

import numpy as np

from ..contact.compose import compose_model
from ..contact.history import HIST_LEN
from ..contact.model import ContactModel, parse_model
from ..contact.table import build_table
from ..core.errors import InputError, unknown
from ..integrate.fixes import Fix

PLANES = {"xplane": 0, "yplane": 1, "zplane": 2}


class PlaneWall(Fix):
    """Plane x[axis] = position; particles on either side are pushed away from it."""

    def __init__(self, id: str, model: ContactModel | str, plane: str, position: float,
                 material_type: int, group: str = "all"):
        super().__init__(id, group)
        self.model = parse_model(model) if isinstance(model, str) else model
        if plane not in PLANES:
            raise unknown("primitive wall", plane, PLANES)
        self.plane = plane
        self.axis = PLANES[plane]
        self.position = float(position)
        self.material_type = int(material_type)
        self.velocity = np.zeros(3)
        self.coef = None
        self._kernels = None

    @property
    def history_field(self) -> str:
        return f"wallhist:{self.id}"

    def setup(self, sim) -> None:
        if not 1 <= self.material_type <= sim.ntypes:
            raise InputError(f"wall {self.id}: material type {self.material_type} is not one of "
                             f"the box's types 1..{sim.ntypes}", token=str(self.material_type))
        self.coef = build_table(self.model, sim.materials, sim.ntypes)
        self._kernels = compose_model(self.model)
        if not sim.state.has_field(self.history_field):
            sim.state.add_field(self.history_field, (HIST_LEN,))

    def remove(self, sim) -> None:
        sim.state.remove_field(self.history_field)

    def post_force(self, sim, update: bool) -> None:
        s = sim.state
        self._kernels.plane_wall_forces(
            s.x, s.v, s.omega, s.radius, s.mass, s.type, self.axis, self.position,
            self.material_type, self.velocity, s.field(self.history_field), self.coef, sim.dt,
            update, s.f, s.torque)
