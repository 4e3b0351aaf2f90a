"""What a contact sub-model says about itself (see ``registry.py``, which collects these).

A sub-model module (``normal/``, ``tangential/``, ``rolling/``, ``cohesion/`` or anywhere else)
holds its ``@njit`` functions and one ``DECLARATION = SubModel(...)``; the rest of the contact
layer (keywords, kernels, history width, coefficient table, neighbour reach, material properties,
summary, wall checks) is built from the declarations. The checks here run when a declaration is
registered, so an inconsistent model fails at import, not at its first contact.
"""
from __future__ import annotations

import ast
import inspect
import math
from dataclasses import dataclass, field
from types import ModuleType
from typing import Callable

SLOTS = ("normal", "tangential", "rolling_friction", "cohesion")
# what each slot's module must define for the kernel template's import line
SLOT_API = {
    "normal": ("pulloff_distance", "touching", "contact_radius", "force",
               "tangential_coefficients", "spring_force"),
    "tangential": ("force",),
    "rolling_friction": ("ROLLING", "SPRING", "torque"),
    "cohesion": ("COHESION", "BOND", "BEYOND", "bond", "force", "near", "surface_force"),
}
# First history column a slot's own columns get, and how many it may have. The contact block
# [0, 5) (ξ, active flag, contact radius) and SUPPRESS (8) belong to the kernel core; the
# cohesion block starts at 9 and its first column marks a live state (a bond, a bridge): the
# neighbour layer carries a row over a rebuild while it is non-zero (neighbor/carry.py).
HISTORY_BLOCKS = {"rolling_friction": (5, 3), "cohesion": (9, 16)}
# First coefficient column of a slot's own columns (after the built-in table), and how many.
COEF_BASE = 35
COEF_BLOCKS = {"normal": (COEF_BASE, 8), "tangential": (COEF_BASE + 8, 8),
               "rolling_friction": (COEF_BASE + 16, 8), "cohesion": (COEF_BASE + 24, 8)}
KINDS = ("peratomtype", "peratomtypepair", "scalar")


class DeclarationError(TypeError):
    """A sub-model declaration that contradicts itself or its module (a programming error)."""


@dataclass(frozen=True)
class Property:
    """A material property a model reads: LIGGGHTS name, shape, allowed range and units."""
    name: str
    kind: str
    lo: float = 0.0
    lo_inclusive: bool = True
    hi: float = math.inf
    hi_inclusive: bool = False
    units: str = ""
    required: bool = True

    @property
    def range(self) -> tuple[float, bool, float, bool]:
        return (self.lo, self.lo_inclusive, self.hi, self.hi_inclusive)


@dataclass(frozen=True)
class Keyword:
    """A ``model ... key value`` setting; ``field`` is the ContactModel attribute it sets (built-in
    models) or empty (then it lives in ``ContactModel.options``)."""
    name: str
    values: tuple[str, ...]
    default: str
    field: str = ""


@dataclass(frozen=True)
class Coefficient:
    """A per-type-pair coefficient column the model owns: ``derive(model, materials, ntypes)``
    returns an (ntypes, ntypes) array (or a scalar) once per run, never per contact."""
    name: str
    derive: Callable
    doc: str = ""


@dataclass(frozen=True)
class SubModel:
    """One sub-model. ``history``: names of its own history columns (slot block, in order);
    ``writes``: core columns it sets too (e.g. ``SUPPRESS``); ``reach(c, r_star, touch)``: how far
    beyond touch it can act for the coefficient row ``c``, the largest effective radius and the
    smallest touching distance (0: unknown); ``beyond``: it acts while apart (``near``/``apart``);
    ``fill(model, materials, ntypes, coef)``: writes built-in table columns it needs;
    ``summary(c, R, wall)``: its part of a start-up summary line ("" for nothing);
    ``neck``: a normal model that holds contacts while the surfaces are apart (its ``touching``
    keeps δ < 0 within ``reach``), so run statistics count those contacts;
    ``resolution(c, R, dt, v_max)``: a warning ("" for none) when the time step cannot resolve
    the model at the largest speed (checked with the Hertz contact time, docs/spec.md §9)."""
    slot: str
    name: str
    module: str
    keywords: tuple[Keyword, ...] = ()
    properties: tuple[Property, ...] = ()
    coefficients: tuple[Coefficient, ...] = ()
    history: tuple[str, ...] = ()
    writes: tuple[str, ...] = ()
    reach: Callable | None = None
    walls: bool = True
    beyond: bool = False
    fill: Callable | None = None
    summary: Callable | None = None
    neck: bool = False
    # material properties of which exactly one must be given (the JKR adhesion)
    one_of: tuple[str, ...] = ()
    # requires(model) -> [(property, who needs it)]: properties required only with some
    # settings (the bond's), beside the always-required ones above
    requires: Callable | None = None
    resolution: Callable | None = None
    coarse_graining: bool = True      # has a known coarse-graining scaling (docs/spec.md §8)
    # (slot, names, why): model choices of another slot this model cannot be combined with
    refuses: tuple[tuple[str, tuple[str, ...], str], ...] = ()
    history_columns: dict = field(default_factory=dict, compare=False)
    coef_columns: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        where = f"sub-model {self.slot} {self.name!r} ({self.module})"
        if self.slot not in SLOTS:
            raise DeclarationError(f"{where}: unknown slot; one of {SLOTS}")
        for p in self.properties:
            if p.kind not in KINDS:
                raise DeclarationError(f"{where}: property {p.name} has kind {p.kind!r}, "
                                       f"not one of {KINDS}")
        _unique(where, "coefficient", [c.name for c in self.coefficients])
        _unique(where, "history column", list(self.history))
        _unique(where, "keyword", [k.name for k in self.keywords])
        for k in self.keywords:
            if k.default not in k.values:
                raise DeclarationError(f"{where}: keyword {k.name} default {k.default!r} is not "
                                       f"one of {k.values}")
        if self.history:
            if self.slot not in HISTORY_BLOCKS:
                raise DeclarationError(f"{where}: the {self.slot} slot has no history block of "
                                       "its own (its columns belong to the kernel core)")
            base, size = HISTORY_BLOCKS[self.slot]
            if len(self.history) > size:
                raise DeclarationError(f"{where}: {len(self.history)} history columns, the "
                                       f"{self.slot} block holds {size}")
            self.history_columns.update({n: base + i for i, n in enumerate(self.history)})
        if self.coefficients:
            base, size = COEF_BLOCKS[self.slot]
            if len(self.coefficients) > size:
                raise DeclarationError(f"{where}: {len(self.coefficients)} coefficients, the "
                                       f"{self.slot} block holds {size}")
            self.coef_columns.update({c.name: base + i for i, c in enumerate(self.coefficients)})
        if self.neck and self.reach is None:
            raise DeclarationError(f"{where}: holds contacts apart (neck) but declares no reach")
        if self.beyond and self.reach is None:
            raise DeclarationError(f"{where}: acts beyond contact but declares no reach")

    @property
    def row_length(self) -> int:
        """History columns a row needs for this model's own columns (0: none of its own)."""
        return max(self.history_columns.values()) + 1 if self.history_columns else 0

    @property
    def ncoef(self) -> int:
        return max(self.coef_columns.values()) + 1 if self.coef_columns else 0


def _unique(where: str, what: str, names: list[str]) -> None:
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise DeclarationError(f"{where}: {what} {dup[0]!r} declared twice")


def check_module(decl: SubModel, module: ModuleType, read_source: bool = True) -> None:
    """The module defines its slot's functions and the kernel writes no history column the
    declaration does not own (numba does not check bounds: an undeclared column would silently
    overwrite the next contact's row)."""
    where = f"sub-model {decl.slot} {decl.name!r} ({decl.module})"
    missing = [n for n in SLOT_API[decl.slot] if not hasattr(module, n)]
    if missing:
        raise DeclarationError(f"{where}: the module lacks {', '.join(missing)}")
    if decl.slot == "rolling_friction" and bool(module.SPRING) != bool(decl.history):
        raise DeclarationError(f"{where}: SPRING={module.SPRING} but history columns "
                               f"{decl.history} (a spring torque needs its three columns)")
    if decl.slot == "cohesion" and bool(module.BEYOND) != decl.beyond:
        raise DeclarationError(f"{where}: BEYOND={module.BEYOND} but beyond={decl.beyond}")
    for name, col in decl.history_columns.items():
        if getattr(module, name, col) != col:
            raise DeclarationError(f"{where}: history column {name} is {getattr(module, name)} "
                                   f"in the module, {col} in the declaration")
    if not read_source:
        return
    allowed = set(decl.history_columns.values())
    allowed |= {getattr(module, n) for n in decl.writes}
    for col, line in _history_writes(module):
        if col not in allowed:
            raise DeclarationError(f"{where}: line {line} writes history column {col}, which "
                                   "it did not declare")


def _history_writes(module: ModuleType) -> list[tuple[int, int]]:
    """(column, line) of every ``h[CONST] = ...`` in the module whose index is a known integer
    (loops over a declared range are not resolved: their bounds are checked by the declaration)."""
    try:
        tree = ast.parse(inspect.getsource(module))
    except (OSError, TypeError):
        return []
    out = []
    for node in ast.walk(tree):
        targets = []
        if isinstance(node, ast.Assign):
            targets = node.targets
        elif isinstance(node, ast.AugAssign):
            targets = [node.target]
        flat = []
        for t in targets:
            flat += t.elts if isinstance(t, ast.Tuple) else [t]
        for t in flat:
            if isinstance(t, ast.Subscript) and isinstance(t.value, ast.Name) and t.value.id == "h":
                idx = t.slice
                if isinstance(idx, ast.Constant) and isinstance(idx.value, int):
                    out.append((idx.value, node.lineno))
                elif isinstance(idx, ast.Name) and isinstance(getattr(module, idx.id, None), int):
                    out.append((getattr(module, idx.id), node.lineno))
    return out
