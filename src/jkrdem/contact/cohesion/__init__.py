"""Cohesion models (``cohesion off|sjkr|sjkr2|bond``, docs/spec.md §7). Every module answers the
same questions, as pure scalar ``@njit`` functions with identical signatures, so the composer can
plug any of them in (``_nobond.py`` holds stubs for the hooks a model does not use):

``force(δ, r, r_i, r_j, R, c, h, update)``  cohesive normal force of a touching contact
                                  (negative = attractive), added to the normal model's force in
                                  ``_contact_core`` (pairs and walls; a wall passes r_j = 0);
                                  ``h`` the history row, to be changed only when ``update``
``bond(...)``                     the parallel bond of a particle pair (``cohesion.bond``), called
                                  from ``_contact`` only: walls hold no bonds
``near(r², r_i, r_j, h, c)``      the beyond-contact hook's gate: an apart pair the normal model
                                  does not hold goes on to the contact law (within reach, or
                                  holding state in its history columns)
``surface_force(δ, r, r_i, r_j, R, m, v_n, v_t (3), h, c, dt, update)``  → (acting, F_n, F_t (3)):
                                  the force on i of a model that acts between surfaces close or
                                  touching (a liquid bridge): called while the normal model holds
                                  a contact (F_n added to the normal force, F_t after friction)
                                  and while apart (δ < 0) for the pairs ``near`` lets through

``COHESION`` says whether ``force`` adds anything, ``BOND`` whether the model has bonds,
``BEYOND`` whether it has a ``surface_force`` (in contact and while apart); the kernels
test these compile-time constants, so a
model without them pays nothing. Each module also holds its ``DECLARATION`` (``declare.py``).
"""
from ..coefficients import COH_K
from ..declare import Keyword

JKR_REFUSAL = ("normal", ("jkr", "jkr/general"),
               "the jkr models carry their own adhesion (there cohesionEnergyDensity is the JKR "
               "surface energy)")
TANGENTIAL_REDUCE = Keyword("tangential_reduce", ("off", "on"), "off", "tangential_reduce")


def sjkr_summary(name: str):
    def line(c, R, wall):
        return f"; cohesion {name}: k = {c[COH_K]:.6g} (energy/length^3)"
    return line
