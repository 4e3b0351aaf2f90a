"""Normal model ``hooke`` (docs/spec.md §2): a linear spring whose stiffness is set by a
characteristic impact velocity V_c (``characteristicVelocity``).

    k_n = (16/15)·sqrt(R*)·E*·(15 m* V_c² / (16 sqrt(R*) E*))^(1/5)
    γ_n = sqrt(4 m* k_n / (1 + (π/ln e)²)),  k_t = k_n,  γ_t = γ_n (0 with tangential_damping off)
    F_n = k_n δ − γ_n v_n  for δ > 0; ``limitForce on`` clamps F_n ≥ 0.
"""
import math

from numba import njit

from ..coefficients import E_STAR, HOOKE_DAMP, LIMIT_FORCE, TDAMP, V_CHAR
from .. import fills
from ..declare import Property, SubModel
from ._defaults import contact_radius, pulloff_distance, touching  # noqa: F401
from . import COMMON_KEYWORDS, ELASTIC, LIMIT_FORCE as LIMIT_KEYWORD


@njit(cache=True, inline="always")
def _stiffness(R, m, c):
    sr = math.sqrt(R)
    es = c[E_STAR]
    return (16.0 / 15.0) * sr * es * (15.0 * m * c[V_CHAR] ** 2 / (16.0 * sr * es)) ** 0.2


@njit(cache=True, inline="always")
def force(delta, vn, a, R, m, c):
    kn = _stiffness(R, m, c)
    gamma_n = math.sqrt(4.0 * m * kn * c[HOOKE_DAMP])
    fn = kn * delta - gamma_n * vn
    if c[LIMIT_FORCE] != 0.0 and fn < 0.0:
        fn = 0.0
    return fn, fn


@njit(cache=True, inline="always")
def tangential_coefficients(delta, a, R, m, c):
    kn = _stiffness(R, m, c)
    return kn, math.sqrt(4.0 * m * kn * c[HOOKE_DAMP]) * c[TDAMP]


@njit(cache=True, inline="always")
def spring_force(delta, a, R, m, c):
    return _stiffness(R, m, c) * delta


DECLARATION = SubModel(
    "normal", "hooke", __name__, keywords=COMMON_KEYWORDS + (LIMIT_KEYWORD,),
    properties=ELASTIC + (Property("characteristicVelocity", "scalar", 0.0, False,
                                   units="velocity"),),
    fill=fills.hooke)
