"""Template of the wall kernels, appended by ``compose.py`` to the composed pair kernels so
each wall shares the model combination's ``_contact_core`` (one code path for pairs and walls).
Everything above the marker line only makes this file importable on its own (hertz + history).

A wall is a contact partner of infinite radius and mass: R* = r_i, m* = m_i. Its velocity at the
contact point enters the relative velocity through the partner slots ``vj``.
"""
import math

import numpy as np
from numba import njit

from jkrdem.contact.history import ACTIVE
from jkrdem.contact.kernel_template import BEYOND, _contact_core, cohesion_near

# --- wall kernels (appended by the composer) ---
# One compiled (not inlined) copy of the contact law for every wall kernel: it is compiled once
# for plane, cylinder and mesh walls instead of inlined into each (a new model combination
# compiles in half the time), and a wall holds few contacts, so the call costs little.
_wall_contact = njit(cache=True, error_model="numpy")(_contact_core.py_func)
from jkrdem.contact.mesh_contacts import (_KMAX, _copy1, _copy2, _fill1, _fill2,  # noqa: E402
                                           _match_slots, _one_contact_per_point,
                                           _potential_contacts)
from jkrdem.contact.wall_shapes import CYLINDER, PLANE  # noqa: E402


@njit(cache=True, inline="always")
def _add_wall_contact(i, res, f, torque):
    """Force and torque of one wall contact (``_contact_core``'s result) onto particle i."""
    f[i, 0] += res.fx
    f[i, 1] += res.fy
    f[i, 2] += res.fz
    torque[i, 0] += res.tix
    torque[i, 1] += res.tiy
    torque[i, 2] += res.tiz



@njit(cache=True, error_model="numpy")
def _primitive_chunk(i0, i1, x, v, omega, radius, mass, ptype, shape, axis, params, wall_type,
                     wall_v, hists, coef, dt, update, f, torque):
    """Particles i0..i1-1 against the primitive walls of one contact model, wall after wall
    for each particle in the order given (so the sums are those of one kernel per wall); called
    by ``drivers.primitive_walls_forces``.

    Wall ``w``: ``shape[w]`` PLANE at x[axis] = params[w, 0], or CYLINDER of radius
    params[w, 0] around the line through (params[w, 1], params[w, 2]) — the two other
    coordinates in x, y, z order — along ``axis[w]``; material type ``wall_type[w]``, plane
    velocity ``wall_v[w]``, history rows ``hists[w]`` (one per particle). A wall has infinite
    radius and mass: R* = r_i, m* = m_i, no spin; primitive walls act on both sides (LIGGGHTS).
    """
    # wall by wall within a chunk: a tuple item taken with a loop index costs ~15 ns, so once
    # per wall, not per particle (each particle still sees the walls in order)
    near = np.empty(i1 - i0, dtype=np.int64)
    for w in range(len(hists)):
        hist = hists[w]
        kind, ax, wt = shape[w], axis[w], wall_type[w]
        p0, p1, p2 = params[w, 0], params[w, 1], params[w, 2]
        u0, u1, u2 = wall_v[w, 0], wall_v[w, 1], wall_v[w, 2]
        k = 0
        if kind == PLANE and not BEYOND:
            # the few particles near a plane (or still in contact with it) listed first by a
            # loop without branches: most of a box's particles are far from each wall, and a
            # branch per particle and wall cost more than the contacts (a third of the walls'
            # time in the small benchmark)
            for i in range(i0, i1):
                near[k] = i
                k += (abs(x[i, ax] - p0) < radius[i]) | (hist[i, ACTIVE] != 0.0)
        else:
            # cylinders, and planes with a beyond-contact model (whose reach the contact's own
            # test below applies): every particle
            for i in range(i0, i1):
                near[k] = i
                k += 1
        # one call site: the contact law is inlined here, and a second copy doubled the
        # kernel's compile time
        for q in range(k):
            _primitive_contact(near[q], x, v, omega, radius, mass, ptype, kind, ax, p0, p1, p2,
                               wt, u0, u1, u2, hist, coef, dt, update, f, torque)
    return i1 - i0      # an int64 result, as the driver's call expects


@njit(cache=True, inline="always")
def _primitive_contact(i, x, v, omega, radius, mass, ptype, shape, axis, p0, p1, p2, wall_type,
                       u0, u1, u2, hist, coef, dt, update, f, torque):
    ri = radius[i]
    if shape == PLANE:
        d = x[i, axis] - p0
        if abs(d) >= ri and hist[i, ACTIVE] == 0.0:
            # decided before any row views are made: most particles are far away
            if not BEYOND:
                return
            if not cohesion_near(d * d, ri, 0.0, hist[i], coef[ptype[i] - 1, wall_type - 1]):
                return
        sign = 1.0 if d >= 0.0 else -1.0
        nx = sign if axis == 0 else 0.0
        ny = sign if axis == 1 else 0.0
        nz = sign if axis == 2 else 0.0
    else:
        a1 = 1 if axis == 0 else 0
        a2 = 1 if axis == 2 else 2
        q1 = x[i, a1] - p1
        q2 = x[i, a2] - p2
        rho = math.sqrt(q1 * q1 + q2 * q2)
        d = p0 - rho            # > 0 inside
        if abs(d) >= ri and hist[i, ACTIVE] == 0.0:
            if not BEYOND:
                return
            if not cohesion_near(d * d, ri, 0.0, hist[i], coef[ptype[i] - 1, wall_type - 1]):
                return
        # unit normal from the wall to the particle: towards the axis inside, away outside
        sign = -1.0 if d >= 0.0 else 1.0
        rinv = 1.0 / max(rho, 1e-300)
        n1 = sign * q1 * rinv
        n2 = sign * q2 * rinv
        nx = n1 if a1 == 0 else 0.0
        ny = n1 if a1 == 1 else (n2 if a2 == 1 else 0.0)
        nz = n2 if a2 == 2 else 0.0
    dist = max(abs(d), 1e-300)      # a centre exactly on the wall still gets a normal
    # the law inlined (14% faster walls than calling the compiled copy that the mesh walls
    # use): with the parallel loop shared by every combination (``drivers.py``) this chunk
    # compiles, in the second process, within the pair chunk's time
    res = _contact_core(nx * dist, ny * dist, nz * dist, dist * dist, ri, ri, 0.0, ri, mass[i],
                        v[i, 0], v[i, 1], v[i, 2], u0, u1, u2,
                        omega[i, 0], omega[i, 1], omega[i, 2], 0.0, 0.0, 0.0, hist[i],
                        coef[ptype[i] - 1, wall_type - 1], dt, update)
    if res.acting:
        _add_wall_contact(i, res, f, torque)


@njit(cache=True, error_model="numpy")
def _mesh_chunk(i0, i1, x, v, omega, radius, mass, ptype, cand_start, cand_tri, tris,
                tri_normal, tri_type, tri_vel_a, tri_vel_w, reach, slot_tri, slot_hist, slot_n,
                force_tri, slot_f, slot_q, coef, dt, update, f, torque):
    """Contacts of particles i0..i1-1 with triangle meshes (called by
    ``drivers.mesh_wall_forces``).

    ``cand_start``/``cand_tri``: per particle (CSR) the triangles within reach at the last
    build. The wall velocity at a point p of triangle t is A + W × p with (A, W) =
    (``tri_vel_a[t]``, ``tri_vel_w[t]``) (translation, rotation and surface velocity of its mesh).

    One surface, one contact: a sphere over a shared edge or vertex of a flat mesh finds the same
    closest point on every triangle around it, and those are merged (face before edge before
    vertex, then lowest triangle index); an edge or vertex contact is also dropped when its point
    lies on another touching triangle whose own closest point differs: then the point is no local
    minimum of the distance to the surface (a neighbour's face is closer).
    History lives in ``MAXC`` slots per particle (``slot_tri``: triangle index + 1, 0 empty); a
    contact that moves to a neighbouring triangle takes over the slot of the contact that ended,
    the one whose normal is closest to its own, so the tangential spring and the JKR neck carry
    over. ``force_tri``/``slot_f``/``slot_q`` receive each contact's triangle, force on the
    particle and contact point (mesh forces and stresses), also when the history is not updated.
    Scratch arrays are made once per chunk of particles, not per particle.
    """
    maxc = slot_tri.shape[1]
    hlen = slot_hist.shape[2]
    kt = np.empty(_KMAX, dtype=np.int64)
    kq = np.empty((_KMAX, 3))
    kd = np.empty(_KMAX)
    kf = np.empty(_KMAX, dtype=np.int64)
    nrm = np.empty((_KMAX, 3))
    keep = np.empty(_KMAX, dtype=np.bool_)
    src = np.empty(_KMAX, dtype=np.int64)
    hloc = np.empty((_KMAX, hlen))
    claimed = np.empty(maxc, dtype=np.bool_)
    out_tri = np.empty(maxc, dtype=np.int64)
    out_hist = np.empty((maxc, hlen))
    out_n = np.empty((maxc, 3))
    out_f = np.empty((maxc, 3))
    out_q = np.empty((maxc, 3))
    for i in range(i0, i1):
        c0 = cand_start[i]
        c1 = cand_start[i + 1]
        if c0 == c1 and slot_tri[i, 0] == 0:
            _fill1(force_tri[i], 0)
            continue    # slots fill from the front: no candidates and no history
        ri = radius[i]
        nk = _potential_contacts(x[i], ri, c0, c1, cand_tri, tris, reach, slot_tri[i], BEYOND,
                                 kt, kq, kd, kf)
        nk = _one_contact_per_point(x[i], ri, nk, tris, tri_normal, kt, kq, kd, kf, keep, nrm)
        _match_slots(nk, kt, nrm, slot_tri[i], slot_n[i], claimed, src)
        _fill1(out_tri, 0)
        _fill2(out_hist, 0.0)
        _fill2(out_n, 0.0)
        _fill2(out_f, 0.0)
        _fill2(out_q, 0.0)
        nout = 0
        for a in range(nk):
            h = hloc[a]
            if src[a] >= 0:
                _copy1(h, slot_hist[i, src[a]])
            else:
                _fill1(h, 0.0)
            t = kt[a]
            qx, qy, qz = kq[a, 0], kq[a, 1], kq[a, 2]
            aw = tri_vel_a[t]
            ww = tri_vel_w[t]
            d = max(kd[a], 1e-300)
            res = _wall_contact(nrm[a, 0] * d, nrm[a, 1] * d, nrm[a, 2] * d, d * d, ri, ri,
                                0.0, ri, mass[i], v[i, 0], v[i, 1], v[i, 2],
                                aw[0] + ww[1] * qz - ww[2] * qy,
                                aw[1] + ww[2] * qx - ww[0] * qz,
                                aw[2] + ww[0] * qy - ww[1] * qx,
                                omega[i, 0], omega[i, 1], omega[i, 2], 0.0, 0.0, 0.0, h,
                                coef[ptype[i] - 1, tri_type[t] - 1], dt, update)
            if not res.acting or nout == maxc:
                continue
            _add_wall_contact(i, res, f, torque)
            out_tri[nout] = t + 1
            _copy1(out_hist[nout], h)
            _copy1(out_n[nout], nrm[a])
            out_f[nout, 0], out_f[nout, 1], out_f[nout, 2] = res.fx, res.fy, res.fz
            out_q[nout, 0], out_q[nout, 1], out_q[nout, 2] = qx, qy, qz
            nout += 1
        _copy1(force_tri[i], out_tri)
        _copy2(slot_f[i], out_f)
        _copy2(slot_q[i], out_q)
        if update:
            _copy1(slot_tri[i], out_tri)
            _copy2(slot_hist[i], out_hist)
            _copy2(slot_n[i], out_n)
    return i1 - i0      # an int64 result, as the driver's call expects
