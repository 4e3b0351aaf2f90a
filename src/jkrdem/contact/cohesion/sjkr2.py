"""``cohesion sjkr2`` — the modified simplified JKR cohesion of LIGGGHTS-PUBLIC (docs/spec.md §7):

    F = k·A along n, attractive, while the spheres overlap,   A = 2π·δ·(2R*)

k = ``cohesionEnergyDensity`` [energy/length³]. Against a wall (r_j = 0 from the kernels) the
docs/spec.md is silent; we take LIGGGHTS-PUBLIC's A = 2π·r_i·δ (its cohesion_model_sjkr2 wall
branch), not 2πδ·2R* with R* = r_i, so a script ported from LIGGGHTS gets the same wall adhesion.
``tangential_reduce on``: friction sees F_n,c + F.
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
        return -c[COH_K] * 2.0 * math.pi * ri * delta
    return -c[COH_K] * 2.0 * math.pi * delta * 2.0 * R


DECLARATION = SubModel(
    "cohesion", "sjkr2", __name__, keywords=(TANGENTIAL_REDUCE,),
    properties=(Property("cohesionEnergyDensity", "peratomtypepair", units="energy/area",
                         required=True),),
    fill=fills.sjkr, summary=sjkr_summary("sjkr2"), coarse_graining=False,
    refuses=(JKR_REFUSAL,))
