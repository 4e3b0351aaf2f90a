"""Turn a validated :class:`ContactModel` and the material properties into the coefficient
table the kernels read, checking once, up front, that every property the model needs exists.

Coarse-graining (spec §8) enters here, through ``Materials.coarse_graining`` (set by
``Simulation.set_coarse_graining``), so pairs and walls get the same scaled table: the JKR work
of adhesion is multiplied by ℓ (or ℓ² with ``adhesion_scaling quadratic``); models with no known
scaling follow ``model_check``."""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError
from ..core.materials import Materials
from . import coefficients as C
from .model import BOND_DAMPING_PROPERTIES, ContactModel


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
    coef[..., C.GT_GN] = np.sqrt(4.0 * g_star / e_star)
    coef[..., C.BETA] = C.damping_beta(e)
    coef[..., C.MU] = mu
    coef[..., C.TDAMP] = 1.0 if model.tangential_damping else 0.0
    coef[..., C.LIMIT_FORCE] = 1.0 if model.limit_force else 0.0
    coef[..., C.THORNTON] = 1.0 if model.friction_limit == "thornton" else 0.0
    coef[..., C.BREAK_RATIO] = C.PULLOFF_BREAK_RATIO if model.break_at == "pulloff" else 1.0
    check_coarse_graining(model, materials)
    if model.is_jkr:
        w = adhesion(model, materials, ntypes) * materials.coarse_graining ** \
            materials.adhesion_cg_power
        coef[..., C.W] = w
        coef[..., C.C_JKR] = np.sqrt(2.0 * math.pi * w / e_star)
    if model.normal == "hooke":
        coef[..., C.V_CHAR] = materials.scalar("characteristicVelocity", needed_by=who_n)
        le = np.log(e)
        with np.errstate(divide="ignore"):
            coef[..., C.HOOKE_DAMP] = np.where(le == 0.0, 0.0, 1.0 / (1.0 + (math.pi / le) ** 2))
    if model.rolling != "off":
        coef[..., C.MU_R] = materials.per_pair("coefficientRollingFriction", ntypes,
                                               needed_by=f"rolling_friction {model.rolling}")
    if model.cohesion in ("sjkr", "sjkr2"):
        coef[..., C.COH_K] = materials.per_pair("cohesionEnergyDensity", ntypes,
                                                needed_by=f"cohesion model {model.cohesion}")
        coef[..., C.TANG_REDUCE] = 1.0 if model.tangential_reduce else 0.0
    coef[..., C.DISABLE_N] = 1.0 if model.disable_normal_when_bonded else 0.0
    coef[..., C.DISABLE_T] = 1.0 if model.disable_tangential_when_bonded else 0.0
    if model.cohesion == "bond":
        _bond_columns(model, materials, ntypes, coef)
    return coef


def _bond_columns(model: ContactModel, materials: Materials, ntypes: int,
                  coef: np.ndarray) -> None:
    """The ``cohesion bond`` columns (spec §7). The break distance ``B_DMAX``: maxDistanceBond
    (required with stressBreak off). With stressBreak on it is optional; without it the bond
    still breaks beyond createDistanceBond + maxSigmaBond/normalBondStiffnessPerUnitArea, the
    longest stretch the tensile-stress criterion allows, so a bond that carries no tension
    (tensionStress off) cannot outgrow the neighbour list."""
    who = model.bond_needed_by()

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


def coarse_graining_issues(model: ContactModel) -> list[str]:
    """The parts of ``model`` with no known coarse-graining scaling (spec §8: rolling friction
    and bonds; sjkr too, whose k·A grows as ℓ² like LIGGGHTS, which refuses it as well)."""
    issues = []
    if model.rolling != "off":
        issues.append(f"rolling_friction {model.rolling}")
    if model.cohesion != "off":
        issues.append(f"cohesion {model.cohesion}")
    return issues


def check_coarse_graining(model: ContactModel, materials: Materials) -> None:
    """``model_check error`` (the default): refuse models without a known scaling when ℓ ≠ 1.
    (``warn`` is said by the pair interaction, which can log; ``off`` says nothing.)"""
    cg = materials.coarse_graining
    issues = coarse_graining_issues(model)
    if cg == 1.0 or not issues or materials.cg_model_check != "error":
        return
    raise InputError(f"coarsegraining {cg:g}: {' and '.join(issues)} of 'model {model.normal}' "
                     "has no known coarse-graining scaling; add 'model_check warn' (or off) to "
                     "the coarsegraining command to run it anyway", token=issues[0].split()[-1],
                     suggestion="")


def critical_overlap(coef_row: np.ndarray, R: float) -> float:
    """δ_c = (3/4)(π² w² R*/E*²)^(1/3) for one type pair and effective radius (0 without adhesion)."""
    w, es = coef_row[C.W], coef_row[C.E_STAR]
    return 0.75 * (math.pi ** 2 * w ** 2 * R / es ** 2) ** (1.0 / 3.0)


def max_reach(model: ContactModel, coef: np.ndarray, r_max: float,
              r_min: float | None = None) -> float:
    """Largest distance beyond touch at which a pair interaction can persist (neighbour cutoff):
    the JKR neck of jkr/general, and for ``cohesion bond`` the larger of the creation and the
    break distance less the smallest touching distance 2·r_min (the list holds pairs closer
    than r_i + r_j + reach + skin)."""
    reach = 0.0
    if coef.size == 0:
        return reach
    pairs = [(i, j) for i in range(coef.shape[0]) for j in range(coef.shape[1])]
    if model.normal == "jkr/general":
        r_star = 0.5 * r_max   # R* grows with both radii, so two of the largest spheres bound it
        reach = max(coef[i, j, C.BREAK_RATIO] * critical_overlap(coef[i, j], r_star)
                    for i, j in pairs)
    if model.cohesion == "bond":
        touch = 0.0 if r_min is None else 2.0 * r_min   # unknown radii: the safe bound
        bond = max((max(coef[i, j, C.B_CREATE], coef[i, j, C.B_DMAX]) - touch
                    for i, j in pairs if coef[i, j, C.B_LAMBDA] > 0.0), default=0.0)
        reach = max(reach, bond)
    return reach
