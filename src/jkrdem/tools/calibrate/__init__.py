"""``jkrdem calibrate``: fits one or two parameters of a script (or of a shipped template:
pulloff, heap, drum) to measured targets, on the run machinery of ``jkrdem sweep``; reports the
fitted values with their seed-to-seed uncertainty and plots the response. docs/calibrate.md."""
from __future__ import annotations


from .options import CalibrateOptions, parse

__all__ = ["main", "calibrate", "CalibrateOptions", "parse"]


def calibrate(opts: CalibrateOptions) -> dict:
    from .driver import calibrate as run
    return run(opts)


def main(argv: list[str]) -> int:
    opts = parse(argv)
    if opts is None:          # --help, --list-templates
        return 0
    from .driver import describe
    report = calibrate(opts)
    print(describe(report))
    return 0 if report["converged"] else 3
