"""``cohesion easo/capillary/viscous`` — liquid bridges between wet particles, and between a
particle and a wall (docs/physics.md §7; LIGGGHTS-PUBLIC's model and property names, which act
between particles only).

A bridge forms when the surfaces touch and holds, while they are apart, until the gap s exceeds
the rupture distance (Lian et al. 1993), θ in radians:

    s_rupt = (1 + θ/2) V^(1/3)

Its volume comes from both particles' surface liquid (content φ = liquid volume per particle
volume, ``surfaceLiquidContentInitial``; constant, no transfer; φ = 0 is dry: no bridge):

    V = ½ V_i (1 − √(1 − r_j²/(r_i + r_j)²)) + ½ V_j (1 − √(1 − r_i²/(r_i + r_j)²)),
    V_i = (4/3) π r_i³ φ

Capillary force (Soulié et al. 2006), attractive along n, s = 0 while overlapping, R₂ the larger
radius, V* = V/R₂³:

    F_cap = −π σ √(r_i r_j) (exp(A s/R₂ + B) + C)
    A = −1.1 V*^(−0.53),  B = (−0.148 ln V* − 0.96) θ² − 0.0082 ln V* + 0.48,
    C = 0.0018 ln V* + 0.078

Viscous forces (Nase et al., as cited by Shi & McCarthy 2008), with m the
``minSeparationDistanceRatio`` and ŝ = max(m, s/R*):

    F_n = −6π η R* v_n / ŝ,    F_t = −6π η R* (8/15 ln(1/ŝ) + 0.9588) v_t

Against a wall (which holds no liquid; the kernels pass r_j = 0, R* = r_i): V = ½ V_i,
R₂ = r_i and √(r_i r_j) becomes 2 r_i, the sphere–plane limit at the same R*.

The pair's contact angle is the mean of its two types' angles (a wall: the particle's type and
the wall's material type). LIGGGHTS-PUBLIC multiplies them instead (θ = ½ θ_i θ_j with θ in
radians), which gives θ = 0.5 rad for two 1 rad types and 0.05 rad for two 0.3 rad types; the
mean is what the citations mean by the pair's angle.

The neighbour list reaches s_rupt of the two largest particles, and at least
(``maxSeparationDistanceRatio`` − 1)(r_i + r_j), the reach LIGGGHTS gives the model.
The force acts in contact and while apart through the beyond-contact hook (``surface_force``);
one history column holds the bridge (1 while it exists).
"""
import math

import numpy as np
from numba import njit

from .. import coefficients as C
from ..declare import Coefficient, Property, SubModel
from . import TANGENTIAL_REDUCE
from ._nobond import bond  # noqa: F401

COHESION = False        # all of it through surface_force, touching or apart
BOND = False
BEYOND = True
WHO = "cohesion model easo/capillary/viscous"


def _scalar(name):
    return lambda model, materials, ntypes: materials.scalar(name, needed_by=WHO)


def _pair_angle(model, materials, ntypes):
    theta = np.radians(materials.per_type("contactAngle", ntypes, needed_by=WHO))
    return 0.5 * (theta[:, None] + theta[None, :])


def _fill(model, materials, ntypes, coef):
    coef[..., C.TANG_REDUCE] = 1.0 if model.tangential_reduce else 0.0


def _rupture(c, ri, rj):
    """s_rupt of one coefficient row and two radii (rj = 0: a wall), in Python."""
    return (1.0 + 0.5 * c[THETA]) * _py_volume(c[LIQUID], ri, rj) ** (1.0 / 3.0)


def _py_volume(phi, ri, rj):
    if rj == 0.0:
        return 0.5 * (4.0 / 3.0) * math.pi * ri ** 3 * phi
    rs = ri + rj
    vi = 0.5 * (4.0 / 3.0) * math.pi * ri ** 3 * phi * (1.0 - math.sqrt(1.0 - rj * rj / (rs * rs)))
    vj = 0.5 * (4.0 / 3.0) * math.pi * rj ** 3 * phi * (1.0 - math.sqrt(1.0 - ri * ri / (rs * rs)))
    return vi + vj


def _reach(c, r_star, touch):
    # two of the largest particles (R* = r_max/2) hold the largest bridge: V grows with both radii
    r_max = 2.0 * r_star
    return max(_rupture(c, r_max, r_max), (c[MAX_RATIO] - 1.0) * 2.0 * r_max)


def _summary(c, R, wall):
    ri, rj = (R, 0.0) if wall else (2.0 * R, 2.0 * R)
    root = 2.0 * ri if wall else ri
    v = _py_volume(c[LIQUID], ri, rj)
    if v <= 0.0:
        return "; cohesion easo/capillary/viscous: no liquid (dry)"
    vs = v / ri ** 3
    b = (-0.148 * math.log(vs) - 0.96) * c[THETA] ** 2 - 0.0082 * math.log(vs) + 0.48
    f0 = math.pi * c[SIGMA] * root * (math.exp(b) + 0.0018 * math.log(vs) + 0.078)
    return (f"; cohesion easo/capillary/viscous: sigma = {c[SIGMA]:.6g}, eta = {c[ETA]:.6g}, "
            f"theta = {math.degrees(c[THETA]):.4g} deg; for R* = {R:.4g}: bridge volume "
            f"{v:.4g}, capillary force at contact {f0:.6g}, rupture at s = "
            f"{_rupture(c, ri, rj):.4g}")


DECLARATION = SubModel(
    "cohesion", "easo/capillary/viscous", __name__, keywords=(TANGENTIAL_REDUCE,),
    properties=(
        Property("surfaceLiquidContentInitial", "scalar", 0.0, True, units="1"),
        Property("surfaceTension", "scalar", units="force/length"),
        Property("fluidViscosity", "scalar", units="pressure*time"),
        Property("contactAngle", "peratomtype", 0.0, True, 180.0, False, units="degrees"),
        Property("minSeparationDistanceRatio", "scalar", 0.0, False, units="1"),
        Property("maxSeparationDistanceRatio", "scalar", 1.0, True, units="1")),
    coefficients=(
        Coefficient("LIQ_SIGMA", _scalar("surfaceTension"), "surface tension σ"),
        Coefficient("LIQ_ETA", _scalar("fluidViscosity"), "viscosity η"),
        Coefficient("LIQ_THETA", _pair_angle, "pair contact angle θ (radians)"),
        Coefficient("LIQ_CONTENT", _scalar("surfaceLiquidContentInitial"), "liquid content φ"),
        Coefficient("LIQ_MIN_RATIO", _scalar("minSeparationDistanceRatio"), "m"),
        Coefficient("LIQ_MAX_RATIO", _scalar("maxSeparationDistanceRatio"), "neighbour reach")),
    history=("BRIDGE",), reach=_reach, beyond=True, fill=_fill, summary=_summary,
    coarse_graining=False)
SIGMA = DECLARATION.coef_columns["LIQ_SIGMA"]
ETA = DECLARATION.coef_columns["LIQ_ETA"]
THETA = DECLARATION.coef_columns["LIQ_THETA"]
LIQUID = DECLARATION.coef_columns["LIQ_CONTENT"]
MIN_RATIO = DECLARATION.coef_columns["LIQ_MIN_RATIO"]
MAX_RATIO = DECLARATION.coef_columns["LIQ_MAX_RATIO"]
BRIDGE = DECLARATION.history_columns["BRIDGE"]
_FOUR_THIRDS_PI = 4.0 / 3.0 * math.pi


@njit(cache=True, inline="always")
def force(delta, r, ri, rj, R, c, h, update):
    return 0.0


@njit(cache=True, inline="always")
def near(rsq, ri, rj, h, c):
    # a bridge forms only at contact: an apart pair without one feels nothing
    return h[BRIDGE] != 0.0


@njit(cache=True, inline="always")
def bridge_volume(phi, ri, rj):
    if rj == 0.0:
        return 0.5 * _FOUR_THIRDS_PI * ri * ri * ri * phi
    rs2 = (ri + rj) * (ri + rj)
    vi = 0.5 * _FOUR_THIRDS_PI * ri * ri * ri * phi * (1.0 - math.sqrt(1.0 - rj * rj / rs2))
    vj = 0.5 * _FOUR_THIRDS_PI * rj * rj * rj * phi * (1.0 - math.sqrt(1.0 - ri * ri / rs2))
    return vi + vj


@njit(cache=True, inline="always")
def surface_force(delta, r, ri, rj, R, m, vn, vt0, vt1, vt2, h, c, dt, update):
    theta = c[THETA]
    volume = bridge_volume(c[LIQUID], ri, rj)
    if volume <= 0.0:
        return False, 0.0, 0.0, 0.0, 0.0     # dry: no liquid, no bridge (content 0 allowed)
    if delta >= 0.0:
        s = 0.0
        if update:
            h[BRIDGE] = 1.0
    else:
        if h[BRIDGE] == 0.0:
            return False, 0.0, 0.0, 0.0, 0.0
        s = -delta
        if s > (1.0 + 0.5 * theta) * volume ** (1.0 / 3.0):
            if update:
                h[BRIDGE] = 0.0
            return False, 0.0, 0.0, 0.0, 0.0
    if rj == 0.0:
        r2 = ri
        root = 2.0 * ri
    else:
        r2 = max(ri, rj)
        root = math.sqrt(ri * rj)
    ln_v = math.log(volume / (r2 * r2 * r2))
    a = -1.1 * math.exp(-0.53 * ln_v)
    b = (-0.148 * ln_v - 0.96) * theta * theta - 0.0082 * ln_v + 0.48
    f_cap = -math.pi * c[SIGMA] * root * (math.exp(a * s / r2 + b) + 0.0018 * ln_v + 0.078)
    stokes = -6.0 * math.pi * c[ETA] * R
    gap = max(c[MIN_RATIO], s / R)
    ft = stokes * (0.5333333333333333 * math.log(1.0 / gap) + 0.9588)
    return True, f_cap + stokes * vn / gap, ft * vt0, ft * vt1, ft * vt2
