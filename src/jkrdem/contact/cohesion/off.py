"""``cohesion off`` (the default): no cohesion beyond what the normal model carries (jkr)."""
from numba import njit

from ._nobond import bond  # noqa: F401

COHESION = False
BOND = False


@njit(cache=True, inline="always")
def force(delta, r, ri, rj, R, c):
    return 0.0
