"""Probability distributions of particle radius and density, as LIGGGHTS'
``probability_distribution.h`` defines them (``fix particletemplate/sphere``):

- ``constant v``
- ``uniform a b``: uniform in [a, b] ("number" based); for radius also the "mass" based variant,
  whose number density is ∝ r⁻³ on [a, b] so that mass is spread evenly over r (LIGGGHTS'
  inverse CDF r = sqrt(h1 / (2 (h2 − u)))).
- ``gaussian mu sigma``: normal of mean mu, standard deviation sigma, truncated (redrawn) outside
  mu ± 3 sigma; mu − 3 sigma must be > 0.
- ``lognormal mu sigma``: mu and sigma are those of the *underlying normal of ln x* (LIGGGHTS'
  ``exp(mu + sigma·N(0,1))``), so the median is exp(mu); truncated outside exp(mu ± 3 sigma).

Moments are exact for the truncated distributions (LIGGGHTS ignores the truncation in its
expectations; the difference is below 0.5 % of the mass for sigma/mu ≤ 0.2), so mass fractions and
volume-fraction targets are unbiased.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError

STYLES = ("constant", "uniform", "gaussian", "lognormal")
_TRUNC = 3.0
# Gauss–Legendre nodes over the standard normal's [-3, 3]: the truncated moments to ~1e-15
_Z, _W = np.polynomial.legendre.leggauss(96)
_Z = _Z * _TRUNC
_PHI = np.exp(-0.5 * _Z * _Z) * _W
_PHI = _PHI / _PHI.sum()


@dataclass(frozen=True)
class Pdf:
    """One distribution. ``mass_based`` only for ``uniform`` radii (LIGGGHTS ``uniform mass``)."""

    style: str
    a: float
    b: float = 0.0
    mass_based: bool = False

    def __post_init__(self):
        a, b = float(self.a), float(self.b)
        object.__setattr__(self, "a", a)
        object.__setattr__(self, "b", b)
        if self.style not in STYLES:
            raise InputError(f"unknown distribution style '{self.style}'", token=self.style,
                             allowed=STYLES)
        if self.style == "constant" and not a > 0:
            raise InputError(f"constant value must be positive, got {a:g}", token=str(a))
        if self.style == "uniform" and not 0 < a < b:
            raise InputError(f"uniform needs 0 < min < max, got {a:g} {b:g}", token=str(b))
        if self.style == "gaussian":
            if not a > 0 or not b > 0:
                raise InputError(f"gaussian needs mu > 0 and sigma > 0, got {a:g} {b:g}",
                                 token=str(b))
            if a - _TRUNC * b <= 0:
                raise InputError(f"gaussian mu - 3*sigma = {a - _TRUNC * b:g} must be positive "
                                 "(as LIGGGHTS): increase mu or decrease sigma", token=str(b))
        if self.style == "lognormal" and not b > 0:
            raise InputError(f"lognormal needs sigma > 0 (sigma of ln x), got {b:g}", token=str(b))
        if self.mass_based and self.style != "uniform":
            raise InputError(f"a mass-based {self.style} distribution is not implemented (nor in "
                             "LIGGGHTS); use 'number'", token="mass", allowed=["number"])

    # -- bounds -------------------------------------------------------------------------
    @property
    def lo(self) -> float:
        if self.style == "constant":
            return self.a
        if self.style == "uniform":
            return self.a
        if self.style == "gaussian":
            return self.a - _TRUNC * self.b
        return math.exp(self.a - _TRUNC * self.b)

    @property
    def hi(self) -> float:
        if self.style == "constant":
            return self.a
        if self.style == "uniform":
            return self.b
        if self.style == "gaussian":
            return self.a + _TRUNC * self.b
        return math.exp(self.a + _TRUNC * self.b)

    # -- moments ------------------------------------------------------------------------
    def moment(self, k: int) -> float:
        """E[x^k] of the distribution as sampled (truncation included)."""
        a, b = self.a, self.b
        if self.style == "constant":
            return a ** k
        if self.style == "uniform":
            if not self.mass_based:
                return (b ** (k + 1) - a ** (k + 1)) / ((k + 1) * (b - a))
            h1 = 2.0 / (1.0 / a ** 2 - 1.0 / b ** 2)       # number density h1 / r^3
            if k == 2:
                return h1 * math.log(b / a)
            return h1 * (b ** (k - 2) - a ** (k - 2)) / (k - 2)
        x = a + b * _Z if self.style == "gaussian" else np.exp(a + b * _Z)
        return float(np.dot(_PHI, x ** k))

    @property
    def mean(self) -> float:
        return self.moment(1)

    @property
    def std(self) -> float:
        return math.sqrt(max(self.moment(2) - self.moment(1) ** 2, 0.0))

    # -- sampling -----------------------------------------------------------------------
    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        if n == 0:
            return np.zeros(0)
        a, b = self.a, self.b
        if self.style == "constant":
            return np.full(n, a)
        if self.style == "uniform":
            u = rng.random(n)
            if not self.mass_based:
                return a + u * (b - a)
            h1 = 2.0 / (1.0 / a ** 2 - 1.0 / b ** 2)
            h2 = h1 / (2.0 * a * a)
            return np.sqrt(h1 / (2.0 * (h2 - u)))
        # truncated normal by redrawing the values outside ±3 sigma, as LIGGGHTS does
        z = rng.standard_normal(n)
        bad = np.flatnonzero(np.abs(z) > _TRUNC)
        while bad.size:
            z[bad] = rng.standard_normal(bad.size)
            bad = bad[np.abs(z[bad]) > _TRUNC]
        return a + b * z if self.style == "gaussian" else np.exp(a + b * z)

    def describe(self) -> str:
        if self.style == "constant":
            return f"constant {self.a:g}"
        if self.style == "uniform":
            return f"uniform {'mass' if self.mass_based else 'number'} {self.a:g} {self.b:g}"
        return f"{self.style} {self.a:g} {self.b:g}"
