"""The ``bond`` stub of the cohesion models without bonds (never called: ``BOND`` is False)."""
from numba import njit


@njit(cache=True, inline="always")
def bond(dx0, dx1, dx2, rsq, ri, rj, vi0, vi1, vi2, vj0, vj1, vj2, wi0, wi1, wi2, wj0, wj1, wj2,
         h, c, dt, update, create):
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
