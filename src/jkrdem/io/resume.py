"""Whether a run may go on from the forces and neighbour list already computed.

``run N; run N`` equals ``run 2N`` bit for bit, and so does a restart in between, only if the
second run starts from the stored forces instead of recomputing them (LAMMPS recomputes, which
changes the last digits). That is safe when nothing the forces depend on changed since they were
computed: a :class:`ResumePoint` is taken at the end of each run and when a restart is read, and
the next set-up compares it with the simulation as it is then.
"""
from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np


def _plain(value):
    """JSON fallback for fingerprints: arrays as lists, anything else by its repr."""
    return value.tolist() if isinstance(value, np.ndarray) else repr(value)


def fingerprint_of(sim) -> str:
    """Everything the forces depend on besides the particle arrays, as a canonical string.
    Restart files store it, so its layout is part of the file format."""
    mat = {k: v.tolist() for k, v in sorted(sim.materials._values.items())}
    return json.dumps([
        sim.units.name, sim.box.lo.tolist(), sim.box.hi.tolist(), list(sim.box.boundary),
        sim.ntypes, sim.pair.model.describe() if sim.pair else None, mat,
        sim.materials.soft_particles, [f.fingerprint() for f in sim.fixes.values()],
        sim.neighbor.skin, sim.dt, sim.coarse_graining.factor], default=_plain)


def _particles(sim) -> tuple:
    s = sim.state
    return (s.layout_version, s.x.copy(), s.v.copy(), s.omega.copy(), s.radius.copy(),
            s.mass.copy(), s.type.copy())


@dataclass(frozen=True, eq=False)
class ResumePoint:
    """What the current forces were computed for: the fingerprint and the particle arrays."""

    fingerprint: str
    particles: tuple

    @classmethod
    def now(cls, sim, fingerprint: str | None = None) -> ResumePoint:
        """The simulation as it is; ``fingerprint``: the one a restart file stored, instead of
        this simulation's own."""
        return cls(fingerprint_of(sim) if fingerprint is None else fingerprint, _particles(sim))

    def particles_unchanged(self, sim) -> bool:
        """No ``set``, ``create_atoms`` or insertion since: the same rows, bit for bit."""
        now = _particles(sim)
        if self.particles[0] != now[0]:
            return False
        return all(np.array_equal(a, b) for a, b in zip(self.particles[1:], now[1:]))

    def holds(self, sim) -> bool:
        """The forces are still those of ``sim``: settings and particles unchanged."""
        return self.fingerprint == fingerprint_of(sim) and self.particles_unchanged(sim)
