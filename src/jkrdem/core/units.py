"""Unit systems. jkrdem computes in whatever consistent system the user picks; the unit
system only decides the checks that depend on magnitudes (the seed's Young's-modulus limit)."""
from __future__ import annotations

from dataclasses import dataclass

from .errors import unknown


@dataclass(frozen=True)
class UnitSystem:
    name: str
    min_youngs_modulus: float   # seed restriction: E must be at least this (pressure units)
    pressure: str
    length: str


UNIT_SYSTEMS = {
    "si": UnitSystem("si", 5e6, "Pa", "m"),
    "cgs": UnitSystem("cgs", 5e5, "Ba", "cm"),
}


def get_units(name: str) -> UnitSystem:
    try:
        return UNIT_SYSTEMS[name]
    except KeyError:
        raise unknown("unit system", name, UNIT_SYSTEMS) from None
