"""``jkrdem validate [--out DIR] [--quick] [--case NAME ...] [--quiet]``: run the physics
validation cases (registry.py) on the installed engine and write a report into DIR (default
``validation``): report.html (self-contained), one PNG per case and results.json.

Exit status 0 when every case passes, 1 when any fails; a bad option or an unwritable DIR is a
:class:`jkrdem.core.errors.InputError` (the command line prints it as one line, status 2).
Progress: a bar with the ETA on a terminal, one line per case otherwise, nothing with
``--quiet``. ``--quick`` (few points, short runs, the kernels shared between cases) takes
about a minute and a half from a cold numba cache; the full report a few minutes."""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
import traceback
from pathlib import Path

from jkrdem.core.errors import InputError, unknown

USAGE = "jkrdem validate [--out DIR] [--quick] [--case NAME ...] [--quiet]"


class _Parser(argparse.ArgumentParser):
    def error(self, message):                  # argparse would exit; jkrdem raises
        raise InputError(f"validate: {message}; usage: {USAGE}")


def _names() -> list[str]:
    from .registry import CASES
    return list(CASES)


def parse(argv: list[str]) -> argparse.Namespace:
    p = _Parser(prog="jkrdem validate", usage=USAGE,
                description="Run the physics validation cases on the installed engine and write "
                            "report.html, one PNG per case and results.json into DIR. Exit "
                            "status 0 when every case passes, 1 when any fails.",
                epilog="cases: " + ", ".join(_names()))
    p.add_argument("--out", default="validation", metavar="DIR",
                   help="report folder (default: validation)")
    p.add_argument("--quick", action="store_true", help="few points, short runs (< 2 min)")
    p.add_argument("--case", action="append", default=[], metavar="NAME",
                   help="run only this case (repeatable)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.add_argument("--debug", action="store_true", help="print a failing case's traceback")
    return p.parse_args(argv)


def writable_folder(path: str) -> Path:
    """The report folder, created if needed and probed with a temporary file, so an unwritable
    one is refused before any case runs."""
    out = Path(path)
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=out, prefix=".probe", delete=True):
            pass
    except OSError as exc:
        raise InputError(f"validate: --out {path}: cannot write there "
                         f"({exc.strerror or exc})") from None
    return out


class Progress:
    """One bar (rich, on a terminal) or one line per case; the ETA comes from the registry's
    expected seconds scaled by how fast the cases so far ran against their expectation. The
    first case carries the engine's one-time compilation (~25 s from a cold cache), so once
    others have run it is left out of that rate."""

    def __init__(self, weights: dict[str, float], quiet: bool):
        self.weights, self.quiet = weights, quiet
        self.total, self.done, self.start = sum(weights.values()), 0.0, time.perf_counter()
        self.first: tuple[float, float] | None = None      # (weight, seconds) of case 1
        self.bar = self.task = None
        if not quiet and sys.stderr.isatty():
            try:
                from rich.console import Console
                from rich.progress import (BarColumn, Progress as Bar, TextColumn,
                                           TimeElapsedColumn)
                self.bar = Bar(TextColumn("validate {task.fields[case]}"), BarColumn(),
                               TextColumn("{task.completed}/{task.total} cases"),
                               TimeElapsedColumn(), TextColumn("{task.fields[eta]}"),
                               console=Console(stderr=True))
                self.bar.start()
                self.task = self.bar.add_task("validate", total=len(weights),
                                              case=next(iter(weights), ""), eta="")
            except ImportError:
                self.bar = None

    def eta(self) -> str:
        if not self.done:
            return "ETA —"
        weight, seconds = self.done, time.perf_counter() - self.start
        if self.first is not None and weight > self.first[0]:
            weight, seconds = weight - self.first[0], seconds - self.first[1]
        left = (self.total - self.done) * seconds / max(weight, 1e-9)
        return f"about {left:.0f} s left"

    def starting(self, name: str) -> None:
        if self.bar is not None:
            self.bar.update(self.task, case=name, eta=self.eta())

    def finished(self, k: int, name: str, result) -> None:
        self.done += self.weights[name]
        if self.first is None:
            self.first = (self.weights[name], time.perf_counter() - self.start)
        verdict = "pass" if result.passed else "FAIL"
        if self.bar is not None:
            self.bar.update(self.task, advance=1, eta=self.eta())
        elif not self.quiet:
            w = result.worst
            print(f"validate [{k}/{len(self.weights)}] {name}: {verdict} "
                  f"(worst {w.name}: {w.error:.3g} of {w.tolerance:.3g}; {result.seconds:.1f} s; "
                  f"{self.eta()})", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def run_case(name: str, quick: bool, debug: bool = False):
    """Run one case; an exception becomes a failed result (the report still gets written)."""
    from .registry import CASES
    from .result import CaseResult, Check
    start = time.perf_counter()
    try:
        result = CASES[name][0](quick)
    except Exception as exc:              # a crash is a failed case, shown in the report
        if debug:
            traceback.print_exc()
        text = " ".join(f"{type(exc).__name__}: {exc}".split())
        result = CaseResult(name, name, "", "", [Check("the case ran", float("inf"), 0.0,
                                                       "an exception", text)], [],
                            notes=f"The case raised {text}")
    result.seconds = time.perf_counter() - start
    return result


def main(argv: list[str]) -> int:
    opts = parse(argv)
    from .registry import CASES
    for name in opts.case:
        if name not in CASES:
            raise unknown("validation case", name, CASES, command="validate")
    names = opts.case or list(CASES)
    out = writable_folder(opts.out)
    progress = Progress({n: CASES[n][1 if opts.quick else 2] for n in names}, opts.quiet)
    results, start = [], time.perf_counter()
    try:
        for k, name in enumerate(names, 1):
            progress.starting(name)
            results.append(run_case(name, opts.quick, opts.debug))
            progress.finished(k, name, results[-1])
    finally:
        progress.close()
    from .report import PLOT_HINT, _pyplot, write
    paths = write(results, out, quick=opts.quick, seconds=time.perf_counter() - start)
    if not opts.quiet:
        failed = [r.name for r in results if not r.passed]
        if _pyplot() is None:
            print(f"validate: {PLOT_HINT}", file=sys.stderr)
        print(f"validate: {len(results) - len(failed)} of {len(results)} cases pass"
              + (f" (failed: {', '.join(failed)})" if failed else "")
              + f"; report {paths['html']}", file=sys.stderr)
    return 0 if all(r.passed for r in results) else 1
