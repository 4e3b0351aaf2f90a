"""The geometry half of the mesh-wall contacts, the same for every contact model: which
candidate triangles a sphere touches, one contact per surface point, and which history slot each
contact continues. A plain module (not composed per model combination), so it is compiled once
and cached for all of them; ``walls_template._mesh_chunk`` calls it and adds the contact law.
"""
import math

from numba import njit

from jkrdem.contact.triangle_geometry import closest_on_triangle, point_triangle_distance

_KMAX = 32      # touching triangles kept before the merge; beyond, the farthest give way


# Row copies and fills written as loops: numba's slice assignment brings its broadcasting and
# error-message machinery (string joins) into the kernel, seconds of compile time for nothing.
@njit(cache=True, inline="always")
def _copy1(dst, src):
    for k in range(dst.shape[0]):
        dst[k] = src[k]


@njit(cache=True, inline="always")
def _copy2(dst, src):
    for k in range(dst.shape[0]):
        for m in range(dst.shape[1]):
            dst[k, m] = src[k, m]


@njit(cache=True, inline="always")
def _fill1(dst, value):
    for k in range(dst.shape[0]):
        dst[k] = value


@njit(cache=True, inline="always")
def _fill2(dst, value):
    for k in range(dst.shape[0]):
        for m in range(dst.shape[1]):
            dst[k, m] = value


@njit(cache=True)
def _potential_contacts(p, ri, c0, c1, cand_tri, tris, reach, slots, beyond, kt, kq, kd, kf):
    """Candidates touching now, or held beyond touch (JKR neck) by a slot of their triangle, or
    within reach when the model acts beyond contact (``beyond``: its hook decides)."""
    nk = 0
    for k in range(c0, c1):
        t = cand_tri[k]
        qx, qy, qz, feat = closest_on_triangle(p[0], p[1], p[2], tris[t])
        d = math.sqrt((p[0] - qx) ** 2 + (p[1] - qy) ** 2 + (p[2] - qz) ** 2)
        if d >= ri:
            if d >= ri + reach:
                continue
            held = False
            for s in range(slots.shape[0]):
                if slots[s] == t + 1:
                    held = True
            if not (held or beyond):
                continue
        k = nk
        if nk == kt.shape[0]:     # full (a vertex shared by many triangles): keep the closest
            k = 0
            for m in range(1, nk):
                if kd[m] > kd[k]:
                    k = m
            if d >= kd[k]:
                continue
        else:
            nk += 1
        kt[k] = t
        kq[k, 0], kq[k, 1], kq[k, 2] = qx, qy, qz
        kd[k] = d
        kf[k] = feat
    return nk


@njit(cache=True)
def _one_contact_per_point(p, ri, nk, tris, tri_normal, kt, kq, kd, kf, keep, nrm):
    """Merge contacts at the same surface point and drop edge/vertex contacts shadowed by a
    closer triangle that contains their point; compacts the arrays and fills unit normals."""
    tol = 1e-9 * ri
    for a in range(nk):
        keep[a] = True
        for b in range(nk):
            if a == b:
                continue
            same = (abs(kq[a, 0] - kq[b, 0]) <= tol and abs(kq[a, 1] - kq[b, 1]) <= tol
                    and abs(kq[a, 2] - kq[b, 2]) <= tol)
            if same:
                if kf[b] < kf[a] or (kf[b] == kf[a] and kt[b] < kt[a]):
                    keep[a] = False
                    break
            # q_a on triangle b means b's own closest point is at least as close (up to rounding),
            # so q_a is no local minimum of the distance to the surface: not a contact
            elif (kf[a] > 0 and kd[b] <= kd[a] + tol
                  and point_triangle_distance(kq[a, 0], kq[a, 1], kq[a, 2], tris[kt[b]]) <= tol):
                keep[a] = False
                break
    m = 0
    for a in range(nk):
        if not keep[a]:
            continue
        kt[m] = kt[a]
        _copy1(kq[m], kq[a])
        kd[m] = kd[a]
        kf[m] = kf[a]
        d = kd[m]
        if d > 1e-300:
            inv = 1.0 / d
            nrm[m, 0] = (p[0] - kq[m, 0]) * inv
            nrm[m, 1] = (p[1] - kq[m, 1]) * inv
            nrm[m, 2] = (p[2] - kq[m, 2]) * inv
        else:   # centre exactly on the surface: the face normal
            _copy1(nrm[m], tri_normal[kt[m]])
        m += 1
    return m


@njit(cache=True)
def _match_slots(nk, kt, nrm, slots, slot_n, claimed, src):
    """``src[a]``: the history slot contact ``a`` continues (-1: a new contact). The slot of the
    same triangle first; else an ended contact whose normal is within 60° of this one's (the
    sphere rolled onto a neighbouring triangle of the same surface)."""
    maxc = slots.shape[0]
    _fill1(claimed, False)
    for a in range(nk):
        src[a] = -1
        for s in range(maxc):
            if slots[s] == kt[a] + 1 and not claimed[s]:
                src[a] = s
                claimed[s] = True
                break
    for a in range(nk):
        if src[a] >= 0:
            continue
        best_dot = 0.5
        for s in range(maxc):
            if slots[s] > 0 and not claimed[s]:
                dot = slot_n[s, 0] * nrm[a, 0] + slot_n[s, 1] * nrm[a, 1] + slot_n[s, 2] * nrm[a, 2]
                if dot > best_dot:
                    best_dot = dot
                    src[a] = s
        if src[a] >= 0:
            claimed[src[a]] = True
