"""Per-type-pair coefficient table handed to every contact kernel (spec §0).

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
NCOEF = 12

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
    """(E*, G*) for every type pair from per-type E and ν (spec §0)."""
    e_term = (1.0 - nu ** 2) / E
    g_term = 2.0 * (2.0 - nu) * (1.0 + nu) / E
    return 1.0 / (e_term[:, None] + e_term[None, :]), 1.0 / (g_term[:, None] + g_term[None, :])
