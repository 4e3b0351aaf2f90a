"""Template of the contact kernels. ``compose.py`` replaces the two import lines marked
below with the chosen sub-models and writes the result as its own module, so numba's
on-disk cache (which keys on a function's source file) holds one kernel per model
combination. Imported as it stands, this file is the hertz + history combination.

One time step's contact work for particle pairs: a half neighbour list in CSR form
(``nl_start``, ``nl_j``) with a periodic-image code per entry; each chunk of particles
accumulates into its own force buffer so the parallel loop has no write races.
"""
import math

import numpy as np
from numba import njit, prange

from jkrdem.contact.coefficients import MU
from jkrdem.contact.history import ACTIVE, RADIUS, XI0, XI1, XI2

# --- sub-models (replaced by the composer) ---
from jkrdem.contact.normal.hertz import contact_radius, force, tangential_coefficients, touching  # NORMAL
from jkrdem.contact.tangential.history import force as tangential_force  # TANGENTIAL
# --- end of sub-models ---


@njit(cache=True, inline="always")
def _contact(dx0, dx1, dx2, rsq, ri, rj, mi, mj, vi0, vi1, vi2, vj0, vj1, vj2,
             wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update):
    """One particle pair: effective radius and mass, then ``_contact_core``."""
    radsum = ri + rj
    R = ri * rj / radsum
    m = mi * mj / (mi + mj)
    return _contact_core(dx0, dx1, dx2, rsq, radsum, ri, rj, R, m, vi0, vi1, vi2, vj0, vj1, vj2,
                         wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update)


@njit(cache=True, inline="always")
def _contact_core(dx0, dx1, dx2, rsq, radsum, ri, rj, R, m, vi0, vi1, vi2, vj0, vj1, vj2,
                  wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update):
    """Force and torques of one contact with effective radius R and mass m given (walls pass
    R* = r_i, m* = m_i); updates the history row ``h`` in place when ``update``.

    Returns (touching, F_i (3), τ_i (3), τ_j (3)); the partner gets F_j = −F_i.
    """
    was = h[ACTIVE] != 0.0
    r = math.sqrt(rsq)
    delta = radsum - r
    zero = (False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if not touching(delta, R, c, was):
        if was and update:
            h[:] = 0.0
        return zero
    rinv = 1.0 / r
    n0, n1, n2 = dx0 * rinv, dx1 * rinv, dx2 * rinv
    # lever arms to the contact point (LIGGGHTS: r − δ/2, also against walls)
    li = ri - 0.5 * delta
    lj = rj - 0.5 * delta
    w0 = li * wi0 + lj * wj0
    w1 = li * wi1 + lj * wj1
    w2 = li * wi2 + lj * wj2
    # v_c = v_i − v_j − (ℓ_i ω_i + ℓ_j ω_j) × n
    vc0 = vi0 - vj0 - (w1 * n2 - w2 * n1)
    vc1 = vi1 - vj1 - (w2 * n0 - w0 * n2)
    vc2 = vi2 - vj2 - (w0 * n1 - w1 * n0)
    vn = vc0 * n0 + vc1 * n1 + vc2 * n2
    vt0, vt1, vt2 = vc0 - vn * n0, vc1 - vn * n1, vc2 - vn * n2

    a = contact_radius(delta, R, c, h[RADIUS])
    fn, fn_c = force(delta, vn, a, R, m, c)
    kt, gamma_t = tangential_coefficients(delta, a, R, m, c)
    ft0, ft1, ft2, xi0, xi1, xi2 = tangential_force(
        h[XI0], h[XI1], h[XI2], vt0, vt1, vt2, n0, n1, n2, kt, gamma_t, c[MU], fn_c, dt, update)
    if update:
        h[XI0], h[XI1], h[XI2] = xi0, xi1, xi2
        h[ACTIVE] = 1.0
        h[RADIUS] = a
    # torque −ℓ n × F_t on both partners
    cx = n1 * ft2 - n2 * ft1
    cy = n2 * ft0 - n0 * ft2
    cz = n0 * ft1 - n1 * ft0
    return (True, fn * n0 + ft0, fn * n1 + ft1, fn * n2 + ft2,
            -li * cx, -li * cy, -li * cz, -lj * cx, -lj * cy, -lj * cz)


@njit(cache=True, parallel=True)
def pair_forces(x, v, omega, radius, mass, ptype, nl_start, nl_j, nl_image, shifts,
                hist, coef, dt, update, fbuf, tbuf):
    """Accumulate pair forces/torques into per-chunk buffers fbuf/tbuf[chunk, i, 3]."""
    n = x.shape[0]
    nchunks = fbuf.shape[0]
    for ch in prange(nchunks):
        f = fbuf[ch]
        t = tbuf[ch]
        f[:, :] = 0.0
        t[:, :] = 0.0
        for i in range((ch * n) // nchunks, ((ch + 1) * n) // nchunks):
            xi0, xi1, xi2 = x[i, 0], x[i, 1], x[i, 2]
            ri = radius[i]
            ti = ptype[i] - 1
            for k in range(nl_start[i], nl_start[i + 1]):
                j = nl_j[k]
                s = nl_image[k]
                dx0 = xi0 - x[j, 0] + shifts[s, 0]
                dx1 = xi1 - x[j, 1] + shifts[s, 1]
                dx2 = xi2 - x[j, 2] + shifts[s, 2]
                rsq = dx0 * dx0 + dx1 * dx1 + dx2 * dx2
                rj = radius[j]
                radsum = ri + rj
                h = hist[k]
                if rsq >= radsum * radsum and h[ACTIVE] == 0.0:
                    continue  # apart and never in contact: the common case, decided cheaply
                c = coef[ti, ptype[j] - 1]
                res = _contact(dx0, dx1, dx2, rsq, ri, rj, mass[i], mass[j],
                               v[i, 0], v[i, 1], v[i, 2], v[j, 0], v[j, 1], v[j, 2],
                               omega[i, 0], omega[i, 1], omega[i, 2],
                               omega[j, 0], omega[j, 1], omega[j, 2], h, c, dt, update)
                if not res[0]:
                    continue
                f[i, 0] += res[1]
                f[i, 1] += res[2]
                f[i, 2] += res[3]
                f[j, 0] -= res[1]
                f[j, 1] -= res[2]
                f[j, 2] -= res[3]
                t[i, 0] += res[4]
                t[i, 1] += res[5]
                t[i, 2] += res[6]
                t[j, 0] += res[7]
                t[j, 1] += res[8]
                t[j, 2] += res[9]


@njit(cache=True)
def pair_contacts(x, v, omega, radius, mass, ptype, nl_start, nl_j, nl_image, shifts, hist,
                  coef, dt):
    """Per-contact table for output (force chains): every pair in contact now, with its row i,
    row j, normal force F_n·n and tangential force F_t on i, overlap δ and contact radius a.
    Evaluates the same contact law as ``pair_forces`` on a copy of the history (nothing is
    updated). Returns (i, j, list entry, fn (k,3), ft (k,3), delta, a)."""
    m = nl_j.shape[0]
    out_i = np.empty(m, dtype=np.int64)
    out_j = np.empty(m, dtype=np.int64)
    out_k = np.empty(m, dtype=np.int64)
    fn_out = np.empty((m, 3))
    ft_out = np.empty((m, 3))
    delta_out = np.empty(m)
    a_out = np.empty(m)
    h = np.empty(hist.shape[1])
    k_out = 0
    for i in range(x.shape[0]):
        for k in range(nl_start[i], nl_start[i + 1]):
            j = nl_j[k]
            s = nl_image[k]
            dx0 = x[i, 0] - x[j, 0] + shifts[s, 0]
            dx1 = x[i, 1] - x[j, 1] + shifts[s, 1]
            dx2 = x[i, 2] - x[j, 2] + shifts[s, 2]
            rsq = dx0 * dx0 + dx1 * dx1 + dx2 * dx2
            radsum = radius[i] + radius[j]
            if rsq >= radsum * radsum and hist[k, ACTIVE] == 0.0:
                continue
            h[:] = hist[k]
            res = _contact(dx0, dx1, dx2, rsq, radius[i], radius[j], mass[i], mass[j],
                           v[i, 0], v[i, 1], v[i, 2], v[j, 0], v[j, 1], v[j, 2],
                           omega[i, 0], omega[i, 1], omega[i, 2],
                           omega[j, 0], omega[j, 1], omega[j, 2], h, coef[ptype[i] - 1, ptype[j] - 1],
                           dt, False)
            if not res[0]:
                continue
            r = math.sqrt(rsq)
            n0, n1, n2 = dx0 / r, dx1 / r, dx2 / r
            ftot0, ftot1, ftot2 = res[1], res[2], res[3]
            fnm = ftot0 * n0 + ftot1 * n1 + ftot2 * n2
            out_i[k_out] = i
            out_j[k_out] = j
            out_k[k_out] = k
            fn_out[k_out, 0], fn_out[k_out, 1], fn_out[k_out, 2] = fnm * n0, fnm * n1, fnm * n2
            ft_out[k_out, 0] = ftot0 - fnm * n0
            ft_out[k_out, 1] = ftot1 - fnm * n1
            ft_out[k_out, 2] = ftot2 - fnm * n2
            delta_out[k_out] = radsum - r
            a = hist[k, RADIUS]
            if a == 0.0 and radsum > r:
                a = math.sqrt(radius[i] * radius[j] / radsum * (radsum - r))
            a_out[k_out] = a
            k_out += 1
    return (out_i[:k_out], out_j[:k_out], out_k[:k_out], fn_out[:k_out], ft_out[:k_out],
            delta_out[:k_out], a_out[:k_out])
