"""Calibrating the rolling friction of the heap or drum template to an angle of repose.

    python examples/calibrate/study.py [--template heap|drum] [--target DEG] [--workers 2]

Runs ``jkrdem calibrate --template T --target angle=TARGET --max-runs 12 --seeds 3`` in
examples/calibrate/T_runs/ (not kept in git; a second call resumes every run), then writes the
report and copies its plot next to this file: T_results.json and T_calibration.png.

* heap (default target 24 deg): a quasi-2D heap of ~1200 spheres, ~20-50 s a run.
* drum (default target 30 deg): ~1200 spheres in a turning drum slice, ~40-80 s a run.

The acceptance: the angle reached lies within 1 degree of the target, in at most 12 search
runs; the uncertainty of the fitted mur comes from 3 more seeds of the insertion there.
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
TARGETS = {"heap": 24.0, "drum": 30.0}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--template", choices=sorted(TARGETS), default="heap")
    ap.add_argument("--target", type=float, help="angle of repose (degrees)")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    target = TARGETS[args.template] if args.target is None else args.target
    from jkrdem.tools.calibrate import calibrate, parse
    from jkrdem.tools.calibrate.driver import describe
    name = args.template
    out = HERE / f"{name}_runs"
    opts = parse(["--template", name, "--target", f"angle={target}", "--max-runs", "12",
                  "--seeds", "3", "--workers", str(args.workers), "--out", str(out)])
    start = time.time()
    report = calibrate(opts)
    # the runs' own times: a second call of this study resumes them and takes a second
    report["this_invocation_wall_s"] = round(time.time() - start, 1)
    report["run_seconds_total"] = round(sum(r["seconds"] or 0 for r in report["runs"]), 1)
    report["reached_within_1_degree"] = abs(report["response_at_fit"]["angle"] - target) <= 1
    for run in report["runs"]:            # paths relative to this folder, not this machine
        run["log"] = str(Path(run["log"]).relative_to(HERE))
    report["script"] = f"jkrdem/tools/calibrate/templates/{name}.in"
    report["plot"] = f"{name}_calibration.png"
    (HERE / f"{name}_results.json").write_text(json.dumps(report, indent=1) + "\n")
    shutil.copy(out / "calibration.png", HERE / f"{name}_calibration.png")
    print(describe(report))
    print(f"{report['run_seconds_total']:.0f} s in the runs, {report['this_invocation_wall_s']:.0f}"
          f" s now -> {name}_results.json, {name}_calibration.png")
    return 0 if report["reached_within_1_degree"] and report["search_runs"] <= 12 else 1


if __name__ == "__main__":
    sys.exit(main())
