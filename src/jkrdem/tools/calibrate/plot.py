"""calibration.png: the response against the parameter (one parameter) or the runs in the
parameter plane coloured by their misfit (two), every run numbered in the order it ran."""
from __future__ import annotations

import math
import os
from pathlib import Path

from ...io.atomic import atomic_path


def plot(path: Path, report: dict) -> bool:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    params = [p["name"] for p in report["params"]]
    names = list(report["targets"])
    ok = [r for r in report["runs"] if r["responses"]]
    if len(params) == 1:
        close = _near_fit(report, params[0], ok)
        fig, axes = plt.subplots(1, 2 if close else 1, figsize=(11, 4.8) if close else (6.4, 4.8),
                                 squeeze=False, width_ratios=[1.5, 1] if close else None)
        _draw(axes[0, 0], report, params[0], names[0], ok, legend=True)
        if close:
            _zoom(axes[0, 1], report, params[0], names[0], close)
    else:
        fig, axes = plt.subplots(1, 1, figsize=(6.4, 5.2), squeeze=False)
        _two(fig, axes[0, 0], report, params, names, ok)
    state = "converged" if report["converged"] else "not converged"
    source = report["template"] and f"template {report['template']}" or \
        os.path.basename(report["script"])
    fig.suptitle(f"jkrdem calibrate: {source}, {report['search_runs']} search runs + "
                 f"{report['seed_runs']} seed runs ({state})", fontsize=10)
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=110, format="png")
    finally:
        plt.close(fig)
    return True


def _label(report, name: str) -> str:
    unit = report.get("units", {}).get(name)
    return f"{name} ({unit})" if unit and unit != "-" else name


def _near_fit(report, param, runs) -> list:
    """The runs close to the fit, when at least two search runs are (they crowd round it)."""
    xs = sorted(r["params"][param] for r in runs if r["kind"] == "search")
    span = (xs[-1] - xs[0]) if xs else 0.0
    fit = report["fit"][param]
    close = [r for r in runs if abs(r["params"][param] - fit) < 0.08 * span]
    return close if len({r["params"][param] for r in close if r["kind"] == "search"}) >= 2 \
        else []


def _zoom(ax, report, param, name, close) -> None:
    _draw(ax, report, param, name, close, legend=False)
    xs = [r["params"][param] for r in close]
    ys = [r["responses"][name] for r in close]
    t = report["targets"][name]
    pad_x = (max(xs) - min(xs)) * 0.15
    lo_y, hi_y = min(ys + [t["value"] - t["tol"]]), max(ys + [t["value"] + t["tol"]])
    pad_y = max(hi_y - lo_y, 1e-300) * 0.15
    ax.set_xlim(min(xs) - pad_x, max(xs) + pad_x)
    ax.set_ylim(lo_y - pad_y, hi_y + pad_y)
    ax.set_title("near the fit", fontsize=9)


def _draw(ax, report, param, name, runs, legend: bool) -> None:
    target = report["targets"][name]
    fit, std = report["fit"][param], report["fit_std"][param]
    search = sorted((r for r in runs if r["kind"] == "search"), key=lambda r: r["params"][param])
    xs = [r["params"][param] for r in search]
    ys = [r["responses"][name] for r in search]
    ax.plot(xs, ys, "-", color="0.7", lw=1, zorder=1)
    ax.plot(xs, ys, "o", color="C0", label="search runs (numbered in order)", zorder=3)
    for r in search:
        ax.annotate(str(r["n"]), (r["params"][param], r["responses"][name]), fontsize=8,
                    xytext=(4, 4), textcoords="offset points")
    seeds = [r for r in runs if r["kind"] == "seeds"]
    if seeds:
        ax.plot([r["params"][param] for r in seeds], [r["responses"][name] for r in seeds],
                "x", color="C3", ms=7, label=f"fit, other seeds ({len(seeds)})", zorder=4)
    ax.axhline(target["value"], color="C2", lw=1.2, label=f"target {target['value']:.4g}")
    ax.axhspan(target["value"] - target["tol"], target["value"] + target["tol"], color="C2",
               alpha=0.15, label=f"tolerance +/- {target['tol']:.3g}")
    label = f"fit {param} = {fit:.4g}" + (f" +/- {std:.2g}" if std and math.isfinite(std)
                                          else "")
    ax.axvline(fit, color="C1", ls="--", lw=1.2, label=label)
    if std and math.isfinite(std):
        ax.axvspan(fit - std, fit + std, color="C1", alpha=0.15)
    ax.set_xlabel(_label(report, param))
    ax.set_ylabel(_label(report, name))
    ax.grid(alpha=0.3)
    if legend:
        ax.legend(fontsize=8, loc="best")


def _two(fig, ax, report, params, names, runs) -> None:
    def misfit(r):
        return math.sqrt(sum(((r["responses"][n] - t["value"]) / t["tol"]) ** 2
                             for n, t in report["targets"].items()))
    xs = [r["params"][params[0]] for r in runs]
    ys = [r["params"][params[1]] for r in runs]
    from matplotlib.colors import LogNorm
    cs = [max(misfit(r), 1e-3) for r in runs]
    sc = ax.scatter(xs, ys, c=cs, cmap="viridis_r", norm=LogNorm(), s=40, zorder=3)
    fig.colorbar(sc, ax=ax, label="misfit  sqrt(sum((r - target) / tol)^2)")
    for r, x, y in zip(runs, xs, ys):
        ax.annotate(str(r["n"]), (x, y), fontsize=8, xytext=(4, 4), textcoords="offset points")
    fit = [report["fit"][p] for p in params]
    ax.plot(*fit, "*", color="C3", ms=16, label="fit: " + ", ".join(
        f"{p} = {report['fit'][p]:.4g}" for p in params), zorder=4)
    ax.set_xlabel(_label(report, params[0]))
    ax.set_ylabel(_label(report, params[1]))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
