"""The searches, independent of how a point is evaluated: ``evaluate(points)`` runs a batch of
parameter points (tuples) at once and returns their responses (tuples, None for a failed run).

One parameter: Illinois regula falsi on the bracket [lo, hi] (a monotone response crosses the
target once): a secant step that cannot leave the bracket, with the stale end's value halved
so that a curved response does not stall it. Two parameters: grid refinement, a 3 x 3 grid
that halves around its best point, plus at each level the point a linear model of the grid
predicts (a Newton step): robust, and it uses the workers a batch at a time."""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ...core.errors import JkrdemError


class CalibrationError(JkrdemError):
    """A calibration that cannot go on: the target lies outside what the bounds give, or a run
    failed."""


@dataclass
class Search:
    """Every point evaluated, in order, and the best one."""
    points: list[tuple] = field(default_factory=list)
    responses: list[tuple | None] = field(default_factory=list)
    best: int = -1
    converged: bool = False
    why: str = ""

    def add(self, points, responses) -> None:
        self.points += list(points)
        self.responses += list(responses)


def _misfit(r, targets, tols) -> float:
    return math.inf if r is None else float(sum(((ri - t) / s) ** 2
                                                for ri, t, s in zip(r, targets, tols)))


def _within(r, targets, tols) -> bool:
    return r is not None and all(abs(ri - t) <= s for ri, t, s in zip(r, targets, tols))


def _failed(search: Search, where: str) -> CalibrationError:
    return CalibrationError(f"a run {where} failed (see its log in the calibration folder); "
                            "the search cannot go on without its response")


def bracket_1d(evaluate, lo: float, hi: float, target: float, tol: float,
               max_runs: int) -> Search:
    s = Search()
    s.add([(lo,), (hi,)], evaluate([(lo,), (hi,)]))
    if s.responses[0] is None or s.responses[1] is None:
        raise _failed(s, "at a bound")
    a, b = lo, hi
    fa, fb = s.responses[0][0] - target, s.responses[1][0] - target
    xtol = 1e-9 * (hi - lo)
    if fa * fb > 0 and min(abs(fa), abs(fb)) > tol:
        raise CalibrationError(
            f"the target {target:g} lies outside the responses the bounds give "
            f"({s.responses[0][0]:g} at {lo:g}, {s.responses[1][0]:g} at {hi:g}); widen the "
            "--param bounds (the response must cross the target once between them)",
            token=f"{target:g}")
    while True:
        s.best = int(np.argmin([abs(r[0] - target) if r else math.inf for r in s.responses]))
        if abs(s.responses[s.best][0] - target) <= tol:
            s.converged, s.why = True, f"response within {tol:g} of the target"
            return s
        if len(s.points) >= max_runs:
            s.why = f"{max_runs} runs (--max-runs) without reaching the tolerance {tol:g}"
            return s
        if abs(b - a) <= xtol:
            s.why = "the bracket closed without reaching the tolerance (a noisy response?)"
            return s
        x = b - fb * (b - a) / (fb - fa)
        # keep a step off the ends: a point at an end teaches nothing new
        edge = 0.02 * abs(b - a)
        x = min(max(x, min(a, b) + edge), max(a, b) - edge)
        r = evaluate([(x,)])[0]
        s.add([(x,)], [r])
        if r is None:
            raise _failed(s, f"at {x:g}")
        fx = r[0] - target
        if fx * fb < 0:
            a, fa = b, fb
        else:
            fa *= 0.5            # Illinois: the end that stays gets half its weight
        b, fb = x, fx


def local_slope(search: Search, x: float, target: float, k: int = 4) -> float:
    """dr/dx at the fit: the least-squares slope of the ``k`` runs nearest to it. Not the
    secant of the two nearest: on a noisy response (a heap's angle) two runs close together
    give a slope of their noise."""
    pts = sorted(((p[0], r[0]) for p, r in zip(search.points, search.responses)
                  if r is not None), key=lambda q: abs(q[0] - x))[:k]
    if len({q[0] for q in pts}) < 2:
        return math.nan
    return float(np.polyfit([q[0] for q in pts], [q[1] for q in pts], 1)[0])


def _grid(centre, half, lo, hi) -> list[tuple]:
    axes = []
    for c, h, l, u in zip(centre, half, lo, hi):
        c = min(max(c, l + h), u - h)          # the grid stays inside the bounds
        axes.append((c - h, c, c + h))
    return [tuple(p) for p in itertools.product(*axes)]


def linear_model(points, responses):
    """Least-squares r = r0 + J (x - x0) over the points (x0 their mean): (x0, r0, J)."""
    X = np.array(points, float)
    R = np.array(responses, float)
    x0 = X.mean(axis=0)
    A = np.hstack([np.ones((len(X), 1)), X - x0])
    coef, *_ = np.linalg.lstsq(A, R, rcond=None)
    return x0, coef[0], coef[1:].T            # J[k, j] = d r_k / d x_j


def refine_2d(evaluate, lo, hi, targets, tols, max_runs: int) -> Search:
    """A 3 x 3 grid over the bounds; then Newton steps on a linear model of the six points
    nearest the best one; a step that does not improve the best point is replaced by a finer
    grid (half the size) around the best point."""
    s = Search()
    lo, hi = np.array(lo, float), np.array(hi, float)
    half = (hi - lo) / 2

    def run(points):
        points = [p for p in dict.fromkeys(points) if p not in s.points]
        points = points[:max(0, max_runs - len(s.points))]
        if points:
            s.add(points, evaluate(points))
        return points

    def best():
        s.best = int(np.argmin([_misfit(r, targets, tols) for r in s.responses]))
        if s.responses[s.best] is None:
            raise _failed(s, "of the first grid")
        return _misfit(s.responses[s.best], targets, tols)

    run(_grid((lo + hi) / 2, half, lo, hi))
    score = best()
    while not _within(s.responses[s.best], targets, tols) and len(s.points) < max_runs:
        ok = [(np.array(p), r) for p, r in zip(s.points, s.responses) if r is not None]
        centre = np.array(s.points[s.best])
        ok.sort(key=lambda q: float(np.sum(((q[0] - centre) / (hi - lo)) ** 2)))
        x0, r0, J = linear_model([p for p, _ in ok[:6]], [r for _, r in ok[:6]])
        try:
            guess = tuple(float(v) for v in np.clip(
                x0 + np.linalg.solve(J, np.array(targets) - r0), lo, hi))
        except np.linalg.LinAlgError:
            guess = None
        if guess is not None and run([guess]):
            new = best()
            if new < score:
                score = new
                continue
        half = half / 2
        if not run(_grid(np.array(s.points[s.best]), half, lo, hi)):
            break
        score = best()
    if _within(s.responses[s.best], targets, tols):
        s.converged, s.why = True, "every response within its tolerance"
    else:
        s.why = f"{len(s.points)} runs (--max-runs) without reaching every tolerance"
    return s
