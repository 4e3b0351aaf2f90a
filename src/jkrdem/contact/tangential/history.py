"""Tangential model ``history`` (docs/spec.md §5), exactly the LIGGGHTS-PUBLIC 3.8 rules.

1. ξ += v_t Δt, then ξ is projected onto the current tangent plane (normal part removed,
   length not restored).
2. Trial elastic force F_s = −k_t ξ. If |F_s| > μ|F_n,c| the contact slides:
   F_t = μ|F_n,c|·F_s/|F_s| with no dashpot, and ξ = −F_t/k_t. Otherwise F_t = F_s − γ_t v_t.
3. Set-up force evaluations (``update`` false, e.g. ``run 0``) leave ξ untouched.

Returns (F_t, ξ_new) as six scalars; F_t acts on i at the contact point.
"""
import math

from numba import njit

from .. import fills
from ..declare import Property, SubModel


@njit(cache=True, inline="always")
def force(xi0, xi1, xi2, vt0, vt1, vt2, n0, n1, n2, kt, gamma_t, mu, fn_c, dt, update):
    if update:
        xi0 += vt0 * dt
        xi1 += vt1 * dt
        xi2 += vt2 * dt
        proj = xi0 * n0 + xi1 * n1 + xi2 * n2
        xi0 -= proj * n0
        xi1 -= proj * n1
        xi2 -= proj * n2
    fs0 = -kt * xi0
    fs1 = -kt * xi1
    fs2 = -kt * xi2
    fs_sq = fs0 * fs0 + fs1 * fs1 + fs2 * fs2
    fmax = mu * abs(fn_c)
    if fs_sq > fmax * fmax:
        ratio = fmax / math.sqrt(fs_sq)
        ft0, ft1, ft2 = fs0 * ratio, fs1 * ratio, fs2 * ratio
        if update:
            xi0, xi1, xi2 = -ft0 / kt, -ft1 / kt, -ft2 / kt
        return ft0, ft1, ft2, xi0, xi1, xi2
    return (fs0 - gamma_t * vt0, fs1 - gamma_t * vt1, fs2 - gamma_t * vt2, xi0, xi1, xi2)


DECLARATION = SubModel(
    "tangential", "history", __name__,
    properties=(Property("coefficientFriction", "peratomtypepair"),), fill=fills.friction)
