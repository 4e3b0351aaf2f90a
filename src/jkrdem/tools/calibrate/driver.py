"""A calibration: the search (search.py) on the sweep's run machinery (every point a run in
its own folder under OUT/runs, resumable), then the fitted point again with other seeds, whose
scatter, through the local slope, is the uncertainty of the fitted values."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from ... import __version__
from ...io.atomic import atomic_write
from ..sweep.backends import make_backend
from ..sweep.grid import Case, case_name, check_manifest, script_hash
from ..sweep.progress import Progress
from ..sweep.runner import RunConfig, execute
from .options import CalibrateOptions
from .search import CalibrationError, Search, bracket_1d, linear_model, local_slope, refine_2d


@dataclass
class Evaluator:
    """``evaluate(points)`` for the searches: each point a case (its folder named by its values),
    run as one batch; the runs are numbered in the order they were asked for."""
    opts: CalibrateOptions
    config: RunConfig
    backend: object
    runs: list[dict] = field(default_factory=list)

    def case(self, point: tuple, seed: str | None) -> Case:
        values = {p.name: f"{x:.10g}" for p, x in zip(self.opts.params, point)}
        if self.opts.seed_var is not None:
            values[self.opts.seed_var] = seed
        return Case(case_name(values), tuple(values.items()))

    def run(self, points: list[tuple], seeds: list[str | None], kind: str) -> list:
        cases = [self.case(p, s) for p, s in zip(points, seeds)]
        label = f"calibrate ({kind})"
        outcomes = execute(cases, self.config, self.backend, Progress(self.opts.quiet, label))
        responses = []
        for point, case in zip(points, cases):
            rec = outcomes[case.name]
            ok = rec.get("status") == "ok"
            r = tuple(float(rec["results"][t.name]) for t in self.opts.targets) if ok else None
            if r is not None and not all(math.isfinite(v) for v in r):
                r, ok = None, False
            self.runs.append({"n": len(self.runs) + 1, "kind": kind, "case": case.name,
                              "params": dict(zip([p.name for p in self.opts.params], point)),
                              "responses": dict(zip([t.name for t in self.opts.targets], r))
                              if r else None, "status": rec.get("status"),
                              "error": rec.get("error", ""), "resumed": rec.get("resumed", False),
                              "seconds": rec.get("seconds"),
                              "log": str(self.config.run_dir(case) / "log.jkrdem")})
            responses.append(r)
        return responses

    def __call__(self, points: list[tuple]) -> list:
        seed = self.opts.seeds[0] if self.opts.seeds else None
        return self.run(points, [seed] * len(points), "search")


def _uncertainty(opts, search: Search, x: np.ndarray, spread: np.ndarray) -> tuple:
    """(slope or Jacobian, std of the fitted values): the responses' seed-to-seed std carried
    through the local slope (1 parameter) or the Jacobian of a linear model of the nearest
    points (2 parameters)."""
    if len(x) == 1:
        slope = local_slope(search, float(x[0]), opts.targets[0].value)
        return [slope], np.array([spread[0] / abs(slope) if slope else math.nan])
    ok = [(np.array(p), r) for p, r in zip(search.points, search.responses) if r is not None]
    ok.sort(key=lambda q: float(np.sum((q[0] - x) ** 2)))
    _, _, J = linear_model([p for p, _ in ok[:6]], [r for _, r in ok[:6]])
    try:
        inv = np.linalg.inv(J)
    except np.linalg.LinAlgError:
        return J.tolist(), np.full(2, math.nan)
    cov = inv @ np.diag(spread ** 2) @ inv.T
    return J.tolist(), np.sqrt(np.diag(cov))


def _search(opts, evaluate, targets, tols) -> Search:
    if len(opts.params) == 1:
        p = opts.params[0]
        return bracket_1d(evaluate, p.lo, p.hi, targets[0], tols[0], opts.max_runs)
    return refine_2d(evaluate, [p.lo for p in opts.params], [p.hi for p in opts.params],
                     targets, tols, opts.max_runs)


def _write(out, report: dict) -> None:
    atomic_write(str(out / "calibration.json"), (json.dumps(report, indent=1) + "\n").encode())


def calibrate(opts: CalibrateOptions) -> dict:
    out = opts.out
    out.mkdir(parents=True, exist_ok=True)
    sha = script_hash(opts.script)
    results = [[t.name, t.expr] for t in opts.targets]
    check_manifest(out, {"script": str(opts.script), "script_sha256": sha,
                         "params": [vars(p) for p in opts.params], "results": results,
                         "jkrdem": __version__}, opts.fresh)
    config = RunConfig(opts.script, sha, out, results, opts.threads, opts.retries,
                       fixed=dict(opts.variables))
    backend = make_backend(opts.workers, opts.scheduler)
    evaluate = Evaluator(opts, config, backend)
    targets = [t.value for t in opts.targets]
    tols = [t.tol for t in opts.targets]
    try:
        search = _search(opts, evaluate, targets, tols)
        x = np.array(search.points[search.best], float)
        samples = [search.responses[search.best]]
        extra = opts.seeds[1:1 + opts.n_seeds] if opts.seed_var else []
        if extra:
            samples += [r for r in evaluate.run([tuple(x)] * len(extra), extra, "seeds")
                        if r is not None]
    except CalibrationError as err:
        # the runs so far are worth seeing (why the bounds do not reach the target)
        _write(out, {"jkrdem": __version__, "script": str(opts.script), "converged": False,
                     "why": err.message, "params": [vars(p) for p in opts.params],
                     "runs": evaluate.runs})
        raise
    finally:
        backend.close()
    samples = np.array(samples, float)
    spread = samples.std(axis=0, ddof=1) if len(samples) > 1 else np.zeros(len(targets))
    slope, x_std = _uncertainty(opts, search, x, spread)
    report = {
        "jkrdem": __version__, "script": str(opts.script), "template": opts.template,
        "converged": search.converged, "why": search.why,
        "fit": {p.name: float(v) for p, v in zip(opts.params, x)},
        "fit_std": {p.name: float(s) for p, s in zip(opts.params, x_std)},
        "targets": {t.name: {"value": t.value, "tol": t.tol, "expr": t.expr}
                    for t in opts.targets},
        "response_at_fit": {t.name: float(v) for t, v in zip(opts.targets, samples[0])},
        "response_seed_mean": {t.name: float(v) for t, v in zip(opts.targets,
                                                                   samples.mean(axis=0))},
        "response_seed_std": {t.name: float(v) for t, v in zip(opts.targets, spread)},
        "seeds": ([opts.seeds[0]] + list(extra)) if opts.seed_var else [],
        "seed_var": opts.seed_var,
        "slope": slope,
        "search_runs": len(search.points),
        "seed_runs": len(evaluate.runs) - len(search.points),
        "best_run": search.best + 1,
        "params": [vars(p) for p in opts.params],
        "units": opts.units,
        "runs": evaluate.runs,
    }
    _write(out, report)
    from .plot import plot
    if plot(out / "calibration.png", report):
        report["plot"] = str(out / "calibration.png")
    return report


def describe(report: dict) -> str:
    lines = []
    for name, value in report["fit"].items():
        std = report["fit_std"][name]
        pm = (f" +/- {std:.3g} (seed-to-seed scatter through the local slope)"
              if report["seed_runs"] else " (no seed variable: deterministic, no scatter)")
        lines.append(f"calibrate: {name} = {value:.6g}{pm}")
    for name, t in report["targets"].items():
        lines.append(f"calibrate: {name} = {report['response_at_fit'][name]:.6g} at the fit "
                     f"(target {t['value']:g} +/- {t['tol']:.3g}; seed mean "
                     f"{report['response_seed_mean'][name]:.6g}, std "
                     f"{report['response_seed_std'][name]:.3g})")
    state = "converged" if report["converged"] else "NOT converged"
    lines.append(f"calibrate: {state}: {report['why']}; {report['search_runs']} search runs + "
                 f"{report['seed_runs']} seed runs; calibration.json"
                 + (", calibration.png" if "plot" in report else ""))
    return "\n".join(lines)
