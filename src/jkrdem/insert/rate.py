"""Rate-driven insertion: ``nparticles N | mass M`` and ``particlerate R | massrate R``, shared by
``insert/stream`` and ``insert/rate/region`` (LIGGGHTS ``fix_insert_rate_region.cpp``).

As LIGGGHTS, a ``mass`` total becomes a particle count int(M / m̄) and a ``massrate`` a particle
rate R / m̄ (m̄: the distribution's expected particle mass, coarse graining included), both fixed
at the first run; each insertion step is due rate · insert_every · Δt particles. LIGGGHTS
rounds that at random every step; here the fractional part is carried to the next step, so
after k insertion steps exactly floor(k · rate · insert_every · Δt) particles were due (a
rounding-free, reproducible long-run total). Insertion stops once N are in; particles that
found no room are retried at later insertion steps until then (as LIGGGHTS).
"""
from __future__ import annotations

import math

from ..core.errors import InputError
from .base import InsertFix
from .pack import RegionPlacement

_EPS = 1e-9      # floor(k·per) must not lose a particle to round-off (per = 1.0 as 0.9999999)


class RateInsert(InsertFix):
    def __init__(self, id: str, seed: int, distribution: str, group: str = "all", *,
                 nparticles: float | None = None, mass: float | None = None,
                 particlerate: float | None = None, massrate: float | None = None, **kw):
        super().__init__(id, seed, distribution, group, **kw)
        if (nparticles is None) == (mass is None):
            raise InputError(f"{self.STYLE} needs exactly one of 'nparticles' and 'mass'"
                             f"{' (both given)' if nparticles is not None else ''}",
                             token="mass" if mass is not None else None,
                             allowed=["nparticles", "mass"], suggestion="")
        if (particlerate is None) == (massrate is None):
            raise InputError(f"{self.STYLE} needs exactly one of 'particlerate' and 'massrate'"
                             f"{' (both given)' if particlerate is not None else ''}",
                             token="massrate" if massrate is not None else None,
                             allowed=["particlerate", "massrate"], suggestion="")
        for name, value in (("nparticles", nparticles), ("mass", mass),
                            ("particlerate", particlerate), ("massrate", massrate)):
            if value is not None and not value > 0:
                raise InputError(f"{name} must be positive, got {value:g}", token=str(value))
        if self.insert_every == 0:
            raise InputError(f"{self.STYLE}: 'insert_every once' is not allowed with a rate (as "
                             "LIGGGHTS)", token="once")
        self.nparticles = nparticles
        self.mass = mass
        self.particlerate = particlerate
        self.massrate = massrate
        self._carry = 0.0
        self._ntotal: float | None = None       # math.inf for nparticles INF
        self._per: float | None = None

    def _prepare(self, sim) -> None:
        m = self._dist.mass_expect * sim.coarse_graining.volume_factor
        if self._ntotal is None:
            if self.nparticles is not None:
                self._ntotal = self.nparticles if math.isinf(self.nparticles) else int(self.nparticles)
            else:
                self._ntotal = math.inf if math.isinf(self.mass) else int(self.mass / m + 1e-14)
        if self._per is None:
            rate = self.particlerate if self.particlerate is not None else self.massrate / m
            self._per = rate * self._every * sim.dt
            if self._per <= 0:
                raise InputError(f"{self.id}: no particle is due per insertion step")

    def _count(self, sim) -> int:
        self._carry += self._per
        n = int(math.floor(self._carry + _EPS))
        self._carry -= n
        left = self._ntotal - self._ninserted
        return int(min(n, left))

    def _finished(self) -> bool:
        return self._ninserted >= self._ntotal

    def _target_text(self) -> str:
        return f" of {self._ntotal:g}" if self._ntotal is not None else ""

    def _describe(self, sim) -> str:
        m = self._dist.mass_expect * sim.coarse_graining.volume_factor
        rate = self._per / (self._every * sim.dt)
        total = "no limit" if math.isinf(self._ntotal) else f"{self._ntotal} particles"
        return (f"{self._per:.6g} particles every {self._every} steps from step {self._next} "
                f"(particle rate {rate:.6g}, mass rate {rate * m:.6g}), {total}; distribution "
                f"{self.distribution}: {self._dist.describe()}")

    def state_dict(self) -> dict:
        state = super().state_dict()
        state.update(carry=self._carry, ntotal=self._ntotal, per=self._per)
        return state

    def load_state(self, state: dict) -> None:
        super().load_state(state)
        self._carry = float(state["carry"])
        self._ntotal = None if state["ntotal"] is None else float(state["ntotal"])
        if self._ntotal is not None and not math.isinf(self._ntotal):
            self._ntotal = int(self._ntotal)
        self._per = None if state["per"] is None else float(state["per"])


class InsertRateRegion(RegionPlacement, RateInsert):
    """``fix ID group insert/rate/region seed S distributiontemplate D nparticles N | mass M
    particlerate R | massrate R insert_every n region R [all_in] [overlapcheck] ...``: like
    insert/stream, but the particles appear uniformly in a region (``insert_every`` required,
    not ``once``, as LIGGGHTS)."""

    STYLE = "insert/rate/region"

    def __init__(self, id: str, seed: int, distribution: str, region: str, group: str = "all",
                 *, ntry_mc: int = 100000, **kw):
        super().__init__(id, seed, distribution, group, **kw)
        if self.insert_every is None:
            raise InputError("insert/rate/region needs 'insert_every n' (as LIGGGHTS)",
                             token="insert/rate/region")
        if int(ntry_mc) < 1000:
            raise InputError(f"ntry_mc must be >= 1000 (as LIGGGHTS), got {ntry_mc}",
                             token=str(ntry_mc))
        self.region = region
        self.ntry_mc = int(ntry_mc)

    def setup(self, sim) -> None:
        self._bind_region(sim, self.ntry_mc)
        super().setup(sim)

    def _describe(self, sim) -> str:
        return f"into region {self.region}: {super()._describe(sim)}"
