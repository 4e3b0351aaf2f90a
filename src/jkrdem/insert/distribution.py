"""``fix ID group particledistribution/discrete seed N t1 w1 t2 w2 ...`` (and the
``/massbased``, ``/numberbased`` variants).

As LIGGGHTS: the weights are mass fractions for ``particledistribution/discrete`` and
``/massbased`` (converted to number probabilities p_i ∝ w_i / m_i with m_i the template's
expected particle mass), number fractions for ``/numberbased``; weights that do not sum to 1
are normalised with a warning. Each insertion step of n particles gives template i
floor(n·p_i) particles and hands the remaining ones out at random with probability ∝ the
fractional remainders (LIGGGHTS' ``random_distribute exact``), so every step inserts exactly n
and the long-run number fractions are p_i without bias. Particles come out largest first,
which LIGGGHTS does too (it sorts templates by volume) because big ones find room first.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from ..integrate.fixes import Fix
from .templates import ParticleTemplateSphere, new_rng, rng_state, set_rng_state


class ParticleDistributionDiscrete(Fix):
    """Discrete mixture of particle templates (given as IDs of template fixes in ``sim``)."""

    def __init__(self, id: str, seed: int, templates, weights, group: str = "all",
                 mass_based: bool = True):
        super().__init__(id, group)
        templates, weights = list(templates), [float(w) for w in weights]
        if not templates or len(templates) != len(weights):
            raise InputError("particledistribution/discrete needs one weight per template")
        if len(set(templates)) != len(templates):
            dup = next(t for t in templates if templates.count(t) > 1)
            raise InputError(f"template '{dup}' is used twice (LIGGGHTS forbids it too)",
                             token=dup)
        if any(w < 0 for w in weights) or sum(weights) <= 0:
            raise InputError(f"weights must be >= 0 and not all zero, got {weights}",
                             token=str(min(weights)))
        self.seed = int(seed)
        self.templates = templates
        self.weights = weights
        self.mass_based = bool(mass_based)
        self._rng = new_rng(self.seed)
        self._t: list[ParticleTemplateSphere] = []
        self._p = np.zeros(len(templates))

    # -- binding to the template fixes --------------------------------------------------
    def bind(self, sim) -> None:
        """Find the template fixes and compute the number probabilities."""
        found = []
        for tid in self.templates:
            fix = sim.fixes.get(tid)
            if not isinstance(fix, ParticleTemplateSphere):
                names = [k for k, f in sim.fixes.items() if isinstance(f, ParticleTemplateSphere)]
                if fix is not None:
                    raise InputError(f"fix '{tid}' is not a particletemplate/sphere",
                                     token=tid, allowed=names)
                raise unknown("particle template ID", tid, names)
            found.append(fix)
        self._t = found
        w = np.asarray(self.weights) / sum(self.weights)
        if self.mass_based:
            w = w / np.array([t.mass_expect for t in found])
        self._p = w / w.sum()

    def setup(self, sim) -> None:
        self.bind(sim)

    @property
    def number_fractions(self) -> np.ndarray:
        return self._p.copy()

    @property
    def volume_expect(self) -> float:
        return float(sum(p * t.volume_expect for p, t in zip(self._p, self._t)))

    @property
    def mass_expect(self) -> float:
        return float(sum(p * t.mass_expect for p, t in zip(self._p, self._t)))

    @property
    def max_radius(self) -> float:
        return max(t.max_radius for t in self._t)

    @property
    def types(self) -> list[int]:
        return [t.atom_type for t in self._t]

    def template_groups(self) -> list[str]:
        return [t.group for t in self._t]

    # -- drawing ------------------------------------------------------------------------
    def counts(self, n: int) -> np.ndarray:
        """Particles of each template for one insertion of ``n`` (sums to n exactly)."""
        share = n * self._p
        base = np.floor(share).astype(np.int64)
        gap = int(n - base.sum())
        if gap > 0:
            rem = share - base
            picks = self._rng.choice(len(self._p), size=gap, p=rem / rem.sum())
            base += np.bincount(picks, minlength=len(self._p))
        return base

    def draw(self, n: int, cg: float = 1.0):
        """``n`` particles: (radius, density, type, template index), largest radius first."""
        k = self.counts(n)
        parts = [t.draw(int(c), cg) for t, c in zip(self._t, k)]
        r = np.concatenate([p[0] for p in parts]) if parts else np.zeros(0)
        rho = np.concatenate([p[1] for p in parts]) if parts else np.zeros(0)
        which = np.repeat(np.arange(len(self._t)), k)
        order = np.argsort(-r, kind="stable")
        types = np.asarray(self.types, dtype=np.int32)[which]
        return r[order], rho[order], types[order], which[order]

    def describe(self) -> str:
        kind = "mass" if self.mass_based else "number"
        return ", ".join(f"{tid} {kind} {100 * w / sum(self.weights):.4g}% = number "
                         f"{100 * p:.4g}%" for tid, w, p in zip(self.templates, self.weights,
                                                                 self._p))

    def state_dict(self) -> dict:
        return {"rng": rng_state(self._rng)}

    def load_state(self, state: dict) -> None:
        set_rng_state(self._rng, state["rng"])
