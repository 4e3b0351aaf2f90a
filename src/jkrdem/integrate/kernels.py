"""Velocity Verlet for translation and rotation (LIGGGHTS/LAMMPS ``fix nve/sphere``) and the
per-step checks, as numba kernels over flat arrays. Solid spheres: I = (2/5) m r²."""
import math

import numba
import numpy as np
from numba import njit, prange

from ..neighbor.cells import must_rebuild


def warm(kernel, args) -> None:
    """Load ``kernel`` for these arguments' types now (from the disk cache, or compile it), so
    that a run's set-up, not its first step, pays for it (~10 ms per cached kernel). A kernel
    loaded already is left alone (typing the arguments alone takes ~0.1 ms)."""
    if kernel.overloads:
        return
    try:
        kernel.compile(tuple(numba.typeof(a) for a in args))
    except Exception:       # numba internals changed: the first call compiles it instead
        pass


# the integrators divide by masses and radii, which are validated positive: numpy's error
# model drops numba's per-division zero test (and its exception path) from the loops
@njit(cache=True, parallel=True, error_model="numpy")
def initial_integrate(x, v, omega, f, torque, mass, radius, mask, groupbit, dt):
    """Half kick of v and ω, then drift of x."""
    half = 0.5 * dt
    for i in prange(x.shape[0]):
        if mask[i] & groupbit == 0:
            continue
        a = half / mass[i]
        b = half / (0.4 * mass[i] * radius[i] * radius[i])
        for d in range(3):
            v[i, d] += a * f[i, d]
            omega[i, d] += b * torque[i, d]
            x[i, d] += dt * v[i, d]


@njit(cache=True, parallel=True, error_model="numpy")
def final_integrate(v, omega, f, torque, mass, radius, mask, groupbit, dt):
    half = 0.5 * dt
    for i in prange(v.shape[0]):
        if mask[i] & groupbit == 0:
            continue
        a = half / mass[i]
        b = half / (0.4 * mass[i] * radius[i] * radius[i])
        for d in range(3):
            v[i, d] += a * f[i, d]
            omega[i, d] += b * torque[i, d]


@njit(cache=True, parallel=True)
def add_gravity(f, mass, mask, groupbit, g):
    for i in prange(f.shape[0]):
        if mask[i] & groupbit == 0:
            continue
        m = mass[i]
        f[i, 0] += m * g[0]
        f[i, 1] += m * g[1]
        f[i, 2] += m * g[2]


@njit(cache=True, parallel=True)
def first_bad(x, v, omega, lo, hi, fixed):
    """Index of the first particle with a non-finite value or outside a fixed boundary,
    and why (1: not finite, 2: outside); (-1, 0) when all is well. The parallel pass only
    finds whether and where; the reason is read for that one particle."""
    n = x.shape[0]
    first = n
    for i in prange(n):
        ok = True
        for d in range(3):
            if not (math.isfinite(x[i, d]) and math.isfinite(v[i, d])
                    and math.isfinite(omega[i, d])):
                ok = False
            elif fixed[d] and (x[i, d] < lo[d] or x[i, d] > hi[d]):
                ok = False
        if not ok:
            first = min(first, i)
    if first == n:
        return -1, 0
    for d in range(3):
        if not (math.isfinite(x[first, d]) and math.isfinite(v[first, d])
                and math.isfinite(omega[first, d])):
            return first, 1
    return first, 2


@njit(cache=True)
def column_bounds(x):
    """Per-column min and max of an (n, 3) array in one pass: numpy's axis-0 reductions of so
    narrow an array cost ~25 ns an element (1.5 ms for 20k particles at every list build of a
    pour); this ~1 ns. Exact, as min and max are; n must be > 0."""
    lo = x[0].copy()
    hi = x[0].copy()
    for i in range(1, x.shape[0]):
        for d in range(3):
            value = x[i, d]
            if value < lo[d]:
                lo[d] = value
            elif value > hi[d]:
                hi[d] = value
    return lo, hi


@njit(cache=True, parallel=True)
def max_speed(v):
    best = 0.0
    for i in prange(v.shape[0]):
        s = v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2]
        best = max(best, s)
    return math.sqrt(best)


# -- fused passes (integrate/plan.py decides when they apply) --------------------------------
@njit(cache=True, parallel=True, error_model="numpy")
def initial_integrate_check(x, v, omega, f, torque, mass, radius, mask, groupbit, dt, x_ref,
                            skin_sq, relative, lo, hi, ref_lo, ref_hi, kick, g, gbit, stats,
                            start, stop, accumulate):
    """``initial_integrate``, the neighbour-list displacement test and the state check in one
    pass; with ``kick``, the last step's ``final_integrate_gravity`` (``g``, ``gbit``) first,
    particle by particle (the step loop deferred it: ``integrate/plan.py``), with the same
    operations in the same order, so the numbers are those of two passes. Returns (the list must be rebuilt, ``neighbor.cells.must_rebuild``, for the
    displacements since ``x_ref``, the places at the last build; 1 if some particle may be
    non-finite or outside [lo, hi] (±inf on open axes), else 0).

    The check costs no comparison per particle: a non-finite value turns the sum of
    ``s * 0`` into NaN, and every position lies in [ref_lo + min u, ref_hi + max u], the box
    of the places at the last build (``ref_lo``, ``ref_hi``, padded outwards) widened by the
    range of the displacements u that the rebuild test tracks anyway. Only when that box
    reaches beyond [lo, hi] must ``first_bad`` look at each particle.

    ``stats`` gets |u|²max and the box of the u (min x, y, z, max x, y, z): over MPI ranks the
    test is made on their reduction (``Domain.needs_rebuild``).

    Only rows ``start .. stop - 1`` move; with ``accumulate`` the displacement statistics and
    the rebuild test cover those already in ``stats`` too (an MPI rank drifts its rows in two
    parts: ``NVESphere._drift_around_border``), and the state check covers this part."""
    half = 0.5 * dt
    dmax = 0.0
    l0 = l1 = l2 = np.inf
    h0 = h1 = h2 = -np.inf
    if accumulate:
        dmax = stats[0]
        l0, l1, l2 = stats[1], stats[2], stats[3]
        h0, h1, h2 = stats[4], stats[5], stats[6]
    nan_sum = 0.0
    g0, g1, g2 = g[0], g[1], g[2]
    for i in prange(start, stop):
        m = mass[i]
        a = half / m if mask[i] & groupbit != 0 else 0.0
        b = 2.5 * a / (radius[i] * radius[i])
        f0, f1, f2 = f[i, 0], f[i, 1], f[i, 2]
        v0, v1, v2 = v[i, 0], v[i, 1], v[i, 2]
        w0, w1, w2 = omega[i, 0], omega[i, 1], omega[i, 2]
        t0, t1, t2 = torque[i, 0], torque[i, 1], torque[i, 2]
        if kick:
            if gbit != 0:
                gm = m if mask[i] & gbit != 0 else 0.0
                f0 = f0 + gm * g0
                f1 = f1 + gm * g1
                f2 = f2 + gm * g2
                f[i, 0] = f0
                f[i, 1] = f1
                f[i, 2] = f2
        for _ in range(2 if kick else 1):   # the deferred half kick, then this step's
            v0 += a * f0
            v1 += a * f1
            v2 += a * f2
            w0 += b * t0
            w1 += b * t1
            w2 += b * t2
        v[i, 0] = v0
        v[i, 1] = v1
        v[i, 2] = v2
        omega[i, 0] = w0
        omega[i, 1] = w1
        omega[i, 2] = w2
        step = dt if a != 0.0 else 0.0
        x0 = x[i, 0] + step * v0
        x1 = x[i, 1] + step * v1
        x2 = x[i, 2] + step * v2
        x[i, 0] = x0
        x[i, 1] = x1
        x[i, 2] = x2
        d0 = x0 - x_ref[i, 0]
        d1 = x1 - x_ref[i, 1]
        d2 = x2 - x_ref[i, 2]
        # min/max calls: numba's parallel loop recognises reductions only in that form
        dmax = max(dmax, d0 * d0 + d1 * d1 + d2 * d2)
        l0 = min(l0, d0)
        l1 = min(l1, d1)
        l2 = min(l2, d2)
        h0 = max(h0, d0)
        h1 = max(h1, d1)
        h2 = max(h2, d2)
        nan_sum += (((x0 + x1) + (x2 + v0)) + ((v1 + v2) + (w0 + w1)) + w2) * 0.0
    stats[0] = dmax
    stats[1], stats[2], stats[3] = l0, l1, l2
    stats[4], stats[5], stats[6] = h0, h1, h2
    if stop <= start and not accumulate:
        return False, 0
    spread = (h0 - l0) ** 2 + (h1 - l1) ** 2 + (h2 - l2) ** 2
    inside = (nan_sum == 0.0 and ref_lo[0] + l0 >= lo[0] and ref_lo[1] + l1 >= lo[1]
              and ref_lo[2] + l2 >= lo[2] and ref_hi[0] + h0 <= hi[0]
              and ref_hi[1] + h1 <= hi[1] and ref_hi[2] + h2 <= hi[2])
    return must_rebuild(dmax, spread, skin_sq, relative), 0 if inside else 1


@njit(cache=True, parallel=True, error_model="numpy")
def final_integrate_gravity(v, omega, f, torque, mass, radius, mask, groupbit, dt, g, gbit):
    """Gravity m·g on the particles of ``gbit`` (added to f, as ``fix gravity`` would have)
    and ``final_integrate`` of ``groupbit`` in one pass."""
    half = 0.5 * dt
    g0, g1, g2 = g[0], g[1], g[2]
    for i in prange(v.shape[0]):
        m = mass[i]
        gm = m if mask[i] & gbit != 0 else 0.0
        a = half / m if mask[i] & groupbit != 0 else 0.0
        b = 2.5 * a / (radius[i] * radius[i])
        f0 = f[i, 0] + gm * g0
        f1 = f[i, 1] + gm * g1
        f2 = f[i, 2] + gm * g2
        f[i, 0] = f0
        f[i, 1] = f1
        f[i, 2] = f2
        v[i, 0] += a * f0
        v[i, 1] += a * f1
        v[i, 2] += a * f2
        omega[i, 0] += b * torque[i, 0]
        omega[i, 1] += b * torque[i, 1]
        omega[i, 2] += b * torque[i, 2]
