"""The validation report: one PNG per case (matplotlib, optional, Agg backend), a
self-contained report.html (inline CSS, figures embedded as base64 and linked beside it) with
the summary table at the top, and results.json. Every file is written atomically
(jkrdem.io.atomic: a temporary file, then os.replace)."""
from __future__ import annotations

import base64
import html
import json
import math
import platform
import time
from pathlib import Path

import numpy as np

from jkrdem.io.atomic import atomic_path, atomic_write

from .result import CaseResult

PLOT_HINT = "Figures need matplotlib: pip install 'jkrdem[plot]'."
CSS = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.3em .6em;
text-align:left;vertical-align:top}th{background:#eee}.pass{color:#0a0;font-weight:bold}
.fail{color:#c00;font-weight:bold}.theory{background:#f6f6f6;padding:.6em;font-family:monospace;
white-space:pre-wrap}img{max-width:100%}section{border-top:2px solid #ccc;margin-top:2em}
.small{color:#666;font-size:90%}"""


def _pyplot():
    try:
        import matplotlib
    except ImportError:
        return None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _floats(values) -> np.ndarray:
    return np.array([math.nan if v is None else v for v in values], dtype=float)


def figure(result: CaseResult, path: Path, plt) -> None:
    """One figure per case: a panel per axes, theory as lines, measured as markers, each axes
    labelled with units, a legend, and the case's title."""
    from matplotlib.ticker import FuncFormatter
    n = len(result.panels)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.2 * rows), squeeze=False)
    for ax, panel in zip(axes.flat, result.panels):
        if panel.shade:
            ax.axvspan(panel.shade[0], panel.shade[1], color="#dde8ff", label=panel.shade[2])
        for s in panel.series:
            style = s.style or ("-" if s.kind == "theory" else "o")
            if s.kind == "measured":   # theory drawn over the markers; dense curves thinned
                kw = {"mfc": "none", "ms": 5, "zorder": 2, "markevery": max(1, len(s.x) // 60)}
            else:
                kw = {"lw": 1.3, "zorder": 3}
            ax.plot(_floats(s.x), _floats(s.y), style, label=s.label, **kw)
        ax.set_xlabel(panel.xlabel)
        ax.set_ylabel(panel.ylabel)
        ax.set_title(panel.title, fontsize=10)
        if panel.xlog:
            ax.set_xscale("log")
        if panel.ylog:
            ax.set_yscale("log")
        for axis, log in ((ax.xaxis, panel.xlog), (ax.yaxis, panel.ylog)):
            if log:              # plain numbers, minor labels only at 2 and 5 (no overlap)
                axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
                axis.set_minor_formatter(FuncFormatter(
                    lambda v, _: f"{v:g}" if f"{v:.1e}"[0] in "25" else ""))
            else:                # 1e-4-sized ticks as 1.2 ×1e-4, not 0.00012 (they overlap)
                ax.ticklabel_format(axis="x" if axis is ax.xaxis else "y", style="sci",
                                    scilimits=(-3, 4))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc=panel.legend)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    verdict = "PASS" if result.passed else "FAIL"
    fig.suptitle(f"{result.title} [{verdict}]", fontsize=12)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=90, format="png")
    plt.close(fig)


def _verdict(ok: bool) -> str:
    return '<span class="pass">pass</span>' if ok else '<span class="fail">FAIL</span>'


def _num(x: float) -> str:
    return "—" if x is None or not math.isfinite(x) else f"{x:.3g}"


def write(results: list[CaseResult], out: Path, *, quick: bool, seconds: float) -> dict:
    """Write the PNGs, report.html and results.json into ``out``; returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    plt = _pyplot()
    pngs: dict[str, Path] = {}
    if plt is not None:
        for r in results:
            if r.panels:
                pngs[r.name] = out / f"{r.name}.png"
                figure(r, pngs[r.name], plt)
    import jkrdem
    meta = {"jkrdem": getattr(jkrdem, "__version__", "?"), "quick": quick,
            "passed": all(r.passed for r in results), "seconds": round(seconds, 2),
            "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "python": platform.python_version()}
    doc = {"meta": meta, "cases": [r.to_json() for r in results]}
    atomic_write(out / "results.json", json.dumps(doc, indent=1, allow_nan=False))
    atomic_write(out / "report.html", _html(results, meta, pngs, plt is not None))
    return {"html": out / "report.html", "json": out / "results.json", "png": pngs}


def _html(results, meta, pngs, have_plots) -> str:
    e = html.escape
    n_fail = sum(not r.passed for r in results)
    head = (f"<h1>jkrdem validation report</h1><p>jkrdem {e(str(meta['jkrdem']))}, "
            f"{'--quick' if meta['quick'] else 'full report'}, {meta['date']}, "
            f"{meta['seconds']:.0f} s. <b>{len(results) - n_fail} of {len(results)} cases "
            f"pass</b>. Each case compares the installed engine with a closed form of "
            f"docs/spec.md; see docs/validate.md for how to read it.</p>")
    if not have_plots:
        head += f"<p><b>{e(PLOT_HINT, quote=False)}</b> Every number and verdict is below.</p>"
    rows = []
    for r in results:
        for k, c in enumerate(r.checks):
            name = f'<a href="#{r.name}">{e(r.name)}</a>' if k == 0 else ""
            rows.append(f"<tr><td>{name}</td><td>{e(c.name)}</td><td>{_num(c.error)}</td>"
                        f"<td>{_num(c.tolerance)}</td><td>{_verdict(c.passed)}</td></tr>")
    table = ("<table><tr><th>case</th><th>check</th><th>error</th><th>tolerance</th>"
             "<th>pass</th></tr>" + "".join(rows) + "</table>")
    body = [head, "<h2>Summary</h2>", table]
    for r in results:
        body.append(f'<section id="{r.name}"><h2>{e(r.title)} {_verdict(r.passed)}</h2>'
                    f'<p class="small">case <code>{e(r.name)}</code>, {e(r.spec)}, '
                    f"{r.seconds:.1f} s</p><p>Theory:</p><div class=\"theory\">{e(r.theory)}"
                    "</div>")
        body.append("<table><tr><th>check</th><th>error metric</th><th>error</th>"
                    "<th>tolerance</th><th>why this tolerance</th><th>pass</th></tr>")
        for c in r.checks:
            body.append(f"<tr><td>{e(c.name)}</td><td>{e(c.metric)}</td><td>{_num(c.error)}"
                        f"</td><td>{_num(c.tolerance)}</td><td>{e(c.why)}</td>"
                        f"<td>{_verdict(c.passed)}</td></tr>")
        body.append("</table>")
        if r.notes:
            body.append(f"<p class=\"small\">{e(r.notes)}</p>")
        if r.name in pngs:
            data = base64.b64encode(pngs[r.name].read_bytes()).decode("ascii")
            body.append(f'<p><img alt="{e(r.title)}" src="data:image/png;base64,{data}"><br>'
                        f'<a class="small" href="{e(pngs[r.name].name)}">'
                        f"{e(pngs[r.name].name)}</a></p>")
        body.append("</section>")
    return ("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>jkrdem validation report</title><style>" + CSS + "</style></head><body>"
            + "".join(body) + "</body></html>\n")
