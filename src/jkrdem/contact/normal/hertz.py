"""Normal model ``hertz`` (docs/spec.md §1), LIGGGHTS lineage.

    S_n = 2E*·sqrt(R*δ),  k_n = (4/3)E*·sqrt(R*δ),  S_t = 8G*·sqrt(R*δ),  k_t = S_t
    γ_n = −2·sqrt(5/6)·β·sqrt(S_n m*),  γ_t = −2·sqrt(5/6)·β·sqrt(S_t m*)  (0 with tangential_damping off)
    F_n = k_n δ − γ_n v_n  for δ > 0, nothing otherwise; ``limitForce on`` clamps F_n ≥ 0.

The dashpot makes the restitution coefficient independent of the impact speed.
"""
import math

from numba import njit

from ..coefficients import BETA, E_STAR, G_STAR, GT_GN, LIMIT_FORCE, SQRT_5_6, TDAMP
from .. import fills
from ..declare import SubModel
from ._defaults import contact_radius, pulloff_distance, touching  # noqa: F401
from . import COMMON_KEYWORDS, ELASTIC, LIMIT_FORCE as LIMIT_KEYWORD


@njit(cache=True, inline="always")
def force(delta, vn, a, R, m, c):
    # a = sqrt(R*δ) for Hertz, so it doubles as the square root every term needs
    sn = 2.0 * c[E_STAR] * a
    kn = (2.0 / 3.0) * sn
    gamma_n = -2.0 * SQRT_5_6 * c[BETA] * math.sqrt(sn * m)
    fn = kn * delta - gamma_n * vn
    if c[LIMIT_FORCE] != 0.0 and fn < 0.0:
        fn = 0.0
    return fn, fn


@njit(cache=True, inline="always")
def tangential_coefficients(delta, a, R, m, c):
    kt = 8.0 * c[G_STAR] * a
    # sqrt(S_t m) = sqrt(S_n m)·sqrt(S_t/S_n): the square root the normal dashpot took already
    sn = 2.0 * c[E_STAR] * a
    gamma_t = -2.0 * SQRT_5_6 * c[BETA] * math.sqrt(sn * m) * c[GT_GN] * c[TDAMP]
    return kt, gamma_t


@njit(cache=True, inline="always")
def spring_force(delta, a, R, m, c):
    # k_n δ = (4/3)E*·sqrt(R*δ)·δ, a = sqrt(R*δ)
    return (4.0 / 3.0) * c[E_STAR] * a * delta


DECLARATION = SubModel(
    "normal", "hertz", __name__, keywords=COMMON_KEYWORDS + (LIMIT_KEYWORD,), properties=ELASTIC,
    fill=fills.elastic)
