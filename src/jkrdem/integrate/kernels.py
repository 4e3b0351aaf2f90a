"""Velocity Verlet for translation and rotation (LIGGGHTS/LAMMPS ``fix nve/sphere``) and the
per-step checks, as numba kernels over flat arrays. Solid spheres: I = (2/5) m r²."""
import math

from numba import njit, prange


@njit(cache=True, parallel=True)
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


@njit(cache=True, parallel=True)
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
def reduce_buffers(fbuf, tbuf, f, torque):
    """f, torque = sum over chunks (overwrites)."""
    for i in prange(f.shape[0]):
        for d in range(3):
            sf = 0.0
            st = 0.0
            for ch in range(fbuf.shape[0]):
                sf += fbuf[ch, i, d]
                st += tbuf[ch, i, d]
            f[i, d] = sf
            torque[i, d] = st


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


@njit(cache=True, parallel=True)
def max_speed(v):
    best = 0.0
    for i in prange(v.shape[0]):
        s = v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2]
        best = max(best, s)
    return math.sqrt(best)
