"""Operations that act on particles every step (LIGGGHTS "fixes"): the integrator and body
forces. Each has an ID, a group and hooks the step loop calls in order:
``initial_integrate`` → ``pre_exchange`` (insertion: add particles before the neighbour check)
→ (neighbours, contact forces) → ``post_force`` → ``final_integrate`` → ``end_of_step``.
A fix with state that must survive a restart (moved mesh, random streams, insertion counters)
returns it from ``state_dict`` and takes it back in ``load_state``."""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError
from . import kernels


class Fix:
    """Base class. ``group`` is the name of a particle group ('all' by default)."""

    def __init__(self, id: str, group: str = "all"):
        self.id = id
        self.group = group

    def fingerprint(self) -> list:
        """The fix's parameters as plain values (what a restart compares), private state and
        kernels left out."""
        params = []
        for key, value in sorted(vars(self).items()):
            if key.startswith("_"):
                continue
            if isinstance(value, np.ndarray):
                value = value.tolist()
            params.append([key, value if isinstance(value, (int, float, str, bool, list, tuple))
                           else repr(value)])
        return [type(self).__name__, params]

    def setup(self, sim) -> None:
        """Called at the start of every run (after the neighbour list is built)."""

    def remove(self, sim) -> None:
        """Called by ``unfix`` (and when a fix is replaced): drop per-atom fields and the like."""

    def initial_integrate(self, sim) -> None:
        pass

    def pre_exchange(self, sim) -> None:
        pass

    def post_force(self, sim, update: bool) -> None:
        pass

    def final_integrate(self, sim) -> None:
        pass

    def end_of_step(self, sim) -> None:
        pass

    def end_of_run(self, sim) -> None:
        """After the last step of a run (summaries)."""

    def reset_timestep(self, sim, old: int, new: int) -> None:
        """``reset_timestep``: the step counter jumps from ``old`` to ``new``; a fix with a
        schedule in step numbers shifts it by the difference (as LIGGGHTS's insertion fixes)."""

    def state_dict(self) -> dict:
        """State beyond the parameters, for restarts: {name: numpy array | JSON-able value}."""
        return {}

    def load_state(self, state: dict) -> None:
        """Take back what ``state_dict`` returned (the fix was declared again after a restart)."""


class NVESphere(Fix):
    """Velocity Verlet of positions, velocities and angular velocities (``fix nve/sphere``)."""

    def initial_integrate(self, sim) -> None:
        s = sim.state
        kernels.initial_integrate(s.x, s.v, s.omega, s.f, s.torque, s.mass, s.radius, s.mask,
                                  sim.group_bit(self.group), sim.dt)

    def final_integrate(self, sim) -> None:
        s = sim.state
        kernels.final_integrate(s.v, s.omega, s.f, s.torque, s.mass, s.radius, s.mask,
                                sim.group_bit(self.group), sim.dt)


class Gravity(Fix):
    """Body force m·g·direction (``fix ID group gravity g vector x y z``)."""

    def __init__(self, id: str, magnitude: float, direction=(0.0, 0.0, -1.0), group: str = "all"):
        super().__init__(id, group)
        d = np.asarray(direction, dtype=np.float64)
        norm = np.linalg.norm(d)
        if d.shape != (3,) or norm == 0.0:
            raise InputError(f"gravity direction must be a nonzero 3-vector, got {direction}")
        self.acceleration = float(magnitude) * d / norm

    def post_force(self, sim, update: bool) -> None:
        s = sim.state
        kernels.add_gravity(s.f, s.mass, s.mask, sim.group_bit(self.group), self.acceleration)


class MoveLinear(Fix):
    """Prescribed motion at constant velocity (``fix ID group move linear vx vy vz``): the
    group's positions advance by v·Δt whatever the forces, its velocity is held at v and its
    spin at zero, as LAMMPS ``fix move`` does. ``NULL`` components (None) follow the forces
    through any integrator of the group instead."""

    def __init__(self, id: str, velocity, group: str = "all"):
        super().__init__(id, group)
        self.velocity = tuple(None if c is None else float(c) for c in velocity)

    def initial_integrate(self, sim) -> None:
        s = sim.state
        rows = sim.group_rows(self.group)
        for d, c in enumerate(self.velocity):
            if c is not None:
                s.v[rows, d] = c
                s.x[rows, d] += c * sim.dt
        s.omega[rows] = 0.0

    def final_integrate(self, sim) -> None:
        s = sim.state
        rows = sim.group_rows(self.group)
        for d, c in enumerate(self.velocity):
            if c is not None:
                s.v[rows, d] = c
        s.omega[rows] = 0.0
