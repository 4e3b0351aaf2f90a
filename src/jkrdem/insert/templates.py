"""``fix ID group particletemplate/sphere seed atom_type T density ... radius ...``.

A template describes one kind of sphere: atom type, density and radius distributions (pdf.py).
As in LIGGGHTS it owns its own random stream (seeded by its ``seed``), used whenever an insertion
fix draws particles of this template, and it has no effect on the time step. Inserted
particles join the template's group too (LIGGGHTS assigns the groups of the insertion fix, the
distribution and the template).
"""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError
from ..integrate.fixes import Fix
from .pdf import Pdf


def new_rng(seed: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(int(seed)))


def rng_state(rng: np.random.Generator) -> dict:
    return rng.bit_generator.state


def set_rng_state(rng: np.random.Generator, state: dict) -> None:
    rng.bit_generator.state = state


class ParticleTemplateSphere(Fix):
    """Spheres of one atom type with radius and density drawn from ``radius`` and ``density``.

    ``volume_limit`` (LIGGGHTS: the smallest expected particle volume allowed, default 1e-12
    there) is checked only when given: a unit-system-blind 1e-12 would refuse the micron
    powders jkrdem is made for (r = 10 µm has V = 4e-15 m³).
    """

    def __init__(self, id: str, seed: int, radius: Pdf, density: Pdf, atom_type: int = 1,
                 group: str = "all", volume_limit: float | None = None):
        super().__init__(id, group)
        if int(atom_type) < 1:
            raise InputError(f"atom_type must be >= 1, got {atom_type}", token=str(atom_type))
        if radius.mass_based and radius.style != "uniform":
            raise InputError("only uniform radii can be mass based", token="mass")
        if density.mass_based:
            raise InputError("a density distribution cannot be mass based", token="mass")
        self.seed = int(seed)
        self.radius = radius
        self.density = density
        self.atom_type = int(atom_type)
        self.volume_limit = None if volume_limit is None else float(volume_limit)
        self._rng = new_rng(self.seed)

    # -- expectations (before coarse graining; radii scale by ℓ, volumes by ℓ³) ----------
    @property
    def volume_expect(self) -> float:
        return 4.0 / 3.0 * math.pi * self.radius.moment(3)

    @property
    def mass_expect(self) -> float:
        return self.density.mean * self.volume_expect

    @property
    def max_radius(self) -> float:
        return self.radius.hi

    def setup(self, sim) -> None:
        if self.atom_type > sim.ntypes:
            raise InputError(f"particle template {self.id}: atom_type {self.atom_type} is not "
                             f"one of the box's types 1..{sim.ntypes}", token=str(self.atom_type))
        cg = sim.coarse_graining.factor
        if self.volume_limit is not None and self.volume_expect * cg ** 3 < self.volume_limit:
            raise InputError(f"particle template {self.id}: expected particle volume "
                             f"{self.volume_expect * cg ** 3:g} is below volume_limit "
                             f"{self.volume_limit:g}", token=str(self.volume_limit))
        if self.radius.style == "lognormal" and sim.box is not None:
            if self.radius.hi * cg > float(np.min(sim.box.length)):
                sim.warn(f"particle template {self.id}: lognormal radius takes mu and sigma of "
                         f"ln(r) (as LIGGGHTS), so the median radius is exp({self.radius.a:g}) = "
                         f"{math.exp(self.radius.a):g}, larger than the box; did you mean "
                         f"mu = ln(r) = {math.log(max(self.radius.a, 1e-300)):g}?")

    def draw(self, n: int, cg: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        """Radii (scaled by the coarse-graining factor ``cg``) and densities of ``n`` particles."""
        r = self.radius.sample(self._rng, n) * cg
        rho = self.density.sample(self._rng, n)
        return r, rho

    def state_dict(self) -> dict:
        return {"rng": rng_state(self._rng)}

    def load_state(self, state: dict) -> None:
        set_rng_state(self._rng, state["rng"])
