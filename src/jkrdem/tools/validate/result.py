"""What a validation case returns: the curves it measured and the theory it compares them with,
and one or more checks (error, tolerance, why), all plain data so results.json holds them."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field


@dataclass
class Check:
    """One compared quantity: ``error`` must not exceed ``tolerance`` (same units, stated in
    ``metric``); ``why`` justifies the tolerance."""
    name: str
    error: float
    tolerance: float
    metric: str
    why: str

    @property
    def passed(self) -> bool:
        return bool(math.isfinite(self.error) and self.error <= self.tolerance)


@dataclass
class Series:
    """A curve of a figure: ``kind`` is "measured" (markers), "theory" or "line" (lines)."""
    label: str
    x: list
    y: list
    kind: str = "measured"
    style: str = ""          # matplotlib format string, optional


@dataclass
class Panel:
    """One axes of a figure."""
    xlabel: str
    ylabel: str
    series: list[Series] = field(default_factory=list)
    title: str = ""
    xlog: bool = False
    ylog: bool = False
    shade: tuple | None = None     # (x0, x1, label): the compared range
    legend: str = "best"           # matplotlib legend location


@dataclass
class CaseResult:
    name: str
    title: str
    theory: str               # the equations in words
    spec: str                 # e.g. "docs/spec.md §4"
    checks: list[Check]
    panels: list[Panel]
    notes: str = ""
    seconds: float = 0.0

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    @property
    def worst(self) -> Check:
        """The check closest to (or furthest over) its tolerance."""
        def ratio(c: Check) -> float:
            if c.tolerance > 0:
                return c.error / c.tolerance
            return 0.0 if c.error == 0 else math.inf     # an exact check that holds: no margin used
        return max(self.checks, key=lambda c: (not c.passed, ratio(c)))

    def to_json(self) -> dict:
        d = asdict(self)
        d["passed"] = self.passed
        for c, dc in zip(self.checks, d["checks"]):
            dc["passed"] = c.passed
        return _plain(d)


def _plain(obj):
    """JSON-ready: numpy scalars as Python ones, NaN and ±inf as None (strict JSON)."""
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if hasattr(obj, "item"):                  # numpy scalar
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def as_list(values) -> list:
    """Floats for JSON (NaN written as None)."""
    return [None if not math.isfinite(float(v)) else float(v) for v in values]
