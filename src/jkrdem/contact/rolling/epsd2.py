"""``rolling_friction epsd2`` — elastic-plastic spring torque without dashpot (docs/spec.md §6):

    M ← M − k_r ω_r Δt,   k_r = k_t R*²,   |M| ≤ μ_r R* |F_n,c|   (M on i, −M on j)

ω_r = ω_i − ω_j less its normal component; k_t is the tangential model's stiffness, F_n,c the
force the normal model hands to friction (the Hertz force for jkr, damping included), μ_r =
``coefficientRollingFriction``. M is kept per contact (history MR0..MR2). Like the tangential
spring ξ (docs/spec.md §5), the stored M is first projected onto the current tangent plane (the pair
rotated; a twist is not resisted), its length not restored. When the cap is hit the spring is
reset to the capped torque (it "slides"). Set-up evaluations (``update`` false) do not advance M.
"""
import math

from numba import njit

from ..coefficients import MU_R
from .. import fills
from ..declare import SubModel
from . import ROLLING_MU, rolling_summary

ROLLING = True
SPRING = True


@njit(cache=True, inline="always")
def torque(m0, m1, m2, wr0, wr1, wr2, n0, n1, n2, f_spring, fn_c, kt, R, c, dt, update):
    if update:
        proj = m0 * n0 + m1 * n1 + m2 * n2
        kr = kt * R * R
        m0 = m0 - proj * n0 - kr * wr0 * dt
        m1 = m1 - proj * n1 - kr * wr1 * dt
        m2 = m2 - proj * n2 - kr * wr2 * dt
    mag = math.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
    cap = c[MU_R] * R * abs(fn_c)
    if mag > cap:
        s = cap / mag
        m0, m1, m2 = m0 * s, m1 * s, m2 * s
    return m0, m1, m2, m0, m1, m2


DECLARATION = SubModel(
    "rolling_friction", "epsd2", __name__, properties=(ROLLING_MU,), fill=fills.rolling,
    summary=rolling_summary("epsd2"), coarse_graining=False, history=("MR0", "MR1", "MR2"))
