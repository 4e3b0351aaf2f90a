"""``cohesion sjkr`` — simplified JKR cohesion of LIGGGHTS-PUBLIC (docs/spec.md §7):

    F = k·A along n, attractive, while the spheres overlap (nothing once apart)

with k = ``cohesionEnergyDensity`` in energy/length³ (J/m³ in SI; not the JKR surface energy)
and A the area of the sphere–sphere intersection circle at centre distance d
(http://mathworld.wolfram.com/Sphere-SphereIntersection.html):

    A = −(π/4)·(d − r_i − r_j)(d + r_i − r_j)(d − r_i + r_j)(d + r_i + r_j)/d²

Against a wall (the kernels pass r_j = 0, R* = r_i; d = distance from the centre to the wall)
A = π(r_i² − d²), the circle where the wall cuts the sphere.
With ``tangential_reduce on`` friction sees F_n,c + F (the core adds it, ``TANG_REDUCE``).
"""
import math

from numba import njit

from ..coefficients import COH_K
from .. import fills
from ..declare import Property, SubModel
from . import JKR_REFUSAL, TANGENTIAL_REDUCE, sjkr_summary
from ._nobond import BEYOND, bond, near, surface_force  # noqa: F401

COHESION = True
BOND = False


@njit(cache=True, inline="always")
def force(delta, r, ri, rj, R, c, h, update):
    if rj == 0.0:
        area = math.pi * (ri * ri - r * r)
    else:
        area = -0.25 * math.pi * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)
                                  / (r * r))
    return -c[COH_K] * area


DECLARATION = SubModel(
    "cohesion", "sjkr", __name__, keywords=(TANGENTIAL_REDUCE,),
    properties=(Property("cohesionEnergyDensity", "peratomtypepair", units="energy/area",
                         required=True),),
    fill=fills.sjkr, summary=sjkr_summary("sjkr"), coarse_graining=False,
    refuses=(JKR_REFUSAL,))
