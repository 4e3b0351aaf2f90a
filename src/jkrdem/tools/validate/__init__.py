"""``jkrdem validate [--out DIR] [--quick] [--case NAME ...] [--jobs N] [--quiet]``: run the
physics validation cases (registry.py) on the installed engine and write a report into DIR (default
``validation``): report.html (self-contained), one PNG per case and results.json.

Exit status 0 when every case passes, 1 when any fails; a bad option or an unwritable DIR is a
:class:`jkrdem.core.errors.InputError` (the command line prints it as one line, status 2).
Progress: a bar with the ETA on a terminal, one line per case otherwise, nothing with
``--quiet``. ``--jobs N`` (default 2 where there are two cores) spreads the case families
over worker processes (runner.py). ``--quick`` (few points, short runs, the kernels shared
between cases) takes one to two minutes from a cold numba cache, mostly compilation; the full
report a few minutes."""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from jkrdem.core.errors import InputError, unknown

from .runner import run_all, weights

USAGE = "jkrdem validate [--out DIR] [--quick] [--case NAME ...] [--jobs N] [--quiet]"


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
    p.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), metavar="N",
                   help="worker processes (default: 2 where there are 2 cores)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.add_argument("--debug", action="store_true", help="print a failing case's traceback")
    opts = p.parse_args(argv)
    if opts.jobs < 1:
        raise InputError(f"validate: --jobs must be at least 1, got {opts.jobs}",
                         token=str(opts.jobs))
    return opts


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
    """One bar (rich, on a terminal) or one line per case. The ETA: the expected seconds of the
    cases left (runner.weights: cold-cache estimates) scaled by how fast the finished cases ran
    against theirs, so a warm cache or a second worker shortens it as the run goes."""

    def __init__(self, weights: dict[str, float], quiet: bool):
        self.weights, self.quiet = weights, quiet
        self.total, self.done, self.start = sum(weights.values()), 0.0, time.perf_counter()
        self.bar = self.task = None
        self.count = 0

    def open(self) -> None:
        """Start the bar (on a terminal): after the workers are forked, as it runs a thread."""
        if not self.quiet and sys.stderr.isatty():
            try:
                from rich.console import Console
                from rich.progress import (BarColumn, Progress as Bar, TextColumn,
                                           TimeElapsedColumn)
                self.bar = Bar(TextColumn("validate {task.fields[case]}"), BarColumn(),
                               TextColumn("{task.completed}/{task.total} cases"),
                               TimeElapsedColumn(), TextColumn("{task.fields[eta]}"),
                               console=Console(stderr=True))
                self.bar.start()
                self.task = self.bar.add_task("validate", total=len(self.weights),
                                              case=next(iter(self.weights), ""), eta="")
            except ImportError:
                self.bar = None

    def eta(self) -> str:
        if not self.done:
            return "ETA —"
        left = (self.total - self.done) * (time.perf_counter() - self.start) / self.done
        return f"about {left:.0f} s left"

    def starting(self, name: str) -> None:
        if self.bar is not None:
            self.bar.update(self.task, case=name, eta=self.eta())

    def finished(self, name: str, result) -> None:
        self.count += 1
        k = self.count
        self.done += self.weights[name]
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


def main(argv: list[str]) -> int:
    opts = parse(argv)
    from .registry import CASES
    for name in opts.case:
        if name not in CASES:
            raise unknown("validation case", name, CASES, command="validate")
    names = opts.case or list(CASES)
    out = writable_folder(opts.out)
    progress = Progress(weights(names, opts.quick, opts.jobs), opts.quiet)
    start = time.perf_counter()
    try:
        results = run_all(names, opts.quick, opts.jobs, progress, opts.debug)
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
