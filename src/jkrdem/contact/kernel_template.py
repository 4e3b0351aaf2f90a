"""Template of the contact kernels. ``compose.py`` replaces the four import lines marked
below with the chosen sub-models and writes the result as its own module, so numba's
on-disk cache (which keys on a function's source file) holds one kernel per model
combination. Imported as it stands, this file is the hertz + history combination (no rolling
friction, no cohesion model).

One time step's contact work for particle pairs: a half neighbour list in CSR form
(``nl_start``, ``nl_j``) with a periodic-image code per entry; each chunk of particles
accumulates into its own force buffer so the parallel loop has no write races.

``ROLLING``, ``SPRING``, ``COHESION``, ``BOND`` and ``BEYOND`` are compile-time constants of the
chosen sub-models: the branches they guard vanish from a kernel that does not need them, so the
plain models run the code (and touch the history columns) they ran before those existed.

The beyond-contact hook (``BEYOND``, a cohesion model that acts while the surfaces are apart,
e.g. a liquid bridge): ``cohesion_near(r², r_i, r_j, h, c)`` says whether an apart pair that the
normal model does not hold goes on to the contact law (within the model's reach, or holding
state), and ``cohesion_surface(...)`` gives its force there (``_apart``) and in contact (added
to the normal and tangential forces); pairs and every wall kind call them.
"""
import math

import numpy as np
from numba import njit

from jkrdem.contact.coefficients import DISABLE_N, DISABLE_T, MU, TANG_REDUCE
from jkrdem.contact.result import Contact, no_contact, with_bond
from jkrdem.contact.history import (ACTIVE, BOND as BOND_COL, CONTACT_END, MR0, MR1, MR2, RADIUS,
                                    SUPPRESS, XI0, XI1, XI2)

# --- sub-models (replaced by the composer) ---
from jkrdem.contact.normal.hertz import contact_radius, force, spring_force, tangential_coefficients, touching  # NORMAL
from jkrdem.contact.tangential.history import force as tangential_force  # TANGENTIAL
from jkrdem.contact.rolling.off import ROLLING, SPRING, torque as rolling_torque  # ROLLING
from jkrdem.contact.cohesion.off import BEYOND, BOND, COHESION, bond as bond_force, force as cohesion_force, near as cohesion_near, surface_force as cohesion_surface  # COHESION
# --- end of sub-models ---


@njit(cache=True, inline="always")
def _contact(dx0, dx1, dx2, rsq, ri, rj, mi, mj, vi0, vi1, vi2, vj0, vj1, vj2,
             wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update, create):
    """One particle pair: effective radius and mass, the pair's bond (``cohesion bond``; it
    goes first, so the contact law sees this step's bond state), then ``_contact_core``.
    ``create``: bonds may form in this step."""
    radsum = ri + rj
    R = ri * rj / radsum
    m = mi * mj / (mi + mj)
    if BOND:
        b = bond_force(dx0, dx1, dx2, rsq, ri, rj, vi0, vi1, vi2, vj0, vj1, vj2,
                       wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update, create)
        res = _contact_core(dx0, dx1, dx2, rsq, radsum, ri, rj, R, m, vi0, vi1, vi2, vj0, vj1,
                            vj2, wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update)
        if not b.acting:
            return res
        return with_bond(res, b)
    return _contact_core(dx0, dx1, dx2, rsq, radsum, ri, rj, R, m, vi0, vi1, vi2, vj0, vj1, vj2,
                         wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update)


@njit(cache=True, inline="always")
def _kinematics(dx0, dx1, dx2, r, delta, ri, rj, vi0, vi1, vi2, vj0, vj1, vj2, wi0, wi1, wi2,
                wj0, wj1, wj2):
    """The normal n, the lever arms to the contact point (LIGGGHTS: r − δ/2, also against
    walls) and the relative velocity of the contact point split into v_n and v_t, as touching
    contacts and the beyond-contact hook both need them."""
    # two centres at one point (an input mistake, warned at set-up): no normal, no force,
    # instead of a division by zero inside a parallel loop
    rinv = 1.0 / max(r, 1e-300)
    n0, n1, n2 = dx0 * rinv, dx1 * rinv, dx2 * rinv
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
    return n0, n1, n2, li, lj, vn, vc0 - vn * n0, vc1 - vn * n1, vc2 - vn * n2


@njit(cache=True, inline="always")
def _contact_core(dx0, dx1, dx2, rsq, radsum, ri, rj, R, m, vi0, vi1, vi2, vj0, vj1, vj2,
                  wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update):
    """Force and torques of one contact with effective radius R and mass m given (walls pass
    R* = r_i, m* = m_i, r_j = 0); updates the history row ``h`` in place when ``update``.

    Normal model, then the sjkr cohesion (docs/spec.md §7), the tangential model (docs/spec.md §5)
    and rolling friction (docs/spec.md §6, relative spin ω_i − ω_j with its normal part removed;
    walls pass ω_j = 0). With a bond model, ``disableNormalWhenBonded`` /
    ``disableTangentialWhenBonded`` drop the normal / tangential force while the pair holds an
    intact bond (and the normal force until a contact that a bond left when it broke has ended); as
    in LIGGGHTS-INL the dropped normal force is still the one friction and rolling see.

    Returns a ``result.Contact`` (acting, F_i (3), τ_i (3), τ_j (3)); the partner gets
    F_j = −F_i.
    """
    was = h[ACTIVE] != 0.0
    r = math.sqrt(rsq)
    delta = radsum - r
    if not touching(delta, R, c, was):
        if was and update:
            # the contact block only: a bond outlives the contact (history.py)
            for col in range(min(CONTACT_END, h.shape[0])):
                h[col] = 0.0
        if BEYOND:
            return _apart(dx0, dx1, dx2, r, delta, ri, rj, R, m, vi0, vi1, vi2, vj0, vj1, vj2,
                          wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update)
        return no_contact()
    n0, n1, n2, li, lj, vn, vt0, vt1, vt2 = _kinematics(
        dx0, dx1, dx2, r, delta, ri, rj, vi0, vi1, vi2, vj0, vj1, vj2, wi0, wi1, wi2, wj0, wj1,
        wj2)

    a = contact_radius(delta, R, c, h[RADIUS])
    fn, fn_c = force(delta, vn, a, R, m, c)
    if COHESION:
        f_coh = cohesion_force(delta, r, ri, rj, R, c, h, update)
        fn += f_coh
        if c[TANG_REDUCE] != 0.0:
            fn_c += f_coh
    if BEYOND:
        _, fs, fs0, fs1, fs2 = cohesion_surface(delta, r, ri, rj, R, m, vn, vt0, vt1, vt2, h, c,
                                                dt, update)
        fn += fs
        if c[TANG_REDUCE] != 0.0:
            fn_c += fs
    kt, gamma_t = tangential_coefficients(delta, a, R, m, c)
    ft0, ft1, ft2, xi0, xi1, xi2 = tangential_force(
        h[XI0], h[XI1], h[XI2], vt0, vt1, vt2, n0, n1, n2, kt, gamma_t, c[MU], fn_c, dt, update)
    if BEYOND:
        # a surface force's tangential part (bridge viscosity) acts beside friction, not
        # within its Coulomb limit
        ft0, ft1, ft2 = ft0 + fs0, ft1 + fs1, ft2 + fs2
    if BOND:
        bonded = h[BOND_COL] != 0.0
        if c[DISABLE_N] != 0.0 and (bonded or h[SUPPRESS] != 0.0):
            fn = 0.0
        if c[DISABLE_T] != 0.0 and bonded:
            ft0 = ft1 = ft2 = 0.0
    if update:
        h[XI0], h[XI1], h[XI2] = xi0, xi1, xi2
        h[ACTIVE] = 1.0
        h[RADIUS] = a
    # torque −ℓ n × F_t on both partners
    cx = n1 * ft2 - n2 * ft1
    cy = n2 * ft0 - n0 * ft2
    cz = n0 * ft1 - n1 * ft0
    ti0, ti1, ti2 = -li * cx, -li * cy, -li * cz
    tj0, tj1, tj2 = -lj * cx, -lj * cy, -lj * cz
    if ROLLING:
        o0, o1, o2 = wi0 - wj0, wi1 - wj1, wi2 - wj2
        on = o0 * n0 + o1 * n1 + o2 * n2
        tr0, tr1, tr2, mr0, mr1, mr2 = rolling_torque(
            h[MR0], h[MR1], h[MR2], o0 - on * n0, o1 - on * n1, o2 - on * n2, n0, n1, n2,
            spring_force(delta, a, R, m, c), fn_c, kt, R, c, dt, update)
        if SPRING and update:
            h[MR0], h[MR1], h[MR2] = mr0, mr1, mr2
        ti0, ti1, ti2 = ti0 + tr0, ti1 + tr1, ti2 + tr2
        tj0, tj1, tj2 = tj0 - tr0, tj1 - tr1, tj2 - tr2
    return Contact(True, fn * n0 + ft0, fn * n1 + ft1, fn * n2 + ft2, ti0, ti1, ti2, tj0, tj1, tj2)


@njit(cache=True, inline="always")
def _apart(dx0, dx1, dx2, r, delta, ri, rj, R, m, vi0, vi1, vi2, vj0, vj1, vj2,
           wi0, wi1, wi2, wj0, wj1, wj2, h, c, dt, update):
    """The beyond-contact hook: the cohesion model's force while the normal model holds no
    contact (δ < 0 or let go), with the kinematics of ``_contact_core`` (lever arms r − δ/2).
    ``cohesion_surface`` returns (acting, F_n (positive = repulsive), F_t (3)) and says itself
    whether the pair is within its reach. A ``result.Contact`` as ``_contact_core``."""
    n0, n1, n2, li, lj, vn, vt0, vt1, vt2 = _kinematics(
        dx0, dx1, dx2, r, delta, ri, rj, vi0, vi1, vi2, vj0, vj1, vj2, wi0, wi1, wi2, wj0, wj1,
        wj2)
    acting, fn, ft0, ft1, ft2 = cohesion_surface(delta, r, ri, rj, R, m, vn, vt0, vt1, vt2, h,
                                                 c, dt, update)
    if not acting:
        return no_contact()
    cx = n1 * ft2 - n2 * ft1
    cy = n2 * ft0 - n0 * ft2
    cz = n0 * ft1 - n1 * ft0
    return Contact(True, fn * n0 + ft0, fn * n1 + ft1, fn * n2 + ft2, -li * cx, -li * cy,
                   -li * cz, -lj * cx, -lj * cy, -lj * cz)


# numpy's error model in every compiled law: a zero divisor (velocities blown up to 1e300)
# gives inf/nan, which the state check reports with the step and particle, instead of an
# exception inside the parallel loop that numba can only report as SystemError
@njit(cache=True, error_model="numpy")
def _pair_chunk(i0, i1, x, v, omega, radius, mass, ptype, nl_start, nl_j, nl_image, shifts,
                hist, coef, dt, update, create, side_j, side_ft, f, t):
    """Rows i0..i1-1 of ``drivers.pair_forces`` (the contact law inlined): zeroes the rows' f
    and t, adds their contacts, and returns how many side entries it wrote (partners j in
    another chunk's rows)."""
    for i in range(i0, i1):
        for d in range(3):
            f[i, d] = 0.0
            t[i, d] = 0.0
    nside = 0
    for i in range(i0, i1):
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
                # apart and not in contact: the common case, decided cheaply; with bonds
                # only a bonded pair, or one that may bond now, goes on; with a beyond-contact
                # model one that model acts on
                if BEYOND:
                    if not cohesion_near(rsq, ri, rj, h, coef[ti, ptype[j] - 1]):
                        continue
                elif not BOND or (h[BOND_COL] == 0.0 and not create):
                    continue
            c = coef[ti, ptype[j] - 1]
            res = _contact(dx0, dx1, dx2, rsq, ri, rj, mass[i], mass[j],
                           v[i, 0], v[i, 1], v[i, 2], v[j, 0], v[j, 1], v[j, 2],
                           omega[i, 0], omega[i, 1], omega[i, 2],
                           omega[j, 0], omega[j, 1], omega[j, 2], h, c, dt, update, create)
            if not res.acting:
                continue
            f[i, 0] += res.fx
            f[i, 1] += res.fy
            f[i, 2] += res.fz
            t[i, 0] += res.tix
            t[i, 1] += res.tiy
            t[i, 2] += res.tiz
            if i0 <= j < i1:
                f[j, 0] -= res.fx
                f[j, 1] -= res.fy
                f[j, 2] -= res.fz
                t[j, 0] += res.tjx
                t[j, 1] += res.tjy
                t[j, 2] += res.tjz
            else:
                side_j[nside] = j
                side_ft[nside, 0] = -res.fx
                side_ft[nside, 1] = -res.fy
                side_ft[nside, 2] = -res.fz
                side_ft[nside, 3] = res.tjx
                side_ft[nside, 4] = res.tjy
                side_ft[nside, 5] = res.tjz
                nside += 1
    return nside


@njit(cache=True)
def side_capacity(nl_start, nl_j, bounds):
    """Per chunk, how many list entries have their partner j outside the chunk's rows: the
    most side-buffer entries ``pair_forces`` can need with this list and chunking."""
    nchunks = bounds.shape[0] - 1
    out = np.zeros(nchunks, dtype=np.int64)
    for ch in range(nchunks):
        i0, i1 = bounds[ch], bounds[ch + 1]
        for k in range(nl_start[i0], nl_start[i1]):
            j = nl_j[k]
            if j < i0 or j >= i1:
                out[ch] += 1
    return out


# a compiled, not inlined, copy of the pair law for the output table: it runs when a dump or
# compute asks, so it need not pay another inlining of the whole law at its first use
_contact_call = njit(cache=True, error_model="numpy")(_contact.py_func)


@njit(cache=True, error_model="numpy")
def pair_contacts(x, v, omega, radius, mass, ptype, nl_start, nl_j, nl_image, shifts, hist,
                  coef, dt):
    """Per-contact table for output (force chains): every pair in contact or bonded now, with
    its row i, row j, normal force F_n·n and tangential force F_t on i, overlap δ, contact radius
    a, whether the normal model holds a contact (a bonded pair may be apart) and the bond state
    (1 intact). Evaluates the same contact law as ``pair_forces`` on a copy of the history
    (nothing is updated, no bond forms). Returns (i, j, list entry, fn (k,3), ft (k,3), delta, a,
    in_contact, bond)."""
    m = nl_j.shape[0]
    out_i = np.empty(m, dtype=np.int64)
    out_j = np.empty(m, dtype=np.int64)
    out_k = np.empty(m, dtype=np.int64)
    fn_out = np.empty((m, 3))
    ft_out = np.empty((m, 3))
    delta_out = np.empty(m)
    a_out = np.empty(m)
    touch_out = np.empty(m, dtype=np.bool_)
    bond_out = np.zeros(m)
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
                if BEYOND:
                    if not cohesion_near(rsq, radius[i], radius[j], hist[k],
                                         coef[ptype[i] - 1, ptype[j] - 1]):
                        continue
                elif not BOND or hist[k, BOND_COL] == 0.0:
                    continue
            for col in range(h.shape[0]):    # a loop: slice assignment compiled numba's
                h[col] = hist[k, col]        # broadcasting and its error messages (~3 s)
            res = _contact_call(dx0, dx1, dx2, rsq, radius[i], radius[j], mass[i], mass[j],
                           v[i, 0], v[i, 1], v[i, 2], v[j, 0], v[j, 1], v[j, 2],
                           omega[i, 0], omega[i, 1], omega[i, 2],
                           omega[j, 0], omega[j, 1], omega[j, 2], h, coef[ptype[i] - 1, ptype[j] - 1],
                           dt, False, False)
            if not res.acting:
                continue
            r = math.sqrt(rsq)
            n0, n1, n2 = dx0 / r, dx1 / r, dx2 / r
            ftot0, ftot1, ftot2 = res.fx, res.fy, res.fz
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
            touch_out[k_out] = hist[k, ACTIVE] != 0.0 or radsum > r
            if BOND:
                bond_out[k_out] = hist[k, BOND_COL]
            k_out += 1
    return (out_i[:k_out], out_j[:k_out], out_k[:k_out], fn_out[:k_out], ft_out[:k_out],
            delta_out[:k_out], a_out[:k_out], touch_out[:k_out], bond_out[:k_out])
