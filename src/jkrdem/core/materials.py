"""Material properties, named and shaped exactly as LIGGGHTS' ``fix property/global`` has them.

Values are kept raw, one per type or per type pair; mixing (E*, G*, ...) belongs to the contact
layer. Each property is range-checked when it is set, so a bad number is reported at the line
that gave it rather than at the first contact.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from .coarse_graining import CoarseGraining
from .errors import InputError, PhysicsError, unknown
from .units import UnitSystem, get_units

# name -> shape, and name -> (lower, lower inclusive, upper, upper inclusive): filled by the
# contact sub-models' declarations (contact/registry.py registers each model's properties here),
# so a new model brings its own properties and ranges without an edit to this file.
PROPERTIES: dict[str, str] = {}
_RANGES: dict[str, tuple[float, bool, float, bool]] = {}
_DECLARED_BY: dict[str, str] = {}


def declare_property(name: str, kind: str, range_: tuple[float, bool, float, bool],
                     who: str) -> None:
    """Make ``name`` a material property of shape ``kind`` (peratomtype, peratomtypepair or
    scalar) and allowed range ``range_``; several models may declare one property alike."""
    range_ = tuple(range_)
    if name in PROPERTIES:
        if (PROPERTIES[name], _RANGES[name]) != (kind, range_):
            raise TypeError(f"{who} declares material property {name} as {kind} {range_}, "
                            f"{_DECLARED_BY[name]} as {PROPERTIES[name]} {_RANGES[name]}")
        return
    PROPERTIES[name] = kind
    _RANGES[name] = range_
    _DECLARED_BY[name] = who


def forget_property(name: str) -> None:
    """Undo ``declare_property`` (the contact registry's ``unregister``)."""
    for table in (PROPERTIES, _RANGES, _DECLARED_BY):
        table.pop(name, None)


ALIASES: dict[str, str] = {"cohesionEnergySurfaceDensity": "cohesionEnergyDensity"}

_SYMMETRY_RTOL = 1e-12

_DEFINE_HINT = {
    "peratomtype": "peratomtype v1 v2 ...",
    "peratomtypepair": "peratomtypepair N ...",
    "scalar": "scalar value",
}


def canonical_name(name: str) -> str:
    """The canonical property name for ``name`` (aliases resolved); InputError if unknown."""
    if name in PROPERTIES:
        return name
    if name in ALIASES:
        return ALIASES[name]
    raise unknown("material property", name, list(PROPERTIES) + list(ALIASES))


def _number(token: Any, name: str) -> float:
    try:
        value = float(token)
    except (TypeError, ValueError):
        raise InputError(f"bad number '{token}' for material property '{name}'",
                         token=str(token)) from None
    if not math.isfinite(value):
        raise InputError(f"material property '{name}' must be a finite number, got '{token}'",
                         token=str(token))
    return value


def _range_text(name: str) -> str:
    lo, lo_inc, hi, hi_inc = _RANGES[name]
    left = f"{'>=' if lo_inc else '>'} {lo:g}"
    return left if math.isinf(hi) else f"{left} and {'<=' if hi_inc else '<'} {hi:g}"


def _in_range(name: str, value: float) -> bool:
    lo, lo_inc, hi, hi_inc = _RANGES[name]
    return (value >= lo if lo_inc else value > lo) and (value <= hi if hi_inc else value < hi)


def _is_nested(values: Any) -> bool:
    if isinstance(values, np.ndarray):
        return values.ndim != 1
    return any(isinstance(v, (Sequence, np.ndarray)) and not isinstance(v, str) for v in values)


def _as_list(values: Any) -> list:
    # A lone number or token is one value; a str is one token, not a sequence of characters.
    if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
        return [values]
    return list(values)


def _pair_matrix(name: str, values: Any) -> np.ndarray:
    """Square matrix from a 2-D input or the flat LIGGGHTS form ``[N,] v11 v12 ... vNN``."""
    if _is_nested(values):
        rows = [_as_list(r) for r in values]
        n = len(rows)
        if n == 0 or any(len(r) != n for r in rows):
            raise InputError(f"material property '{name}' peratomtypepair needs a square matrix, "
                             f"got rows of lengths {[len(r) for r in rows]}", token=name)
        return np.array([[_number(v, name) for v in r] for r in rows], dtype=np.float64)
    flat = [_number(v, name) for v in _as_list(values)]
    count = len(flat)
    n = math.isqrt(count)
    if count and n * n == count:
        return np.array(flat, dtype=np.float64).reshape(n, n)
    n = math.isqrt(count - 1) if count > 1 else 0
    if n and n * n == count - 1 and flat[0] == n:
        return np.array(flat[1:], dtype=np.float64).reshape(n, n)
    raise InputError(f"material property '{name}' peratomtypepair needs N*N values, optionally "
                     f"preceded by N; got {count} values", token=name)


def _check_symmetric(name: str, matrix: np.ndarray) -> None:
    n = matrix.shape[0]
    for i in range(n):
        for j in range(i + 1, n):
            a, b = matrix[i, j], matrix[j, i]
            if abs(a - b) > _SYMMETRY_RTOL * max(abs(a), abs(b)):
                raise InputError(
                    f"material property '{name}' must be symmetric: entry ({i + 1},{j + 1}) = {a:g} "
                    f"differs from entry ({j + 1},{i + 1}) = {b:g}", token=name)


def _check_range(name: str, kind: str, array: np.ndarray) -> None:
    # Symmetric matrices: the upper triangle (with diagonal) covers every pair once.
    if kind == "peratomtypepair":
        idx = [(i, j) for i in range(array.shape[0]) for j in range(i, array.shape[0])]
    else:
        idx = [(i,) for i in range(array.shape[0])]
    for ix in idx:
        value = float(array[ix])
        if not _in_range(name, value):
            where = ("" if kind == "scalar" else
                     f" for type {ix[0] + 1}" if kind == "peratomtype" else
                     f" for type pair ({ix[0] + 1},{ix[1] + 1})")
            raise PhysicsError(f"material property '{name}'{where} is {value:g}; it must be "
                               f"{_range_text(name)}", token=name)


@dataclass(repr=False)
class Materials:
    """The material properties of one simulation, as set by ``fix property/global``.

    ``soft_particles`` is LIGGGHTS' ``soft_particles yes``: it turns the unit system's lower limit
    on Young's modulus into a warning. It may be switched after the modulus is set, which is why
    :meth:`validate` re-checks that limit.

    ``coarse_graining`` (ℓ, docs/spec.md §8) is set by ``Simulation.set_coarse_graining`` and lives
    here because the contact coefficient tables are built from the materials (pairs and walls
    alike): the JKR work of adhesion becomes w·ℓ^power.
    """

    units: UnitSystem
    soft_particles: bool = False
    coarse_graining: CoarseGraining = CoarseGraining()
    warnings: list[str] = field(default_factory=list, init=False)
    _values: dict[str, np.ndarray] = field(default_factory=dict, init=False)
    _used: set[str] = field(default_factory=set, init=False)
    _spelling: dict[str, str] = field(default_factory=dict, init=False)

    def __post_init__(self) -> None:
        if isinstance(self.units, str):
            self.units = get_units(self.units)

    def __repr__(self) -> str:
        return (f"Materials(units={self.units.name!r}, soft_particles={self.soft_particles}, "
                f"properties={sorted(self._values)})")

    def set(self, name: str, kind: str, values: Any, ntypes: int | None = None) -> None:
        """Set (or overwrite, as LIGGGHTS does) one property from ``fix property/global`` values.
        ``ntypes``: the box's atom types, when it exists: a per-type list of another length is
        refused here, at the line that gave it, rather than at the first run. A property given
        again under its other name (``cohesionEnergySurfaceDensity`` after
        ``cohesionEnergyDensity``) is refused: two definitions of one thing, one silently lost."""
        canon = canonical_name(name)
        spelled = self._spelling.get(canon)
        if spelled is not None and spelled != name:
            raise InputError(f"material property '{name}' is another name of '{spelled}', which "
                             "is defined already; define it once", token=name)
        expected = PROPERTIES[canon]
        if kind != expected:
            raise InputError(f"material property '{name}' is {expected}, not '{kind}'",
                             token=kind, allowed=[expected], suggestion="")
        if kind == "peratomtypepair":
            array = _pair_matrix(name, values)
            _check_symmetric(name, array)
        else:
            if _is_nested(_as_list(values)):
                raise InputError(f"material property '{name}' is {kind}: give a flat list of "
                                 f"numbers", token=name)
            array = np.array([_number(v, name) for v in _as_list(values)], dtype=np.float64)
            if array.size == 0:
                raise InputError(f"material property '{name}' needs at least one value", token=name)
            if kind == "scalar" and array.size != 1:
                raise InputError(f"material property '{name}' is scalar: give exactly one value, "
                                 f"got {array.size}", token=name)
        if ntypes and kind != "scalar" and array.shape[0] != ntypes:
            raise InputError(f"material property '{name}' {kind} needs "
                             f"{ntypes if kind == 'peratomtype' else f'{ntypes}x{ntypes}'} "
                             f"values for the box's {ntypes} atom types, got "
                             f"{array.shape[0] if kind == 'peratomtype' else array.size}",
                             token=name)
        _check_range(canon, kind, array)
        if canon == "youngsModulus":
            # Check before storing, so a refused modulus does not linger.
            self._check_youngs(array)
        self._values[canon] = array
        self._spelling[canon] = name
        self._used.discard(canon)

    def check_youngs_limit(self) -> None:
        """Apply the unit system's minimum Young's modulus (a warning under ``soft_particles``)."""
        if "youngsModulus" in self._values:
            self._check_youngs(self._values["youngsModulus"])

    def _check_youngs(self, moduli: np.ndarray) -> None:
        limit, u = self.units.min_youngs_modulus, self.units
        for t, e in enumerate(moduli, start=1):
            if e >= limit:
                continue
            text = (f"youngsModulus of type {t} is {e:g} {u.pressure}, below the limit {limit:g} "
                    f"{u.pressure} of units {u.name}")
            if not self.soft_particles:
                raise PhysicsError(text + "; the command 'soft_particles yes' overrides this limit",
                                   token="youngsModulus")
            warning = text + " (allowed by soft_particles yes)"
            if warning not in self.warnings:
                self.warnings.append(warning)

    def validate(self) -> None:
        """Re-run the checks that depend on settings changed after the properties were set."""
        self.check_youngs_limit()

    def has(self, name: str) -> bool:
        """Whether the property (alias accepted) was set; False for names that are no property."""
        try:
            return canonical_name(name) in self._values
        except InputError:
            return False

    def mark_used(self, name: str) -> None:
        self._used.add(canonical_name(name))

    def unused(self) -> list[str]:
        """Canonical names of properties that were set but never read (LIGGGHTS warns on these)."""
        return [n for n in self._values if n not in self._used]

    def per_type(self, name: str, ntypes: int, needed_by: str | None = None) -> np.ndarray:
        """One float64 per atom type, index 0 being type 1."""
        return self._get(name, "peratomtype", ntypes, needed_by)

    def per_pair(self, name: str, ntypes: int, needed_by: str | None = None) -> np.ndarray:
        """Symmetric float64 matrix (ntypes, ntypes), [0, 0] being type pair (1,1)."""
        return self._get(name, "peratomtypepair", ntypes, needed_by)

    def scalar(self, name: str, needed_by: str | None = None) -> float:
        return float(self._get(name, "scalar", 1, needed_by)[0])

    def _get(self, name: str, kind: str, ntypes: int, needed_by: str | None) -> np.ndarray:
        canon = canonical_name(name)
        if PROPERTIES[canon] != kind:
            raise InputError(f"material property '{canon}' is {PROPERTIES[canon]}, not {kind}",
                             token=name)
        if canon not in self._values:
            who = f" needed by {needed_by}" if needed_by else ""
            raise InputError(f"missing material property '{canon}'{who}; define it with: fix ID all "
                             f"property/global {canon} {_DEFINE_HINT[kind]}", token=canon)
        array = self._values[canon]
        if kind != "scalar" and array.shape[0] != ntypes:
            raise InputError(f"material property '{canon}' is defined for {array.shape[0]} types "
                             f"but the box has {ntypes}", token=canon)
        self._used.add(canon)
        return array.copy()
