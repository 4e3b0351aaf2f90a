"""The ``coarsegraining ℓ`` setting (docs/spec.md §8) as one validated value.

It is held by :class:`~jkrdem.core.materials.Materials` because the coefficient-table fills, which
see only the materials, scale the JKR work of adhesion by it; the insertion commands, the
neighbour skin and the mass-flow report read the same object through ``Simulation``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InputError, unknown

MODEL_CHECKS = ("error", "warn", "off")
ADHESION_POWERS = {"linear": 1, "quadratic": 2}
_COMMAND = "coarsegraining"


@dataclass(frozen=True)
class CoarseGraining:
    """ℓ, what to do with models that have no known scaling, and how adhesion scales."""

    factor: float = 1.0
    model_check: str = "error"
    adhesion_scaling: str = "linear"

    def __post_init__(self) -> None:
        try:
            factor = float(self.factor)
        except (TypeError, ValueError):
            raise InputError(f"coarsegraining needs a number, got '{self.factor}'",
                             token=str(self.factor), command=_COMMAND) from None
        if not math.isfinite(factor) or factor <= 0.0:
            raise InputError(f"coarsegraining factor must be a finite number > 0, got {factor:g}",
                             token=f"{factor:g}", command=_COMMAND)
        if self.model_check not in MODEL_CHECKS:
            raise unknown("model_check value", self.model_check, MODEL_CHECKS, command=_COMMAND)
        if self.adhesion_scaling not in ADHESION_POWERS:
            raise unknown("adhesion_scaling value", self.adhesion_scaling, ADHESION_POWERS,
                          command=_COMMAND)
        object.__setattr__(self, "factor", factor)

    @property
    def active(self) -> bool:
        """ℓ ≠ 1: only then is anything scaled or any model checked."""
        return self.factor != 1.0

    @property
    def adhesion_power(self) -> int:
        return ADHESION_POWERS[self.adhesion_scaling]

    @property
    def adhesion_factor(self) -> float:
        """What the JKR work of adhesion is multiplied by: ℓ, or ℓ² to keep the Bond number."""
        return self.factor ** self.adhesion_power

    @property
    def volume_factor(self) -> float:
        """ℓ³: an inserted particle's volume and mass grow with the cube of its radius."""
        return self.factor ** 3

    def log_lines(self, skin_before: float, skin_after: float) -> list[str]:
        """The log states each scaling, so a run's output says what ℓ changed."""
        l = self.factor
        tag = f"coarsegraining {l:g}:"
        lines = [f"{tag} radii of inserted particles x {l:g}",
                 f"{tag} neighbour skin {skin_before:g} -> {skin_after:g} (x {l:g} "
                 "of the skin given; a later 'neighbor' command is scaled too)"]
        if self.adhesion_scaling == "linear":
            lines.append(f"{tag} JKR work of adhesion w x {l:g}, so the pull-off force F_c = "
                         f"1.5 pi w R* grows as l^2 = {l * l:g} (Thakur, Ooi & Ahmadian 2016); "
                         "'adhesion_scaling quadratic' keeps the Bond number instead (w x l^2)")
        else:
            lines.append(f"{tag} JKR work of adhesion w x l^2 = {l * l:g}, so F_c grows as l^3 "
                         "like the particle weight (the Bond number F_c/mg is kept)")
        lines.append(f"{tag} hertz and hooke contacts unchanged; rolling friction, cohesion "
                     f"bond and sjkr have no known scaling (model_check {self.model_check})")
        return lines
