"""Normal model ``jkr/general`` — full JKR with the adhesive neck, hysteretic (docs/spec.md §4).

Same F_JKR(a), a(δ), w and settings as ``jkr`` (see ``jkr.py``), plus the per-contact flag
"in JKR contact" kept in the contact history:

1. approaching with the flag clear: no force while δ < 0;
2. at the first δ ≥ 0 the flag is set (the force jumps to −(8/9)F_c);
3. while it is set the force follows the stable branch, also in the neck −δ_b < δ < 0;
4. the contact breaks (flag cleared) when δ < −δ_b, with δ_b = δ_c = (3/4)(π²w²R*/E*²)^(1/3)
   (``breakAt critical``, F = −(5/9)F_c there) or δ_b = 0.48075·δ_c (``breakAt pulloff``,
   F = −F_c, as LAMMPS).

Damping: the hertz dashpot for δ > 0, none in the neck. k_t = 8G*·a, γ_t from S_t = k_t.
Coulomb limit (default ``frictionLimit thornton``): μ·|F_JKR + 2F_c|, F_c = 1.5π w R*;
with ``frictionLimit hertz`` the Hertz force k_n δ − γ_n v_n (zero in the neck).
Rolling friction (cdt) sees the elastic Hertz force k_n δ, zero in the neck (``jkr.spring_force``).
"""
import math

from numba import njit

from ..coefficients import BETA, BREAK_RATIO, E_STAR, SQRT_5_6, TDAMP, G_STAR
from .jkr import (contact_radius, coulomb_force, critical_overlap, elastic_force,  # noqa: F401
                  spring_force)
from .. import fills
from ..declare import Keyword, SubModel
from . import (ADHESION, ADHESION_ONE_OF, COMMON_KEYWORDS, ELASTIC, critical_overlap as py_critical_overlap,
               friction_limit, jkr_summary)


@njit(cache=True, inline="always")
def pulloff_distance(R, c):
    return c[BREAK_RATIO] * critical_overlap(R, c)


@njit(cache=True, inline="always")
def touching(delta, R, c, was_touching):
    if delta >= 0.0:
        return True
    return was_touching and delta >= -pulloff_distance(R, c)


@njit(cache=True, inline="always")
def force(delta, vn, a, R, m, c):
    f_el = elastic_force(a, R, c)
    if delta > 0.0:
        sn = 2.0 * c[E_STAR] * math.sqrt(R * delta)
        gamma_n = -2.0 * SQRT_5_6 * c[BETA] * math.sqrt(sn * m)
        f_hertz = (2.0 / 3.0) * sn * delta - gamma_n * vn
    else:
        gamma_n = 0.0
        f_hertz = 0.0
    return f_el - gamma_n * vn, coulomb_force(f_el, f_hertz, R, c)


@njit(cache=True, inline="always")
def tangential_coefficients(delta, a, R, m, c):
    kt = 8.0 * c[G_STAR] * a
    if delta <= 0.0:
        return kt, 0.0
    return kt, -2.0 * SQRT_5_6 * c[BETA] * math.sqrt(kt * m) * c[TDAMP]


def _reach(c, r_star, touch):
    """The neck: a contact persists to δ = −BREAK_RATIO·δ_c (δ_c grows with R*)."""
    return c[BREAK_RATIO] * py_critical_overlap(c, r_star)


def _resolution(c, R, dt, v_max):
    dc = py_critical_overlap(c, R)
    if dt * v_max > 0.1 * dc:
        return (f"time step x largest speed = {dt * v_max:.3g} exceeds 10% of the JKR critical "
                f"overlap {dc:.3g}: the adhesive neck is not resolved")
    return ""


DECLARATION = SubModel(
    "normal", "jkr/general", __name__,
    keywords=COMMON_KEYWORDS + (friction_limit("thornton"),
                                Keyword("breakAt", ("critical", "pulloff"), "critical", "break_at")),
    properties=ELASTIC + ADHESION, one_of=ADHESION_ONE_OF, fill=fills.jkr, summary=jkr_summary, reach=_reach,
    neck=True, resolution=_resolution)
