"""Normal model ``jkr`` — the seed's simplified JKR (docs/spec.md §3).

JKR theory (Johnson, Kendall & Roberts 1971), work of adhesion w = 2γ (γ = cohesionEnergyDensity):

    δ(a) = a²/R* − sqrt(2π w a / E*)          F_JKR(a) = 4E*a³/(3R*) − sqrt(8π w E* a³)

The contact radius is the stable (largest) root of a⁴ − 2R*δa² − (2πwR*²/E*)a + R*²δ² = 0.
We solve it in t = sqrt(a): with C = sqrt(2πw/E*) (``C_JKR``), δ = t⁴/R* − C·t, and
F_JKR = (4E*/(3R*))·t⁶ − 2E*C·t³. g(t) = t⁴/R* − C t − δ is convex and increasing on the stable
branch t³ ≥ C R*/4, so Newton started at or right of the root converges monotonically; a warm
start (last step's a) is one or two iterations. No cube roots are needed on the hot path.

Forces (only for δ > 0, the model "neglects non-contact forces"):
    F_n   = F_JKR(a(δ)) − γ_n v_n     γ_n: the hertz dashpot, S_n = 2E*·sqrt(R*δ)
    F_n,c = k_n δ − γ_n v_n           the "original Hertz contact force" given to friction
            (``frictionLimit thornton``: |F_JKR + 2F_c| with F_c = 1.5π w R*)
    k_t = 8G*·sqrt(R*δ), γ_t as hertz.
    Rolling friction (cdt) sees the elastic Hertz force k_n δ = (4/3)E*·sqrt(R*δ)·δ (docs/spec.md
    §6).
At δ → 0⁺ the force is −(4/3)π w R* = −(8/9)F_c. With e = 1 the force is a function of δ alone,
so impacts are conservative.
"""
import math

from numba import njit

from ..coefficients import BETA, C_JKR, E_STAR, G_STAR, SQRT_5_6, TDAMP, THORNTON, W
from .. import fills
from ..declare import SubModel
from ._defaults import pulloff_distance, touching  # noqa: F401
from . import ADHESION, ADHESION_ONE_OF, COMMON_KEYWORDS, ELASTIC, friction_limit, jkr_summary

_MAX_NEWTON = 60


@njit(cache=True, inline="always")
def sqrt_contact_radius(delta, R, cjkr, t_guess):
    """t = sqrt(a) on the stable JKR branch for overlap δ (valid for δ ≥ −δ_c)."""
    t = t_guess
    if not (t > 0.0 and 4.0 * t * t * t > cjkr * R):
        # cold start: an upper bound of the root (one of the two terms dominates δ + C t)
        t = max((2.0 * cjkr * R) ** (1.0 / 3.0), (2.0 * R * max(delta, 0.0)) ** 0.25)
    # the root of t⁴ − C R t − δ R (the equation times R: one division per iteration)
    cr = cjkr * R
    dr = delta * R
    for _ in range(_MAX_NEWTON):
        t2 = t * t
        g = t2 * t2 - cr * t - dr
        dg = 4.0 * t2 * t - cr
        step = g / dg
        t -= step
        # Newton converges quadratically: after a step of relative size 1e-8 the error is
        # ~1e-16, so there is no need to pay for one more iteration to see it
        if abs(step) <= 1e-8 * t:
            break
    return t


@njit(cache=True, inline="always")
def critical_overlap(R, c):
    """δ_c = (3/4)(π²w²R*/E*²)^(1/3), written with C² = 2πw/E*."""
    cj = c[C_JKR]
    return 0.75 * (0.25 * cj * cj * cj * cj * R) ** (1.0 / 3.0)


@njit(cache=True, inline="always")
def elastic_force(a, R, c):
    """F_JKR(a), positive = repulsive."""
    es = c[E_STAR]
    return 4.0 * es * a * a * a / (3.0 * R) - 2.0 * es * c[C_JKR] * a * math.sqrt(a)


@njit(cache=True, inline="always")
def contact_radius(delta, R, c, a_prev):
    t = sqrt_contact_radius(delta, R, c[C_JKR], math.sqrt(a_prev))
    return t * t


@njit(cache=True, inline="always")
def coulomb_force(f_elastic, f_hertz, R, c):
    if c[THORNTON] != 0.0:
        return abs(f_elastic + 3.0 * math.pi * c[W] * R)
    return f_hertz


@njit(cache=True, inline="always")
def force(delta, vn, a, R, m, c):
    sq = math.sqrt(R * delta)
    sn = 2.0 * c[E_STAR] * sq
    gamma_n = -2.0 * SQRT_5_6 * c[BETA] * math.sqrt(sn * m)
    f_el = elastic_force(a, R, c)
    f_hertz = (2.0 / 3.0) * sn * delta - gamma_n * vn
    return f_el - gamma_n * vn, coulomb_force(f_el, f_hertz, R, c)


@njit(cache=True, inline="always")
def tangential_coefficients(delta, a, R, m, c):
    kt = 8.0 * c[G_STAR] * math.sqrt(R * delta)
    return kt, -2.0 * SQRT_5_6 * c[BETA] * math.sqrt(kt * m) * c[TDAMP]


@njit(cache=True, inline="always")
def spring_force(delta, a, R, m, c):
    """The elastic Hertz force k_n δ (not F_JKR: rolling friction never sees the adhesion)."""
    if delta <= 0.0:
        return 0.0
    return (4.0 / 3.0) * c[E_STAR] * math.sqrt(R * delta) * delta


DECLARATION = SubModel(
    "normal", "jkr", __name__, keywords=COMMON_KEYWORDS + (friction_limit("hertz"),),
    properties=ELASTIC + ADHESION, one_of=ADHESION_ONE_OF, fill=fills.jkr, summary=jkr_summary)
