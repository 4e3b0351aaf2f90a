"""``cohesion off`` (the default): no cohesion beyond what the normal model carries (jkr)."""
from numba import njit

from ..declare import SubModel

from ._nobond import BEYOND, bond, near, surface_force  # noqa: F401

COHESION = False
BOND = False


@njit(cache=True, inline="always")
def force(delta, r, ri, rj, R, c, h, update):
    return 0.0


DECLARATION = SubModel("cohesion", "off", __name__)
