"""Stubs of the cohesion hooks a model does not use (never called: ``BOND`` and ``BEYOND`` are
False, so the kernels' branches around them are compiled away)."""
from numba import njit

from ..result import no_contact

BEYOND = False


@njit(cache=True, inline="always")
def bond(dx0, dx1, dx2, rsq, ri, rj, vi0, vi1, vi2, vj0, vj1, vj2, wi0, wi1, wi2, wj0, wj1, wj2,
         h, c, dt, update, create):
    return no_contact()


@njit(cache=True, inline="always")
def near(rsq, ri, rj, h, c):
    return False


@njit(cache=True, inline="always")
def surface_force(delta, r, ri, rj, R, m, vn, vt0, vt1, vt2, h, c, dt, update):
    return False, 0.0, 0.0, 0.0, 0.0
