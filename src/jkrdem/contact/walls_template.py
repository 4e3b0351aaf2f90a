"""Template of the wall kernels, appended by ``compose.py`` to the composed pair kernels so
each wall shares the model combination's ``_contact_core`` (one code path for pairs and walls).
Everything above the marker line only makes this file importable on its own (hertz + history).

A wall is a contact partner of infinite radius and mass: R* = r_i, m* = m_i. Its velocity at the
contact point enters the relative velocity through the partner slots ``vj``.
"""
import math

import numpy as np
from numba import njit, prange

from jkrdem.contact.history import ACTIVE
from jkrdem.contact.kernel_template import _contact_core

# --- wall kernels (appended by the composer) ---
@njit(cache=True, parallel=True)
def plane_wall_forces(x, v, omega, radius, mass, ptype, axis, position, wall_type, wall_v,
                      hist, coef, dt, update, f, torque):
    """Primitive plane wall at x[axis] = position; particles on either side are pushed away
    from it. The wall has infinite radius and mass: R* = r_i, m* = m_i, and no spin."""
    wt = wall_type - 1
    for i in prange(x.shape[0]):
        d = x[i, axis] - position
        ri = radius[i]
        if abs(d) >= ri and hist[i, ACTIVE] == 0.0:
            continue   # decided before any row views are made: most particles are far away
        h = hist[i]
        c = coef[ptype[i] - 1, wt]
        sign = 1.0 if d >= 0.0 else -1.0
        dx0 = sign if axis == 0 else 0.0
        dx1 = sign if axis == 1 else 0.0
        dx2 = sign if axis == 2 else 0.0
        dist = max(abs(d), 1e-300)  # a centre exactly on the plane still gets a normal
        res = _contact_core(dx0 * dist, dx1 * dist, dx2 * dist, dist * dist, ri, ri, 0.0,
                            ri, mass[i], v[i, 0], v[i, 1], v[i, 2], wall_v[0], wall_v[1], wall_v[2],
                            omega[i, 0], omega[i, 1], omega[i, 2], 0.0, 0.0, 0.0, h, c, dt, update)
        if not res[0]:
            continue
        f[i, 0] += res[1]
        f[i, 1] += res[2]
        f[i, 2] += res[3]
        torque[i, 0] += res[4]
        torque[i, 1] += res[5]
        torque[i, 2] += res[6]


