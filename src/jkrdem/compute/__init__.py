"""Computes: ``compute ID group style args...`` → an object in ``sim.computes[ID]``.

Styles: ``ke``, ``erotate/sphere`` (global scalars), ``com`` (global vector), ``reduce``
(global scalar/vector), ``property/atom``, ``ke/atom``, ``contact/atom``, ``contact/atom/gran``
(per-atom), ``pair/gran/local`` (one row per contact). Use
:func:`create_compute` (the script layer's ``compute`` command does) or build the classes and
call :func:`add_compute`.
"""
from __future__ import annotations

from ..core.errors import InputError, unknown
from .base import Compute, Reference, parse_reference
from .com import CenterOfMass
from .contact_atom import ContactAtom, ContactAtomGran
from .energy import KineticEnergy, RotationalEnergy
from .ke_atom import KineticEnergyAtom
from .pair_local import PairGranLocal, contact_table
from .property_atom import PropertyAtom
from .reduce import Reduce


def _no_args(cls):
    def make(cid, group, args):
        if args:
            raise InputError(f"compute {cls.style} takes no arguments, got: {' '.join(args)}",
                             token=args[0])
        return cls(cid, group)
    return make


def _reduce(cid, group, args):
    if not args:
        raise InputError("usage: compute ID group reduce sum|min|max|ave input1 input2 ...")
    if "replace" in args:
        raise InputError("compute reduce keyword 'replace' is not available in jkrdem",
                         token="replace")
    return Reduce(cid, group, args[0], args[1:])


COMPUTE_STYLES = {
    "ke": _no_args(KineticEnergy),
    "erotate/sphere": _no_args(RotationalEnergy),
    "reduce": _reduce,
    "property/atom": lambda cid, group, args: PropertyAtom(cid, group, args),
    "pair/gran/local": lambda cid, group, args: PairGranLocal(cid, group, args),
    "com": _no_args(CenterOfMass),
    "ke/atom": _no_args(KineticEnergyAtom),
    "contact/atom": lambda cid, group, args: ContactAtom(cid, group, args),
    "contact/atom/gran": lambda cid, group, args: ContactAtomGran(cid, group, args),
}


def create_compute(sim, cid: str, group: str, style: str, args: list[str]) -> Compute:
    """Build a compute from its command words and store it in ``sim.computes``."""
    if style not in COMPUTE_STYLES:
        raise unknown("compute style", style, COMPUTE_STYLES)
    compute = COMPUTE_STYLES[style](cid, group, list(args))
    return add_compute(sim, compute)


def add_compute(sim, compute: Compute) -> Compute:
    """Store ``compute`` under its ID. As LAMMPS, an ID can only be reused after uncompute."""
    if compute.id in sim.computes:
        raise InputError(f"compute ID '{compute.id}' is in use already (uncompute it first)",
                         token=compute.id)
    compute.check(sim)
    sim.computes[compute.id] = compute
    return compute


def remove_compute(sim, cid: str) -> None:
    if cid not in sim.computes:
        raise unknown("compute ID", cid, sim.computes)
    del sim.computes[cid]


__all__ = ["Compute", "Reference", "parse_reference", "KineticEnergy", "RotationalEnergy",
           "Reduce", "PropertyAtom", "PairGranLocal", "contact_table", "CenterOfMass",
           "KineticEnergyAtom", "ContactAtom", "ContactAtomGran", "COMPUTE_STYLES",
           "create_compute", "add_compute", "remove_compute"]
