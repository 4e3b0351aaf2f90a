"""Tangential model ``no_history`` (docs/spec.md §5): viscous friction capped by Coulomb,

    F_t = −min(μ|F_n,c|, γ_t|v_t|)·v_t/|v_t|

No spring, so ξ stays zero (with ``tangential_damping off`` there is no friction at all,
as in LIGGGHTS)."""
import math

from numba import njit

from .. import fills
from ..declare import Property, SubModel


@njit(cache=True, inline="always")
def force(xi0, xi1, xi2, vt0, vt1, vt2, n0, n1, n2, kt, gamma_t, mu, fn_c, dt, update):
    vt = math.sqrt(vt0 * vt0 + vt1 * vt1 + vt2 * vt2)
    if vt == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    mag = min(mu * abs(fn_c), gamma_t * vt) / vt
    return -mag * vt0, -mag * vt1, -mag * vt2, 0.0, 0.0, 0.0


DECLARATION = SubModel(
    "tangential", "no_history", __name__,
    properties=(Property("coefficientFriction", "peratomtypepair"),), fill=fills.friction)
