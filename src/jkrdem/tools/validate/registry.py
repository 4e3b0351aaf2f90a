"""The validation cases, in report order. Each entry: the function (quick) -> CaseResult, the
expected seconds in --quick and in the full report with a warm cache (the ETA's weights), the
family (cases that share compiled kernels or cached runs: one worker runs a whole family, in
this order) and how many model kernels the case compiles first in its family (about 5 s
each from a cold cache; the worker plan balances on it). The test suite (tests/validate) runs
exactly these, so the report and the tests share one source of truth."""
from __future__ import annotations

from typing import Callable, NamedTuple

from .cases import bond, capillary, coarse, hertz, jkr, oblique, rolling
from .result import CaseResult


class Entry(NamedTuple):
    run: Callable[[bool], CaseResult]
    quick_s: float
    full_s: float
    family: str = ""
    kernels: int = 0


CASES: dict[str, Entry] = {
    "jkr_general_force_curve": Entry(jkr.force_curve_general, 4.0, 20.0, "jkr", 1),
    "jkr_force_curve": Entry(jkr.force_curve_simplified, 1.0, 5.0, "jkr", 1),
    "jkr_general_restitution": Entry(jkr.restitution_general, 3.5, 15.0, "jkr", 0),
    "hertz_restitution": Entry(hertz.restitution, 0.5, 3.0, "hertz", 1),
    "hertz_contact_time": Entry(hertz.contact_time, 0.2, 1.0, "hertz", 0),
    "oblique_impact": Entry(oblique.oblique, 1.0, 3.0, "hertz", 1),
    "rolling_cdt": Entry(rolling.cdt, 1.0, 2.0, "rolling", 2),
    "rolling_epsd2": Entry(rolling.epsd2, 2.0, 2.0, "rolling", 2),
    "bond_beam_laws": Entry(bond.beam_laws, 1.0, 2.0, "bond", 1),
    "bond_cantilever": Entry(bond.cantilever, 1.5, 1.5, "bond", 0),
    "capillary_bridge": Entry(capillary.capillary, 0.5, 1.0, "capillary", 1),
    # after jkr_general_restitution in the same family: it reuses those impacts
    "coarse_graining": Entry(coarse.coarse_graining, 5.0, 90.0, "jkr", 0),
}
