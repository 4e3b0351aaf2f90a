"""Which per-step passes can be fused into the integrator's two passes over the particles.

A dilute or small system spends its step in kernel launches and memory passes that each do a
little work: drift, displacement test, gravity, kick, state check. When it is safe, the step
does them in two passes: drift + displacement test (``initial_integrate_check``) and
gravity + kick + state check (``final_integrate_check``). Decided once per run, from what the
fixes declare:

- the displacement test rides on the drift when the integrator is the only fix that moves
  particles (a fix overriding ``initial_integrate`` moves them unless it sets
  ``moves_particles = False``);
- gravity rides on the kick when every gravity fix acts on the same group and every other
  ``post_force`` only adds forces (``adds_force_only = True``): then the order in which forces
  are summed is all that changes;
- the blow-up check (non-finite values, particles outside a fixed box) rides on the drift
  whenever there is one ``nve/sphere``: it sees the mid-step state, and a value that turns bad
  in the kick is caught by the next drift (and by the check at the end of the run);
- the kick itself rides on the next step's drift (``defer_kick``) when no other fix has an
  ``initial_integrate`` or ``final_integrate``: the step loop defers it whenever nothing looks
  at the particles in between (no ``end_of_step`` fix due, no output due, not the run's last
  step), so a step makes one pass over the particles' arrays instead of two.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .fixes import Fix, Gravity, NVESphere


def moves_particles(fix: Fix) -> bool:
    declared = getattr(fix, "moves_particles", None)
    if declared is not None:
        return bool(declared)
    return type(fix).initial_integrate is not Fix.initial_integrate


def adds_force_only(fix: Fix) -> bool:
    return type(fix).post_force is Fix.post_force or bool(getattr(fix, "adds_force_only", False))


@dataclass
class StepPlan:
    integrator: NVESphere | None = None
    drift_check: bool = False                # displacement test done by the drift
    gravity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    gravity_bit: int = 0                     # group of the fused gravity (0: none fused)
    fused_gravity: tuple[str, ...] = ()      # IDs of the gravity fixes the kick applies
    bounds: tuple = (np.full(3, -np.inf), np.full(3, np.inf))   # fixed box (±inf where open)
    defer_kick: bool = False                 # the kick may wait for the next drift


def warn_double_integration(sim) -> None:
    """LAMMPS' warning "One or more atoms are time integrated more than once": two fixes that
    integrate the same particles move them twice per step (and apply their forces twice).
    Velocity Verlet fixes only: ``fix move`` with NULL components hands those to the
    integrator on purpose."""
    movers = [f for f in sim.fixes.values() if isinstance(f, NVESphere)]
    mask = sim.state.mask
    for k, a in enumerate(movers):
        for b in movers[k + 1:]:
            both = int(np.count_nonzero(((mask & sim.group_bit(a.group)) != 0)
                                        & ((mask & sim.group_bit(b.group)) != 0)))
            if both:
                sim.warn(f"fixes {a.id} and {b.id} both integrate {both} particles: they move "
                         "twice per step (LAMMPS: atoms time integrated more than once)")


def plan_step(sim) -> StepPlan:
    fixes = list(sim.fixes.values())
    warn_double_integration(sim)
    nve = [f for f in fixes if isinstance(f, NVESphere)]
    if len(nve) != 1:
        return StepPlan()
    plan = StepPlan(integrator=nve[0])
    box = sim.box
    plan.bounds = (np.where(box.fixed, box.lo, -np.inf), np.where(box.fixed, box.hi, np.inf))
    plan.drift_check = not any(moves_particles(f) for f in fixes if f is not nve[0])
    plan.defer_kick = not any(
        type(f).initial_integrate is not Fix.initial_integrate
        or type(f).final_integrate is not Fix.final_integrate for f in fixes if f is not nve[0])
    gravity = [f for f in fixes if isinstance(f, Gravity)]
    if (gravity and len({f.group for f in gravity}) == 1
            and all(adds_force_only(f) for f in fixes)):
        plan.gravity = np.sum([f.acceleration for f in gravity], axis=0)
        plan.gravity_bit = sim.group_bit(gravity[0].group)
        plan.fused_gravity = tuple(f.id for f in gravity)
    return plan
