"""Closest point of a triangle to a point, shared by the mesh contact kernel and the triangle
candidate search (in contact/ so the composer's source hash covers it: the composed kernels
inline it)."""
import math

from numba import njit


@njit(cache=True, inline="always")
def closest_on_triangle(px, py, pz, tri):
    """Closest point of triangle ``tri`` (3×3 corners) to p and which feature it lies on:
    0 face, 1 edge, 2 vertex (Ericson, Real-Time Collision Detection §5.1.5, by Voronoi
    regions, so the feature is decided exactly rather than by a tolerance)."""
    ax, ay, az = tri[0, 0], tri[0, 1], tri[0, 2]
    abx, aby, abz = tri[1, 0] - ax, tri[1, 1] - ay, tri[1, 2] - az
    acx, acy, acz = tri[2, 0] - ax, tri[2, 1] - ay, tri[2, 2] - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return ax, ay, az, 2
    bpx, bpy, bpz = px - tri[1, 0], py - tri[1, 1], pz - tri[1, 2]
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return tri[1, 0], tri[1, 1], tri[1, 2], 2
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        t = d1 / (d1 - d3)
        return ax + t * abx, ay + t * aby, az + t * abz, 1
    cpx, cpy, cpz = px - tri[2, 0], py - tri[2, 1], pz - tri[2, 2]
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return tri[2, 0], tri[2, 1], tri[2, 2], 2
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        t = d2 / (d2 - d6)
        return ax + t * acx, ay + t * acy, az + t * acz, 1
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        bx, by, bz = tri[1, 0], tri[1, 1], tri[1, 2]
        return (bx + t * (tri[2, 0] - bx), by + t * (tri[2, 1] - by), bz + t * (tri[2, 2] - bz), 1)
    denom = 1.0 / (va + vb + vc)
    v_ = vb * denom
    w_ = vc * denom
    return (ax + abx * v_ + acx * w_, ay + aby * v_ + acy * w_, az + abz * v_ + acz * w_, 0)


@njit(cache=True)
def point_triangle_distance(px, py, pz, tri):
    qx, qy, qz, _ = closest_on_triangle(px, py, pz, tri)
    return math.sqrt((px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2)
