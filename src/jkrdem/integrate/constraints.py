"""Fixes that constrain the motion of a group: ``freeze``, ``viscous`` and ``wall/reflect``.

Where each acts in the step (``fixes.py`` lists the hooks; ``plan.py`` the declarations):

- ``Freeze`` overwrites forces, so it says ``adds_force_only = False`` (gravity is then not
  folded into the kick, where it would be added after the zeroing) and moves itself behind
  every other fix at each run's set-up, so that its ``post_force`` comes after every force;
- ``Viscous`` only adds -γv (``adds_force_only``): gravity may still ride on the kick;
- ``WallReflect`` works in ``pre_exchange``, after every ``initial_integrate`` (LAMMPS does it
  in ``post_integrate``), and declares ``moves_particles``: the neighbour-list displacement
  test is then made on the reflected positions, not folded into the drift.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..core.errors import InputError, unknown
from .fixes import Fix

FACES = ("xlo", "xhi", "ylo", "yhi", "zlo", "zhi")


@njit(cache=True)
def freeze_forces(f, torque, mask, groupbit):
    """Zero f and torque of the group; returns the force summed before (a serial sum, so the
    value does not depend on the thread count)."""
    fx = fy = fz = 0.0
    for i in range(f.shape[0]):
        if mask[i] & groupbit == 0:
            continue
        fx += f[i, 0]
        fy += f[i, 1]
        fz += f[i, 2]
        for d in range(3):
            f[i, d] = 0.0
            torque[i, d] = 0.0
    return fx, fy, fz


@njit(cache=True, parallel=True)
def viscous_drag(f, v, type_, mask, groupbit, gamma):
    for i in prange(f.shape[0]):
        if mask[i] & groupbit == 0:
            continue
        g = gamma[type_[i]]
        for d in range(3):
            f[i, d] -= g * v[i, d]


@njit(cache=True, parallel=True)
def reflect(x, v, mask, groupbit, dim, upper, coord):
    """Mirror the centres beyond ``coord`` back inside and reverse their normal velocity."""
    for i in prange(x.shape[0]):
        if mask[i] & groupbit == 0:
            continue
        if (x[i, dim] > coord) if upper else (x[i, dim] < coord):
            x[i, dim] = 2.0 * coord - x[i, dim]
            v[i, dim] = -v[i, dim]


class Freeze(Fix):
    """``fix ID group freeze`` (LIGGGHTS/LAMMPS GRANULAR): the force and torque of the group
    are zeroed after every other force of the step. Velocities are left as they are, as
    LAMMPS does: a frozen particle keeps the velocity and spin it had (usually zero) and the
    integrator moves it at that velocity. ``f_ID[1..3]``: the total force on the group before
    it was zeroed, at the last force evaluation (force units, extensive)."""
    reduction = "sum"

    adds_force_only = False
    acts_last = True            # it must see every other force of the step
    extensive = True

    def __init__(self, id: str, group: str = "all"):
        super().__init__(id, group)
        self._removed = np.zeros(3)

    def post_force(self, sim, update: bool) -> None:
        s = sim.state
        self._removed[:] = freeze_forces(s.f, s.torque, s.mask, sim.group_bit(self.group))

    def compute_vector(self, sim) -> np.ndarray:
        return self._removed.copy()


class Viscous(Fix):
    """``fix ID group viscous gamma [scale T ratio ...]``: a drag F = -γ_t v on every particle
    of the group (force/velocity units: kg/s in si), γ_t = gamma·ratio for the types scaled,
    gamma for the others. The spin is not damped (as LAMMPS)."""

    adds_force_only = True

    def __init__(self, id: str, gamma: float, scale: dict[int, float] | None = None,
                 group: str = "all"):
        super().__init__(id, group)
        self.gamma = float(gamma)
        self.scale = {int(t): float(r) for t, r in (scale or {}).items()}
        self._gamma_t = None

    def setup(self, sim) -> None:
        bad = [t for t in self.scale if not 1 <= t <= sim.ntypes]
        if bad:
            raise InputError(f"fix viscous {self.id}: scale type {bad[0]} is not one of the "
                             f"box's types 1..{sim.ntypes}", token=str(bad[0]))
        gamma = np.full(sim.ntypes + 1, self.gamma)
        for t, ratio in self.scale.items():
            gamma[t] = self.gamma * ratio
        self._gamma_t = gamma

    def post_force(self, sim, update: bool) -> None:
        s = sim.state
        viscous_drag(s.f, s.v, s.type, s.mask, sim.group_bit(self.group), self._gamma_t)


class WallReflect(Fix):
    """``fix ID group wall/reflect face arg ... [units box|lattice]``: a particle of the group
    whose centre has crossed a wall after the position update is mirrored back inside and the
    velocity component normal to the wall reversed (LAMMPS; the spin is kept). ``walls`` holds
    (face, kind, value): kind 'edge' (the box boundary, value None), 'coord' (a position) or
    'variable' (an equal-style variable's name, evaluated every step with ``step`` and
    ``time`` of the step being made, as LAMMPS). Not on periodic axes."""

    moves_particles = True

    def __init__(self, id: str, walls, group: str = "all"):
        super().__init__(id, group)
        self.walls = [tuple(w) for w in walls]
        for face, kind, _ in self.walls:
            if face not in FACES:
                raise unknown("wall/reflect face", face, FACES)
            if kind not in ("edge", "coord", "variable"):
                raise unknown("wall/reflect wall kind", kind, ("edge", "coord", "variable"))

    def setup(self, sim) -> None:
        for face, kind, value in self.walls:
            dim = "xyz".index(face[0])
            if sim.box.periodic[dim]:
                raise InputError(f"fix wall/reflect {self.id}: wall {face} on the periodic "
                                 f"{face[0]} axis (LAMMPS refuses it too)", token=face)
            if kind == "variable":
                v = sim.variables
                if v is None or value not in v:
                    raise InputError(f"fix wall/reflect {self.id}: variable '{value}' of wall "
                                     f"{face} is not defined", token=f"v_{value}")
                if v.style(value) != "equal":
                    raise InputError(f"fix wall/reflect {self.id}: variable '{value}' is "
                                     f"{v.style(value)}-style; a wall needs an equal-style "
                                     "variable", token=f"v_{value}")

    def positions(self, sim) -> list[float]:
        """Where each wall is in the step being made."""
        out = []
        for face, kind, value in self.walls:
            dim, upper = "xyz".index(face[0]), face.endswith("hi")
            if kind == "edge":
                out.append(float((sim.box.hi if upper else sim.box.lo)[dim]))
            elif kind == "coord":
                out.append(float(value))
            else:
                step, time = sim.step, sim.time
                sim.step, sim.time = step + 1, time + sim.dt
                try:
                    out.append(float(sim.variables.number(value)))
                finally:
                    sim.step, sim.time = step, time
        return out

    def pre_exchange(self, sim) -> None:
        s = sim.state
        bit = sim.group_bit(self.group)
        for (face, _, _), coord in zip(self.walls, self.positions(sim)):
            reflect(s.x, s.v, s.mask, bit, "xyz".index(face[0]), face.endswith("hi"), coord)
