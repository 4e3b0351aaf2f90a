"""Operations that act on particles every step (LIGGGHTS "fixes"): the integrator and body
forces. Each has an ID, a group and hooks the step loop calls in order:
``initial_integrate`` → ``pre_exchange`` (insertion: add particles before the neighbour check)
→ (neighbours, contact forces) → ``post_force`` → ``final_integrate`` → ``end_of_step``.
A fix with state that must survive a restart (moved mesh, random streams, insertion counters)
returns it from ``state_dict`` and takes it back in ``load_state``.

Two declarations let the step plan (``plan.py``) fuse passes: ``moves_particles`` (a fix that
overrides ``initial_integrate`` is taken to move particles unless it says False) and
``adds_force_only`` (a ``post_force`` that only adds forces, never reads or overwrites them).
A fix that relies on every particle staying within skin/2 of where it was at the last
neighbour-list build (a candidate list of its own, built with the particle list) sets
``needs_absolute_displacement``: the list then rebuilds on the largest displacement alone."""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError
from . import kernels


_UNBOUNDED = (np.full(3, -np.inf), np.full(3, np.inf))


class Fix:
    """Base class. ``group`` is the name of a particle group ('all' by default).
    ``acts_last``: its hooks run after those of every other fix, whatever the order the fixes
    were defined in (a fix that overwrites what the others computed: ``fix freeze``)."""

    acts_last = False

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

    def setup_end(self, sim) -> None:
        """Called at the start of every run after the set-up forces (LAMMPS ``setup`` of a
        fix: what it samples there sees the forces of the current positions)."""

    def particles_renumbered(self, sim, old_ids: np.ndarray) -> None:
        """The ids were renumbered (``delete_atoms ... compress yes``): old id ``old_ids[k]``
        is now ``k + 1``. A fix that keeps particles by id maps them here."""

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

    # over MPI ranks: how this fix's global vector combines the ranks' values ("sum" for sums
    # over its particles, "max"; None: it is not made from particles), and whether its
    # end_of_step reads global values (computes, variables: ave/time, print)
    reduction: str | None = None
    reads_global_state = False

    def summed_arrays(self) -> list:
        """Arrays this fix sums over this rank's particles (a mesh's per-triangle forces):
        summed over the ranks while outputs read them (MPI)."""
        return []

    def needs_all_particles(self, sim) -> bool:
        """Whether this step's ``pre_exchange`` must see every particle, not only this MPI
        rank's (insertion: the same seed places the same particles on any rank count)."""
        return False

    def idle_in(self, hook: str, sim) -> bool:
        """True when this fix's ``hook`` does nothing in the steps of this run (another fix
        or the step plan does its work): the step loop then leaves it out. Asked when the
        step loop lists the hooks, after ``setup``."""
        return False

    def next_due(self, hook: str, sim) -> int | None:
        """The smallest value of ``sim.step``, as the step loop calls ``hook``, at which this
        fix's ``hook`` may do anything; None: it may at every step. A fix on a schedule (an
        insertion every N steps) says so, and the step loop calls it only when due. The loop
        asks again after every call and after ``setup``, ``reset_timestep``, ``add_fix``."""
        return None

    def reset_timestep(self, sim, old: int, new: int) -> None:
        """``reset_timestep``: the step counter jumps from ``old`` to ``new``; a fix with a
        schedule in step numbers shifts it by the difference (as LIGGGHTS's insertion fixes)."""

    def state_dict(self) -> dict:
        """State beyond the parameters, for restarts: {name: numpy array | JSON-able value}."""
        return {}

    def load_state(self, state: dict) -> None:
        """Take back what ``state_dict`` returned (the fix was declared again after a restart)."""


class NVESphere(Fix):
    """Velocity Verlet of positions, velocities and angular velocities (``fix nve/sphere``).
    The step plan (``plan.py``) may fold the neighbour displacement test into the drift, and
    gravity and the state check into the kick."""

    moves_particles = True

    def __init__(self, id: str, group: str = "all"):
        super().__init__(id, group)
        self._stats = np.zeros(7)     # the drift's |u|²max and box of u (Domain.needs_rebuild)

    def initial_integrate(self, sim) -> None:
        kernel, args = self._drift_call(sim)
        if kernel is kernels.initial_integrate_check:
            domain = sim.domain
            if domain is not None and domain.reverse_pending:
                moved, bad = self._drift_around_border(sim, args, domain)
            else:
                moved, bad = kernel(*args)
            sim.kick_pending = False
            sim.moved_hint = moved if self._fresh else None
            sim.moved_stats = self._stats if self._fresh else None
            sim.bad_hint = bad
        else:
            kernel(*args)

    def _drift_around_border(self, sim, args: tuple, domain) -> tuple[bool, int]:
        """Over MPI, with the other ranks' forces on this rank's border rows (the last ones,
        from ``domain.border_start``) still on their way (``Domain.reverse``): the other rows
        drift first, then the forces are added and the border rows drift. The same operations
        on every row as one pass (the reductions are max and min, exact in any order), so the
        numbers are those of waiting first."""
        first, head = domain.border_start, args[:-3]
        _, bad = kernels.initial_integrate_check(*head, 0, first, False)
        domain.finish_reverse()
        moved, border_bad = kernels.initial_integrate_check(*head, first, sim.state.n, True)
        return moved, bad | border_bad

    def final_integrate(self, sim) -> None:
        kernel, args = self._kick_call(sim)
        kernel(*args)

    def warm_up(self, sim) -> None:
        """Load (or compile) this run's drift and kick kernels during the set-up, so that the
        first step runs at the speed of the others (each cached kernel takes ~10 ms to load)."""
        for kernel, args in (self._drift_call(sim), self._kick_call(sim)):
            kernels.warm(kernel, args)

    def _drift_call(self, sim) -> tuple:
        s = sim.state
        bit = sim.group_bit(self.group)
        if sim.step_plan.integrator is not self:
            return kernels.initial_integrate, (s.x, s.v, s.omega, s.f, s.torque, s.mass,
                                               s.radius, s.mask, bit, sim.dt)
        nl = sim.neighbor
        x_ref = nl.x_ref
        if sim.domain is not None:
            x_ref = (self._owned_reference(x_ref, s.n) if sim.domain.rows_as_built(s)
                     else x_ref[:0])
        fresh = self._fresh = sim.step_plan.drift_check and x_ref.shape == s.x.shape
        if fresh:
            ref_lo, ref_hi = self._reference_box(x_ref)
        else:       # displacements not tracked: every particle is checked
            ref_lo, ref_hi = _UNBOUNDED
        plan = sim.step_plan
        return kernels.initial_integrate_check, (
            s.x, s.v, s.omega, s.f, s.torque, s.mass, s.radius, s.mask, bit, sim.dt,
            x_ref if fresh else s.x, nl.skin * nl.skin if fresh else np.inf,
            nl.relative, *plan.bounds, ref_lo, ref_hi, sim.kick_pending, plan.gravity,
            plan.gravity_bit, self._stats, 0, s.n, False)

    def _kick_call(self, sim) -> tuple:
        s = sim.state
        plan = sim.step_plan
        bit = sim.group_bit(self.group)
        if plan.integrator is self and plan.gravity_bit:
            return kernels.final_integrate_gravity, (s.v, s.omega, s.f, s.torque, s.mass,
                                                     s.radius, s.mask, bit, sim.dt,
                                                     plan.gravity, plan.gravity_bit)
        return kernels.final_integrate, (s.v, s.omega, s.f, s.torque, s.mass, s.radius, s.mask,
                                         bit, sim.dt)

    def _owned_reference(self, x_ref: np.ndarray, n: int) -> np.ndarray:
        """Over MPI the list's reference places are the owned rows followed by the ghosts: the
        owned rows (one view per build, so ``_reference_box`` is made once per build too)."""
        cached = getattr(self, "_owned_ref", None)
        if cached is None or cached[0] is not x_ref or cached[1].shape[0] != n:
            self._owned_ref = cached = (x_ref, x_ref[:n] if x_ref.shape[0] >= n else x_ref)
        return cached[1]

    def _reference_box(self, x_ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The box of the places at the last list build, padded outwards by far more than the
        round-off of x_ref + u (``initial_integrate_check``); made once per build."""
        if getattr(self, "_ref", None) is not x_ref:
            if x_ref.shape[0]:
                lo, hi = kernels.column_bounds(x_ref)
                pad = 1e-12 * np.maximum(np.abs(lo), np.abs(hi)) + 1e-300
                self._ref_box = (lo - pad, hi + pad)
            else:
                self._ref_box = _UNBOUNDED
            self._ref = x_ref
        return self._ref_box


class Gravity(Fix):
    """Body force m·g·direction (``fix ID group gravity g vector x y z``); applied by the
    integrator's kick when the step plan fuses it."""

    adds_force_only = True

    def __init__(self, id: str, magnitude: float, direction=(0.0, 0.0, -1.0), group: str = "all"):
        super().__init__(id, group)
        d = np.asarray(direction, dtype=np.float64)
        norm = np.linalg.norm(d)
        if d.shape != (3,) or norm == 0.0:
            raise InputError(f"gravity direction must be a nonzero 3-vector, got {direction}")
        self.acceleration = float(magnitude) * d / norm

    def idle_in(self, hook: str, sim) -> bool:
        return hook == "post_force" and self.id in sim.step_plan.fused_gravity

    def post_force(self, sim, update: bool) -> None:
        if update and self.id in sim.step_plan.fused_gravity:
            return      # the kick adds it (a run's set-up forces, update False, include it here)
        s = sim.state
        kernels.add_gravity(s.f, s.mass, s.mask, sim.group_bit(self.group), self.acceleration)


class MoveLinear(Fix):
    """Prescribed motion at constant velocity (``fix ID group move linear vx vy vz``): the
    group's positions advance by v·Δt whatever the forces, its velocity is held at v and its
    spin at zero, as LAMMPS ``fix move`` does. ``NULL`` components (None) follow the forces
    through any integrator of the group instead."""

    moves_particles = True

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
