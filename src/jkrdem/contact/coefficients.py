"""Per-type-pair coefficient table handed to every contact kernel (docs/spec.md §0).

The kernels receive one float64 array ``coef[type_i - 1, type_j - 1, column]``; the columns
below are compile-time constants shared by all sub-models. Mixing (E*, G*) and the damping
constant β are computed once here, never per contact.
"""
from __future__ import annotations

import math

import numpy as np

E_STAR = 0          # effective Young's modulus, 1/E* = (1-ν_i²)/E_i + (1-ν_j²)/E_j
G_STAR = 1          # effective shear modulus, 1/G* = 2(2-ν_i)(1+ν_i)/E_i + 2(2-ν_j)(1+ν_j)/E_j
BETA = 2            # β = ln e / sqrt(ln² e + π²) (≤ 0)
MU = 3              # coefficientFriction
W = 4               # work of adhesion w = 2γ (γ = cohesionEnergyDensity)
C_JKR = 5           # sqrt(2π w / E*): the JKR overlap is δ = a²/R* − C·sqrt(a)
TDAMP = 6           # 1.0 with tangential_damping on, else 0.0
LIMIT_FORCE = 7     # 1.0 with limitForce on
THORNTON = 8        # 1.0 with frictionLimit thornton
BREAK_RATIO = 9     # contact breaks at δ = −BREAK_RATIO·δ_c (jkr/general): 1 or 0.48075
V_CHAR = 10         # characteristicVelocity (hooke)
HOOKE_DAMP = 11     # 1/(1 + (π/ln e)²), 0 for e = 1 (hooke)
MU_R = 12           # coefficientRollingFriction μ_r (rolling_friction cdt|epsd2, docs/spec.md §6)
COH_K = 13          # cohesion sjkr|sjkr2: cohesionEnergyDensity k, energy/length³ (docs/spec.md §7)
TANG_REDUCE = 14    # 1.0 with tangential_reduce on: friction sees the sjkr force too
DISABLE_N = 15      # 1.0 with disableNormalWhenBonded on
DISABLE_T = 16      # 1.0 with disableTangentialWhenBonded on
# cohesion bond (docs/spec.md §7); the bond kernels read these only when the model has a bond
B_LAMBDA = 17       # radiusMultiplierBond λ: r_b = λ·min(r_i, r_j); 0 = this type pair never bonds
B_KN = 18           # normalBondStiffnessPerUnitArea
B_KT = 19           # tangentialBondStiffnessPerUnitArea
B_DMAX = 20         # centre distance beyond which the bond breaks (maxDistanceBond, see table.py)
B_SIGMA = 21        # maxSigmaBond (stressBreak on)
B_TAU = 22          # maxTauBond (stressBreak on)
B_CREATE = 23       # createDistanceBond: bonds form between centres closer than this
B_DAMP_FN = 24      # dampingNormalForceBond α (0 with dampingBond off)
B_DAMP_FT = 25      # dampingTangentialForceBond
B_DAMP_TN = 26      # dampingNormalTorqueBond
B_DAMP_TT = 27      # dampingTangentialTorqueBond
B_STRESS = 28       # 1.0 with stressBreak on
B_TENSION = 29      # tensionStress on: the bond carries tension
B_COMPRESSION = 30  # compressionStress on: the bond carries compression
B_SHEAR = 31        # shearStress on: the bond carries shear force
B_NTORQUE = 32      # normalTorqueStress on: the bond carries a twisting moment
B_TTORQUE = 33      # shearTorqueStress on: the bond carries a bending moment
GT_GN = 34          # sqrt(S_t/S_n) = sqrt(4G*/E*): the tangential dashpot from the normal one
NCOEF = 35

SQRT_5_6 = math.sqrt(5.0 / 6.0)
# δ/δ_c at the maximum tension of the JKR curve (a/a0 = 2^(-2/3)), from the universal relation
# δ/δ_c = (â² − (2/3)â^(1/2)) / κ with κ = (3/4)(4/81)^(1/3)
_KAPPA = 0.75 * (4.0 / 81.0) ** (1.0 / 3.0)
PULLOFF_BREAK_RATIO = -(2.0 ** (-4.0 / 3.0) - (2.0 / 3.0) * 2.0 ** (-1.0 / 3.0)) / _KAPPA


def damping_beta(e: np.ndarray) -> np.ndarray:
    """β = ln(e)/sqrt(ln²(e) + π²); β = 0 for e = 1 (no damping)."""
    le = np.log(e)
    return le / np.sqrt(le * le + math.pi ** 2)


def mix_moduli(E: np.ndarray, nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(E*, G*) for every type pair from per-type E and ν (docs/spec.md §0)."""
    e_term = (1.0 - nu ** 2) / E
    g_term = 2.0 * (2.0 - nu) * (1.0 + nu) / E
    return 1.0 / (e_term[:, None] + e_term[None, :]), 1.0 / (g_term[:, None] + g_term[None, :])
