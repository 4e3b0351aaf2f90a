"""Turn a validated :class:`ContactModel` and the material properties into the coefficient
table the kernels read, checking once, up front, that every property the model needs exists.

Coarse-graining (docs/spec.md §8) enters here, through ``Materials.coarse_graining`` (a
:class:`~jkrdem.core.coarse_graining.CoarseGraining`), so pairs and walls get the same scaled
table: the JKR work of adhesion is multiplied by ℓ (or ℓ² with ``adhesion_scaling quadratic``);
models with no known scaling follow ``model_check``."""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError
from ..core.materials import Materials
from . import coefficients as C, registry
from .fills import adhesion  # noqa: F401  (kept importable from here)
from .model import ContactModel
from .normal import critical_overlap  # noqa: F401  (kept importable from here)


def build_table(model: ContactModel, materials: Materials, ntypes: int) -> np.ndarray:
    """coef[ntypes, ntypes, ncoef] for ``model``: each chosen sub-model fills the built-in columns
    it needs and derives the columns it declares (``declare.Coefficient``); raises
    InputError/PhysicsError on bad input."""
    materials.validate()
    decls = registry.chosen(model)
    width = max([C.NCOEF] + [d.ncoef for d in decls])
    coef = np.zeros((ntypes, ntypes, width))
    check_coarse_graining(model, materials)
    for decl in decls:
        if decl.fill is not None:
            decl.fill(model, materials, ntypes, coef)
        for c in decl.coefficients:
            coef[..., decl.coef_columns[c.name]] = c.derive(model, materials, ntypes)
    coef[..., C.DISABLE_N] = 1.0 if model.disable_normal_when_bonded else 0.0
    coef[..., C.DISABLE_T] = 1.0 if model.disable_tangential_when_bonded else 0.0
    return coef


def coarse_graining_issues(model: ContactModel) -> list[str]:
    """The parts of ``model`` with no known coarse-graining scaling (docs/spec.md §8: rolling
    friction and bonds; sjkr too, whose k·A grows as ℓ² like LIGGGHTS, which refuses it as well)."""
    return [f"{d.slot} {d.name}" for d in registry.chosen(model) if not d.coarse_graining]


def check_coarse_graining(model: ContactModel, materials: Materials) -> None:
    """``model_check error`` (the default): refuse models without a known scaling when ℓ ≠ 1.
    (``warn`` is said by the pair interaction, which can log; ``off`` says nothing.)"""
    cg = materials.coarse_graining
    issues = coarse_graining_issues(model)
    if not cg.active or not issues or cg.model_check != "error":
        return
    raise InputError(f"coarsegraining {cg.factor:g}: {' and '.join(issues)} of "
                     f"'model {model.normal}' has no known coarse-graining scaling; add "
                     "'model_check warn' (or off) to the coarsegraining command to run it "
                     "anyway", token=issues[0].split()[-1], suggestion="")


def max_reach(model: ContactModel, coef: np.ndarray, r_max: float,
              r_min: float | None = None) -> float:
    """Largest distance beyond touch at which a pair interaction can persist (neighbour cutoff):
    the largest declared reach (``SubModel.reach``) of the chosen sub-models over the type pairs,
    for the largest effective radius R* = r_max/2 (R* grows with both radii, so two of the
    largest spheres bound it) and the smallest touching distance 2·r_min (0 when the radii are
    unknown: the safe bound). The list holds pairs closer than r_i + r_j + reach + skin."""
    reach = 0.0
    if coef.size == 0:
        return reach
    touch = 0.0 if r_min is None else 2.0 * r_min
    pairs = [(i, j) for i in range(coef.shape[0]) for j in range(coef.shape[1])]
    for decl in registry.chosen(model):
        if decl.reach is not None:
            reach = max([reach] + [decl.reach(coef[i, j], 0.5 * r_max, touch) for i, j in pairs])
    return reach
