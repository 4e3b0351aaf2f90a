"""``rolling_friction off`` (the default): no rolling resistance."""
from numba import njit

from ..declare import SubModel

ROLLING = False
SPRING = False


@njit(cache=True, inline="always")
def torque(m0, m1, m2, wr0, wr1, wr2, n0, n1, n2, f_spring, fn_c, kt, R, c, dt, update):
    return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0


DECLARATION = SubModel("rolling_friction", "off", __name__)
