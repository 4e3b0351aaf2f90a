"""Cohesion models (``cohesion off|sjkr|sjkr2|bond``, spec §7). Every module answers the same
questions, as pure scalar ``@njit`` functions with identical signatures, so the composer can
plug any of them in:

``force(δ, r, r_i, r_j, R, c)``  cohesive normal force of a touching contact (negative =
                                  attractive), added to the normal model's force in
                                  ``_contact_core`` (pairs and walls; a wall passes r_j = 0)
``bond(...)``                     the parallel bond of a particle pair (``cohesion.bond``), called
                                  from ``_contact`` only: walls hold no bonds

``COHESION`` says whether ``force`` adds anything, ``BOND`` whether the model has bonds; the
kernels test these compile-time constants, so a model without them pays nothing.
"""
from ..coefficients import COH_K
from ..declare import Keyword

TANGENTIAL_REDUCE = Keyword("tangential_reduce", ("off", "on"), "off", "tangential_reduce")


def sjkr_summary(name: str):
    def line(c, R, wall):
        return f"; cohesion {name}: k = {c[COH_K]:.6g} (energy/length^3)"
    return line
