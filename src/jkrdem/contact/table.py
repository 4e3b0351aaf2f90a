"""Turn a validated :class:`ContactModel` and the material properties into the coefficient
table the kernels read, checking once, up front, that every property the model needs exists."""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError
from ..core.materials import Materials
from . import coefficients as C
from .model import ContactModel


def adhesion(model: ContactModel, materials: Materials, ntypes: int) -> np.ndarray:
    """Work of adhesion w per type pair: 2·cohesionEnergyDensity (the surface energy γ of one
    surface, spec §3) or workOfAdhesion directly; both at once is ambiguous and refused."""
    has_gamma = materials.has("cohesionEnergyDensity")
    has_w = materials.has("workOfAdhesion")
    who = f"normal model {model.normal}"
    if has_gamma and has_w:
        raise InputError("both cohesionEnergyDensity and workOfAdhesion are set; give one of them "
                         f"for {who} (w = 2 x cohesionEnergyDensity)", token="workOfAdhesion")
    if has_w:
        return materials.per_pair("workOfAdhesion", ntypes, needed_by=who)
    if not has_gamma:
        raise InputError(f"missing material property 'cohesionEnergyDensity' needed by {who}; "
                         "define it with: fix ID all property/global cohesionEnergyDensity "
                         "peratomtypepair N ... (or give workOfAdhesion)",
                         token="cohesionEnergyDensity")
    return 2.0 * materials.per_pair("cohesionEnergyDensity", ntypes, needed_by=who)


def build_table(model: ContactModel, materials: Materials, ntypes: int) -> np.ndarray:
    """coef[ntypes, ntypes, NCOEF] for ``model``; raises InputError/PhysicsError on bad input."""
    materials.validate()
    who_n = f"normal model {model.normal}"
    E = materials.per_type("youngsModulus", ntypes, needed_by=who_n)
    nu = materials.per_type("poissonsRatio", ntypes, needed_by=who_n)
    e = materials.per_pair("coefficientRestitution", ntypes, needed_by=who_n)
    mu = materials.per_pair("coefficientFriction", ntypes,
                            needed_by=f"tangential model {model.tangential}")
    coef = np.zeros((ntypes, ntypes, C.NCOEF))
    e_star, g_star = C.mix_moduli(E, nu)
    coef[..., C.E_STAR] = e_star
    coef[..., C.G_STAR] = g_star
    coef[..., C.BETA] = C.damping_beta(e)
    coef[..., C.MU] = mu
    coef[..., C.TDAMP] = 1.0 if model.tangential_damping else 0.0
    coef[..., C.LIMIT_FORCE] = 1.0 if model.limit_force else 0.0
    coef[..., C.THORNTON] = 1.0 if model.friction_limit == "thornton" else 0.0
    coef[..., C.BREAK_RATIO] = C.PULLOFF_BREAK_RATIO if model.break_at == "pulloff" else 1.0
    if model.is_jkr:
        w = adhesion(model, materials, ntypes)
        coef[..., C.W] = w
        coef[..., C.C_JKR] = np.sqrt(2.0 * math.pi * w / e_star)
    if model.normal == "hooke":
        coef[..., C.V_CHAR] = materials.scalar("characteristicVelocity", needed_by=who_n)
        le = np.log(e)
        with np.errstate(divide="ignore"):
            coef[..., C.HOOKE_DAMP] = np.where(le == 0.0, 0.0, 1.0 / (1.0 + (math.pi / le) ** 2))
    return coef


def critical_overlap(coef_row: np.ndarray, R: float) -> float:
    """δ_c = (3/4)(π² w² R*/E*²)^(1/3) for one type pair and effective radius (0 without adhesion)."""
    w, es = coef_row[C.W], coef_row[C.E_STAR]
    return 0.75 * (math.pi ** 2 * w ** 2 * R / es ** 2) ** (1.0 / 3.0)


def max_reach(model: ContactModel, coef: np.ndarray, r_max: float) -> float:
    """Largest distance beyond touch at which a pair contact can persist (neighbour cutoff)."""
    if model.normal != "jkr/general" or coef.size == 0:
        return 0.0
    r_star = 0.5 * r_max   # R* grows with both radii, so two of the largest spheres bound it
    return max(coef[i, j, C.BREAK_RATIO] * critical_overlap(coef[i, j], r_star)
               for i in range(coef.shape[0]) for j in range(coef.shape[1]))
