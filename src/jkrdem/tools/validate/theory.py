"""The closed forms the validation cases (and the test suite, through tests/helpers.py) compare
the engine with. Written out from docs/spec.md and the textbook sources, independently of the
engine's own kernels: nothing here imports from ``jkrdem.contact``."""
from __future__ import annotations

import math

import numpy as np

HERTZ_TIME = 2.9432      # t_c = 2.9432 δ_max/v = (2 δ_max/v) ∫_0^1 dx/sqrt(1 − x^(5/2))
JKR_LOSS = 0.93550       # energy lost per JKR impact, in F_c·δ_c (docs/spec.md §4)
PULLOFF_RATIO = 0.480750  # δ/δ_c at the maximum tension F = −F_c (docs/spec.md §4)


def e_star(E1: float, nu1: float, E2: float, nu2: float) -> float:
    """1/E* = (1−ν_i²)/E_i + (1−ν_j²)/E_j (docs/spec.md §0)."""
    return 1.0 / ((1 - nu1 ** 2) / E1 + (1 - nu2 ** 2) / E2)


def g_star(E1: float, nu1: float, E2: float, nu2: float) -> float:
    """1/G* = 2(2−ν_i)(1+ν_i)/E_i + 2(2−ν_j)(1+ν_j)/E_j (docs/spec.md §0)."""
    return 1.0 / (2 * (2 - nu1) * (1 + nu1) / E1 + 2 * (2 - nu2) * (1 + nu2) / E2)


def sphere_mass(r: float, rho: float) -> float:
    return rho * 4.0 / 3.0 * math.pi * r ** 3


# -- JKR (docs/spec.md §3, §4) ----------------------------------------------------------------
class JKRTheory:
    """Universal JKR curve for work of adhesion w, E* and R*, parametrised by â = a/a_0:
    δ = a²/R* − sqrt(2π w a/E*), F = 4E*a³/(3R*) − sqrt(8π w E* a³) (positive = repulsive),
    a_0 = (9π w R*²/(2E*))^(1/3), F_c = 1.5π w R*, δ_c = (3/4)(π² w² R*/E*²)^(1/3)."""

    def __init__(self, w: float, Es: float, R: float):
        self.w, self.Es, self.R = w, Es, R
        self.a0 = (9 * math.pi * w * R ** 2 / (2 * Es)) ** (1 / 3)
        self.Fc = 1.5 * math.pi * w * R
        self.delta_c = 0.75 * (math.pi ** 2 * w ** 2 * R / Es ** 2) ** (1 / 3)

    def delta(self, a_hat):
        a = np.asarray(a_hat) * self.a0
        return a ** 2 / self.R - np.sqrt(2 * math.pi * self.w * a / self.Es)

    def force(self, a_hat):
        a = np.asarray(a_hat) * self.a0
        return 4 * self.Es * a ** 3 / (3 * self.R) - np.sqrt(8 * math.pi * self.w * self.Es * a ** 3)

    def a_hat_of_delta(self, delta):
        """Invert δ(â) on the stable branch by bisection (independent of the engine's Newton)."""
        lo, hi = 6 ** (-2 / 3), 1.0
        while self.delta(hi) < delta:
            hi *= 2
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.delta(mid) < delta else (lo, mid)
        return 0.5 * (lo + hi)

    def force_of_delta(self, delta) -> np.ndarray:
        """F on the stable branch at each overlap (δ ≥ −δ_c)."""
        return np.array([float(self.force(self.a_hat_of_delta(d))) for d in np.atleast_1d(delta)])

    def sticking_velocity(self, m_star: float) -> float:
        """v_s = sqrt(2W/m*), W = 0.93550 F_c δ_c the energy one impact loses (docs/spec.md §4)."""
        return math.sqrt(2 * JKR_LOSS * self.Fc * self.delta_c / m_star)


def jkr_restitution(v, v_s: float) -> np.ndarray:
    """e(v) = sqrt(1 − (v_s/v)²) above the sticking velocity, 0 below (docs/spec.md §4)."""
    v = np.asarray(v, dtype=float)
    return np.sqrt(np.clip(1 - (v_s / v) ** 2, 0.0, None))


# -- Hertz (docs/spec.md §1) ------------------------------------------------------------------
def hertz_delta_max(v: float, Es: float, R: float, m: float) -> float:
    """Largest overlap of an undamped Hertz impact: δ_max = (15 m* v²/(16 E* sqrt(R*)))^(2/5)."""
    return (15.0 * m * v ** 2 / (16.0 * Es * math.sqrt(R))) ** 0.4


def hertz_contact_time(v: float, Es: float, R: float, m: float) -> float:
    """t_c = 2.9432 δ_max/v (Johnson 1985, §11.4)."""
    return HERTZ_TIME * hertz_delta_max(v, Es, R, m) / v


def hertz_force(delta: float, Es: float, R: float) -> float:
    """Elastic Hertz force k_n δ = (4/3) E* sqrt(R* δ) δ."""
    return 4.0 / 3.0 * Es * math.sqrt(R * delta) * delta


# -- oblique impact, rigid-body limit (Maw, Barber & Fawcett 1976; Thornton et al. 2013) ------
def oblique_gross_sliding(psi1):
    """Sphere (I = 2/5 m r²) on a flat, sliding throughout the contact: the tangential impulse
    is μ J_n, so with Ψ = 2 v_t,contact/(μ(1+e) v_n) the rebound is Ψ2 = Ψ1 − 7 and the spin
    2 r ω/(μ(1+e) v_n) = 5. Exact when sliding lasts the whole contact, which rigid-body
    mechanics allows for Ψ1 ≥ 7 = 2(1 + m r²/I)."""
    psi1 = np.asarray(psi1, dtype=float)
    return psi1 - 7.0, np.full_like(psi1, 5.0)


# -- rolling (docs/spec.md §6) -----------------------------------------------------------------
def cdt_deceleration(mu_r: float, g: float, m: float, inertia: float, r: float,
                     lever: float) -> float:
    """Sphere rolling on a plane under cdt: m a = F, I a/ℓ = −F ℓ − μ_r m g r, so
    a = −μ_r m g r ℓ/(I + m ℓ²) (≈ −(5/7) μ_r g)."""
    return -mu_r * m * g * r * lever / (inertia + m * lever ** 2)


def epsd2_roll_acceleration(theta: float, mu_r: float, g: float, m: float, inertia: float,
                            r: float, lever: float) -> float:
    """Sphere on a slope θ with the epsd2 torque at its cap μ_r r m g cosθ:
    a = g (sinθ − μ_r cosθ r/ℓ)/(1 + I/(m ℓ²)); it holds while tanθ ≤ μ_r r/ℓ."""
    return g * (math.sin(theta) - mu_r * math.cos(theta) * r / lever) / (
        1 + inertia / (m * lever ** 2))


# -- bond beam (docs/spec.md §7) ---------------------------------------------------------------
def bond_section(r_b: float) -> tuple[float, float, float]:
    """(A, I, J) = (π r_b², π r_b⁴/4, π r_b⁴/2) of the parallel bond's beam."""
    return math.pi * r_b ** 2, math.pi * r_b ** 4 / 4, math.pi * r_b ** 4 / 2


def cantilever_deflection(x, w: float, L: float, EI: float) -> np.ndarray:
    """Euler–Bernoulli cantilever under a uniform load w: y = w x²(6L² − 4Lx + x²)/(24 EI);
    the tip deflects by w L⁴/(8 EI)."""
    x = np.asarray(x, dtype=float)
    return w * x ** 2 * (6 * L ** 2 - 4 * L * x + x ** 2) / (24 * EI)


# -- capillary bridge (docs/spec.md §7) --------------------------------------------------------
def bridge_volume(ri: float, rj: float, phi: float) -> float:
    """V = Σ_i ½ V_i (1 − sqrt(1 − r_j²/(r_i + r_j)²)), V_i = (4/3)π r_i³ φ; a wall (rj = 0):
    V = ½ V_i."""
    if rj == 0.0:
        return 0.5 * 4.0 / 3.0 * math.pi * ri ** 3 * phi
    s = ri + rj
    return sum(0.5 * 4.0 / 3.0 * math.pi * a ** 3 * phi * (1.0 - math.sqrt(1.0 - b ** 2 / s ** 2))
               for a, b in ((ri, rj), (rj, ri)))


def rupture_distance(volume: float, theta: float) -> float:
    """s_rupt = (1 + θ/2) V^(1/3) (Lian et al. 1993), θ in radians."""
    return (1.0 + theta / 2.0) * volume ** (1.0 / 3.0)


def capillary_force(s: float, ri: float, rj: float, phi: float, theta: float,
                    sigma: float) -> float:
    """Soulié et al. 2006: F = −π σ sqrt(r_i r_j)(exp(A s/R₂ + B) + C), V* = V/R₂³,
    A = −1.1 V*^(−0.53), B = (−0.148 ln V* − 0.96) θ² − 0.0082 ln V* + 0.48,
    C = 0.0018 ln V* + 0.078 (attractive: negative)."""
    v = bridge_volume(ri, rj, phi)
    r2 = ri if rj == 0.0 else max(ri, rj)
    root = 2.0 * ri if rj == 0.0 else math.sqrt(ri * rj)
    vs = v / r2 ** 3
    a = -1.1 * vs ** -0.53
    b = (-0.148 * math.log(vs) - 0.96) * theta ** 2 - 0.0082 * math.log(vs) + 0.48
    c = 0.0018 * math.log(vs) + 0.078
    return -math.pi * sigma * root * (math.exp(a * s / r2 + b) + c)
