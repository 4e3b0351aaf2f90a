"""``rolling_friction cdt`` — constant directional torque (docs/spec.md §6):

    τ_r = −μ_r · k_n δ · R* · ω_r/|ω_r|   on i (opposite on j)

with ω_r = ω_i − ω_j less its component along n (the core removes it: spinning about the
normal is not rolling), k_n δ the normal model's *elastic* force (the Hertz force for jkr, so
adhesion never adds rolling resistance) and μ_r = ``coefficientRollingFriction``. No history.

docs/spec.md §6 removes the normal part of ω before normalising, so the torque has the full
magnitude μ_r k_n δ R* whatever the twist (LIGGGHTS-PUBLIC 3.8 normalises first and projects after,
which shortens it when the pair also twists; both agree for pure rolling).
"""
import math

from numba import njit

from ..coefficients import MU_R
from .. import fills
from ..declare import SubModel
from . import ROLLING_MU, rolling_summary

ROLLING = True
SPRING = False


@njit(cache=True, inline="always")
def torque(m0, m1, m2, wr0, wr1, wr2, n0, n1, n2, f_spring, fn_c, kt, R, c, dt, update):
    w = math.sqrt(wr0 * wr0 + wr1 * wr1 + wr2 * wr2)
    if w == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    s = -c[MU_R] * f_spring * R / w
    return s * wr0, s * wr1, s * wr2, 0.0, 0.0, 0.0


DECLARATION = SubModel(
    "rolling_friction", "cdt", __name__, properties=(ROLLING_MU,), fill=fills.rolling,
    summary=rolling_summary("cdt"), coarse_graining=False)
