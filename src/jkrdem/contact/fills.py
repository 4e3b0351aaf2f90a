"""The built-in coefficient columns (``coefficients.py``) that each built-in sub-model's
declaration fills (its ``fill``); ``table.build_table`` calls them through the registry. A new
model would rather declare its own ``Coefficient`` columns (``declare.py``)."""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError
from . import coefficients as C

BOND_DAMPING_PROPERTIES = ("dampingNormalForceBond", "dampingTangentialForceBond",
                           "dampingNormalTorqueBond", "dampingTangentialTorqueBond")
_ON_OFF = ("off", "on")


def bond_properties(model) -> list[str]:
    """Material properties ``cohesion bond`` needs with these settings (docs/spec.md §7)."""
    names = ["radiusMultiplierBond", "normalBondStiffnessPerUnitArea",
             "tangentialBondStiffnessPerUnitArea", "createDistanceBond"]
    if not model.create_bond_always:
        names.append("tsCreateBond")
    names += ["maxSigmaBond", "maxTauBond"] if model.stress_break else ["maxDistanceBond"]
    if model.damping_bond:
        names += list(BOND_DAMPING_PROPERTIES)
    return names


def bond_needed_by(model) -> str:
    """Who needs the bond properties, for error messages."""
    settings = [f"stressBreak {_ON_OFF[model.stress_break]}",
                f"createBondAlways {_ON_OFF[model.create_bond_always]}",
                f"dampingBond {_ON_OFF[model.damping_bond]}"]
    return f"cohesion model bond ({', '.join(settings)})"


def elastic(model, materials, ntypes: int, coef: np.ndarray) -> None:
    """What every normal model shares: E*, G*, β and the on/off settings (docs/spec.md §0)."""
    who_n = f"normal model {model.normal}"
    E = materials.per_type("youngsModulus", ntypes, needed_by=who_n)
    nu = materials.per_type("poissonsRatio", ntypes, needed_by=who_n)
    e = materials.per_pair("coefficientRestitution", ntypes, needed_by=who_n)
    e_star, g_star = C.mix_moduli(E, nu)
    coef[..., C.E_STAR] = e_star
    coef[..., C.G_STAR] = g_star
    coef[..., C.GT_GN] = np.sqrt(4.0 * g_star / e_star)
    coef[..., C.BETA] = C.damping_beta(e)
    coef[..., C.TDAMP] = 1.0 if model.tangential_damping else 0.0
    coef[..., C.LIMIT_FORCE] = 1.0 if model.limit_force else 0.0
    coef[..., C.THORNTON] = 1.0 if model.friction_limit == "thornton" else 0.0
    coef[..., C.BREAK_RATIO] = C.PULLOFF_BREAK_RATIO if model.break_at == "pulloff" else 1.0


def hooke(model, materials, ntypes: int, coef: np.ndarray) -> None:
    elastic(model, materials, ntypes, coef)
    coef[..., C.V_CHAR] = materials.scalar("characteristicVelocity",
                                           needed_by=f"normal model {model.normal}")
    le = np.log(materials.per_pair("coefficientRestitution", ntypes))
    with np.errstate(divide="ignore"):
        coef[..., C.HOOKE_DAMP] = np.where(le == 0.0, 0.0, 1.0 / (1.0 + (math.pi / le) ** 2))


def adhesion(model, materials, ntypes: int) -> np.ndarray:
    """Work of adhesion w per type pair: 2·cohesionEnergyDensity (the surface energy γ of one
    surface, docs/spec.md §3) or workOfAdhesion directly; both at once is ambiguous and refused."""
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


def jkr(model, materials, ntypes: int, coef: np.ndarray) -> None:
    """w and C = sqrt(2πw/E*), w scaled by ℓ (or ℓ²) under coarse-graining (docs/spec.md §8)."""
    elastic(model, materials, ntypes, coef)
    w = adhesion(model, materials, ntypes) * materials.coarse_graining.adhesion_factor
    coef[..., C.W] = w
    coef[..., C.C_JKR] = np.sqrt(2.0 * math.pi * w / coef[..., C.E_STAR])


def friction(model, materials, ntypes: int, coef: np.ndarray) -> None:
    coef[..., C.MU] = materials.per_pair("coefficientFriction", ntypes,
                                         needed_by=f"tangential model {model.tangential}")


def rolling(model, materials, ntypes: int, coef: np.ndarray) -> None:
    coef[..., C.MU_R] = materials.per_pair("coefficientRollingFriction", ntypes,
                                           needed_by=f"rolling_friction {model.rolling}")


def sjkr(model, materials, ntypes: int, coef: np.ndarray) -> None:
    coef[..., C.COH_K] = materials.per_pair("cohesionEnergyDensity", ntypes,
                                            needed_by=f"cohesion model {model.cohesion}")
    coef[..., C.TANG_REDUCE] = 1.0 if model.tangential_reduce else 0.0


def bond(model, materials, ntypes: int, coef: np.ndarray) -> None:
    """The ``cohesion bond`` columns (docs/spec.md §7). The break distance ``B_DMAX``:
    maxDistanceBond (required with stressBreak off). With stressBreak on it is optional; without it
    the bond still breaks beyond createDistanceBond + maxSigmaBond/normalBondStiffnessPerUnitArea,
    the longest stretch the tensile-stress criterion allows, so a bond that carries no tension
    (tensionStress off) cannot outgrow the neighbour list."""
    who = bond_needed_by(model)

    def get(name):
        return materials.per_pair(name, ntypes, needed_by=who)

    coef[..., C.B_LAMBDA] = get("radiusMultiplierBond")
    coef[..., C.B_KN] = get("normalBondStiffnessPerUnitArea")
    coef[..., C.B_KT] = get("tangentialBondStiffnessPerUnitArea")
    coef[..., C.B_CREATE] = get("createDistanceBond")
    if not model.create_bond_always:
        materials.scalar("tsCreateBond", needed_by=who)
    if model.stress_break:
        coef[..., C.B_SIGMA] = get("maxSigmaBond")
        coef[..., C.B_TAU] = get("maxTauBond")
        if materials.has("maxDistanceBond"):
            coef[..., C.B_DMAX] = get("maxDistanceBond")
        else:
            kn = coef[..., C.B_KN]
            if np.any((kn <= 0.0) & (coef[..., C.B_LAMBDA] > 0.0)):
                raise InputError(f"{who}: with stressBreak on and normalBondStiffnessPerUnitArea "
                                 "0 the bond has no break distance; give maxDistanceBond",
                                 token="maxDistanceBond")
            with np.errstate(divide="ignore"):
                coef[..., C.B_DMAX] = coef[..., C.B_CREATE] + np.where(
                    kn > 0.0, coef[..., C.B_SIGMA] / kn, 0.0)
    else:
        coef[..., C.B_DMAX] = get("maxDistanceBond")
    if model.damping_bond:
        for col, name in zip((C.B_DAMP_FN, C.B_DAMP_FT, C.B_DAMP_TN, C.B_DAMP_TT),
                             BOND_DAMPING_PROPERTIES):
            coef[..., col] = get(name)
    for col, flag in ((C.B_STRESS, model.stress_break), (C.B_TENSION, model.tension_stress),
                      (C.B_COMPRESSION, model.compression_stress),
                      (C.B_SHEAR, model.shear_stress), (C.B_NTORQUE, model.normal_torque_stress),
                      (C.B_TTORQUE, model.shear_torque_stress)):
        coef[..., col] = 1.0 if flag else 0.0
