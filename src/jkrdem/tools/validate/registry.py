"""The validation cases, in report order: name → (function(quick) -> CaseResult, expected
seconds in --quick and in the full report on one core, warm cache — the weights of the ETA).
The test suite (tests/validate) runs exactly these, so the report and the tests share one
source of truth."""
from __future__ import annotations

from typing import Callable

from .cases import bond, capillary, coarse, hertz, jkr, oblique, rolling
from .result import CaseResult

Case = Callable[[bool], CaseResult]

CASES: dict[str, tuple[Case, float, float]] = {
    "jkr_general_force_curve": (jkr.force_curve_general, 4.0, 20.0),
    "jkr_force_curve": (jkr.force_curve_simplified, 1.0, 5.0),
    "jkr_general_restitution": (jkr.restitution_general, 3.5, 15.0),
    "hertz_restitution": (hertz.restitution, 0.5, 3.0),
    "hertz_contact_time": (hertz.contact_time, 0.2, 1.0),
    "oblique_impact": (oblique.oblique, 1.0, 3.0),
    "rolling_cdt": (rolling.cdt, 1.0, 2.0),
    "rolling_epsd2": (rolling.epsd2, 2.0, 2.0),
    "bond_beam_laws": (bond.beam_laws, 1.0, 2.0),
    "bond_cantilever": (bond.cantilever, 1.5, 1.5),
    "capillary_bridge": (capillary.capillary, 0.5, 1.0),
    "coarse_graining": (coarse.coarse_graining, 5.0, 90.0),
}
