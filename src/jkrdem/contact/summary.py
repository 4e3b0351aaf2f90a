"""The start-up summary (docs/spec.md §3, §9): what the user's numbers mean for each type pair, and
the Rayleigh and Hertz times the time step is measured against. Functions of the state and the
tables, not of a simulation, so that the run's own checks (``integrate/monitors.py``) and the
report share them."""
from __future__ import annotations

import math

import numpy as np

from . import coefficients as C, registry
from .model import ContactModel


def rayleigh_time(radius: float, density: float, E: float, nu: float) -> float:
    """t_R = π r sqrt(ρ/G)/(0.1631ν + 0.8766), G = E/(2(1+ν))."""
    G = E / (2.0 * (1.0 + nu))
    return math.pi * radius * math.sqrt(density / G) / (0.1631 * nu + 0.8766)


def smallest_rayleigh_time(state, materials, ntypes: int) -> float:
    """Rayleigh time of the smallest particle (docs/spec.md §9), the shortest of all."""
    i = int(np.argmin(state.radius))
    t = int(state.type[i]) - 1
    E = materials.per_type("youngsModulus", ntypes)[t]
    nu = materials.per_type("poissonsRatio", ntypes)[t]
    return rayleigh_time(float(state.radius[i]), float(state.density[i]), E, nu)


def smallest_pair(state, coef: np.ndarray):
    """Coefficients, R* and m* of two of the smallest particles meeting (the shortest Hertz
    contact)."""
    i = int(np.argmin(state.radius))
    t = int(state.type[i]) - 1
    return coef[t, t], 0.5 * float(state.radius[i]), 0.5 * float(state.mass[i])


def hertz_time(c: np.ndarray, R: float, m: float, v_max: float) -> float:
    """Hertz contact time of a pair (coefficients ``c``, R*, m*) meeting at speed ``v_max``."""
    return 2.87 * (m * m / (R * c[C.E_STAR] ** 2 * v_max)) ** 0.2


def pair_lines(model: ContactModel, coef: np.ndarray, typical_radius: np.ndarray) -> list[str]:
    """One line per type pair: E*, and for JKR models w, F_c, a_0 and δ_c at the typical R*."""
    nt = coef.shape[0]
    return [_line(f"pair types {i + 1}-{j + 1}", model, coef[i, j],
                  _r_star(typical_radius[i], typical_radius[j]))
            for i in range(nt) for j in range(i, nt) if typical_radius[i] > 0 and typical_radius[j] > 0]


def wall_lines(name: str, model: ContactModel, coef: np.ndarray, typical_radius: np.ndarray,
               wall_type: int) -> list[str]:
    """The same for particle types against a wall of material type ``wall_type`` (R* = r_i)."""
    return [_line(f"wall {name} (material type {wall_type}) / particle type {i + 1}", model,
                  coef[i, wall_type - 1], r)
            for i, r in enumerate(typical_radius) if r > 0]


def _r_star(ri: float, rj: float) -> float:
    return ri * rj / (ri + rj)


def _line(label: str, model: ContactModel, c: np.ndarray, R: float) -> str:
    """E*, then what each chosen sub-model says about its own numbers (``SubModel.summary``)."""
    text = f"{label} ({model.normal}): E* = {c[C.E_STAR]:.6g}"
    wall = label.startswith("wall")
    for decl in registry.chosen(model):
        if decl.summary is not None:
            text += decl.summary(c, R, wall)
    return text
