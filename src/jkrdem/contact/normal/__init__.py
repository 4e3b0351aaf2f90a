"""Normal contact models. Every module answers the same questions, as pure scalar
``@njit`` functions with identical signatures, so the composer can plug any of them in:

``pulloff_distance(R, c)``     how far beyond touch (δ < 0) a contact can persist
``touching(δ, R, c, was)``      is the pair in contact (``was``: contact flag from history)
``contact_radius(δ, R, c, a)`` contact radius a (``a``: last step's value, a warm start)
``force(δ, v_n, a, R, m, c)``  (F_n, F_n,c): normal force (positive = repulsive) and the force
                                handed to the Coulomb limit of friction (and rolling)
``tangential_coefficients(δ, a, R, m, c)``  (k_t, γ_t) for the tangential model
``spring_force(δ, a, R, m, c)``  the elastic spring force k_n δ (no dashpot, no adhesion: for
                                ``jkr*`` the Hertz force), which rolling friction cdt uses
                                (docs/spec.md §6)

R is R*, m is m*, c the coefficient row of the type pair (``contact/coefficients.py``).
A normal model's beyond-contact state is its contact flag: ``touching`` may hold a contact at
δ < 0 (the jkr/general neck) and its declared ``reach`` sizes the neighbour list and the mesh
candidates. Each module also holds its ``DECLARATION`` (``declare.py``); the shared parts of the
declarations are below.
"""
import math

from ..coefficients import E_STAR, W
from ..declare import Keyword, Property

ON_OFF = ("off", "on")
# what every normal model reads and accepts (each declaration lists them, with its own extras)
ELASTIC = (
    Property("youngsModulus", "peratomtype", 0.0, False, units="pressure"),
    Property("poissonsRatio", "peratomtype", -1.0, False, 0.5, False),
    # LIGGGHTS refuses e <= 0.05: the damping coefficient grows without bound as e -> 0
    Property("coefficientRestitution", "peratomtypepair", 0.05, False, 1.0, True),
)
ADHESION = (
    Property("cohesionEnergyDensity", "peratomtypepair", units="energy/area", required=False),
    Property("workOfAdhesion", "peratomtypepair", units="energy/area", required=False),
)
ADHESION_ONE_OF = tuple(p.name for p in ADHESION)   # exactly one of them must be given
COMMON_KEYWORDS = (
    Keyword("tangential_damping", ON_OFF, "on", "tangential_damping"),
    Keyword("disableNormalWhenBonded", ON_OFF, "off", "disable_normal_when_bonded"),
    # a tangential-model keyword (docs/spec.md §5) that every normal model takes
    Keyword("disableTangentialWhenBonded", ON_OFF, "off", "disable_tangential_when_bonded"),
)
LIMIT_FORCE = Keyword("limitForce", ON_OFF, "off", "limit_force")


def friction_limit(default: str) -> Keyword:
    return Keyword("frictionLimit", ("hertz", "thornton"), default, "friction_limit")


def critical_overlap(c, R: float) -> float:
    """δ_c = (3/4)(π² w² R*/E*²)^(1/3) for one coefficient row and effective radius (0 without
    adhesion); the Python twin of ``jkr.critical_overlap``."""
    return 0.75 * (math.pi ** 2 * c[W] ** 2 * R / c[E_STAR] ** 2) ** (1.0 / 3.0)


def jkr_summary(c, R: float, wall: bool) -> str:
    w = c[W]
    fc = 1.5 * math.pi * w * R
    a0 = (9.0 * math.pi * w * R * R / (2.0 * c[E_STAR])) ** (1.0 / 3.0)
    return (f", w = {w:.6g}; for R* = {R:.4g}: F_c = {fc:.6g}, a_0 = {a0:.6g}, "
            f"delta_c = {critical_overlap(c, R):.6g}")
