"""``fix ID group insert/pack seed S distributiontemplate D region R
particles_in_region N | volumefraction_region φ | mass_in_region M [insert_every n|once] ...``
(LIGGGHTS ``fix_insert_pack.cpp``).

Each insertion step counts what the region already holds — every particle, not only the fix
group; its centre in the region, or with ``all_in yes`` the whole sphere — and inserts the
difference to the target: N − n_in for ``particles_in_region``; for ``volumefraction_region``
and ``mass_in_region`` the missing volume (mass) divided by the distribution's expected particle
volume (mass), rounded at random (LIGGGHTS: ``int(x + uniform())``) so the expectation is exact.
The region volume is exact for block, sphere and cylinder; where the region reaches beyond a
periodic face of the box, the part inside the box is measured by Monte Carlo with ``ntry_mc``
points (its own stream, seed + 12 as LIGGGHTS) and candidates outside the box are rejected.
A region beyond a fixed face is an error (as LIGGGHTS). ``insert_every`` defaults to ``once``
(LIGGGHTS requires it to be given).
"""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from .base import InsertFix
from .geometry import check_region, clipped_volume, inside, outside_box, sample_region
from .templates import new_rng

PACK_TARGETS = ("particles_in_region", "volumefraction_region", "mass_in_region")


class RegionPlacement:
    """Mixin: candidates uniformly in a region (shrunk by r with all_in), inside the box."""

    region: str

    def _bind_region(self, sim, ntry_mc: int):
        if self.region not in sim.regions:
            raise unknown("region ID", self.region, sim.regions)
        reg = sim.regions[self.region]
        check_region(reg, self.region)
        lo, hi = reg.bounds()
        beyond = sim.box.fixed & ((lo < sim.box.lo) | (hi > sim.box.hi))
        if beyond.any():
            ax = "xyz"[int(np.flatnonzero(beyond)[0])]
            raise InputError(f"{self.id}: insertion region '{self.region}' extends outside the box "
                             f"along {ax}, a fixed boundary (as LIGGGHTS: use a smaller region or "
                             "a non-fixed boundary)", token=self.region)
        self._reg = reg
        self._volume = clipped_volume(reg, sim.box, new_rng(self.seed + 12), ntry_mc)
        if self._volume <= 0:
            raise InputError(f"{self.id}: insertion region '{self.region}' lies outside the box",
                             token=self.region)

    def _sample(self, sim, r: np.ndarray) -> np.ndarray:
        x = sample_region(self._reg, self._rng, r if self.all_in else np.zeros_like(r))
        x[outside_box(x, sim.box)] = np.nan
        return x

    def _volume_bounds(self, sim):
        return self._reg.bounds()


class InsertPack(RegionPlacement, InsertFix):
    STYLE = "insert/pack"

    def __init__(self, id: str, seed: int, distribution: str, region: str, group: str = "all", *,
                 particles_in_region: int | None = None,
                 volumefraction_region: float | None = None,
                 mass_in_region: float | None = None, ntry_mc: int = 100000, **kw):
        super().__init__(id, seed, distribution, group, **kw)
        given = {k: v for k, v in zip(PACK_TARGETS, (particles_in_region, volumefraction_region,
                                                     mass_in_region)) if v is not None}
        if len(given) != 1:
            raise InputError(f"insert/pack needs exactly one target, got "
                             f"{', '.join(given) or 'none'}", token=next(iter(given), None),
                             allowed=PACK_TARGETS, suggestion="")
        (key, value), = given.items()
        if key == "particles_in_region" and int(value) <= 0:
            raise InputError(f"particles_in_region must be > 0, got {value}", token=str(value))
        if key == "volumefraction_region" and not 0 < value <= 1:
            raise InputError(f"volumefraction_region must be in (0, 1], got {value}",
                             token=str(value))
        if key == "mass_in_region" and not value > 0:
            raise InputError(f"mass_in_region must be > 0, got {value}", token=str(value))
        if int(ntry_mc) < 1000:
            raise InputError(f"ntry_mc must be >= 1000 (as LIGGGHTS), got {ntry_mc}",
                             token=str(ntry_mc))
        self.region = region
        self.target = key
        self.target_value = float(value) if key != "particles_in_region" else int(value)
        self.ntry_mc = int(ntry_mc)

    def setup(self, sim) -> None:
        self._bind_region(sim, self.ntry_mc)
        super().setup(sim)

    def _count(self, sim) -> int:
        s = sim.state
        held = inside(self._reg, s.x, s.radius if self.all_in else None)
        cg3 = sim.coarse_graining.volume_factor
        if self.target == "particles_in_region":
            return self.target_value - int(held.sum())
        if self.target == "volumefraction_region":
            have = float((4.0 / 3.0 * np.pi * s.radius[held] ** 3).sum())
            missing = self.target_value * self._volume - have
            per = self._dist.volume_expect * cg3
        else:
            missing = self.target_value - float(s.mass[held].sum())
            per = self._dist.mass_expect * cg3
        return int(missing / per + self._rng.random())

    def _target_text(self) -> str:
        return f"; target {self.target} {self.target_value:g}"

    def _describe(self, sim) -> str:
        every = "once" if self._every == 0 else f"every {self._every} steps"
        return (f"{self.target} {self.target_value:g} in region {self.region} (volume "
                f"{self._volume:.6g}), {every} from step {self._next}; distribution "
                f"{self.distribution}: {self._dist.describe()}")
