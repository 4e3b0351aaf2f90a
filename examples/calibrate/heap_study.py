"""Calibrating the rolling friction of the heap template to a static angle of repose.

    python examples/calibrate/heap_study.py [--target 24] [--workers 2]

Runs ``jkrdem calibrate --template heap --target angle=TARGET --max-runs 12`` (each run a
quasi-2D heap of about 1200 JKR spheres, ~40 s on one core), in examples/calibrate/heap_runs/
(not kept in git), then copies the report and its plot next to this file:
heap_results.json and heap_calibration.png. The acceptance: the angle reached lies within 1
degree of the target, with at most 12 search runs; the fitted mur's uncertainty comes from 3
more seeds of the insertion at the fitted point.
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--target", type=float, default=24.0, help="angle of repose (degrees)")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    from jkrdem.tools.calibrate import calibrate, parse
    from jkrdem.tools.calibrate.driver import describe
    out = HERE / "heap_runs"
    opts = parse(["--template", "heap", "--target", f"angle={args.target}", "--max-runs", "12",
                  "--seeds", "3", "--workers", str(args.workers), "--out", str(out)])
    start = time.time()
    report = calibrate(opts)
    # the runs' own times: a rerun of this study resumes them and takes a second
    report["this_invocation_wall_s"] = round(time.time() - start, 1)
    report["run_seconds_total"] = round(sum(r["seconds"] or 0 for r in report["runs"]), 1)
    report["reached_within_1_degree"] = abs(report["response_at_fit"]["angle"]
                                            - args.target) <= 1.0
    for run in report["runs"]:            # paths relative to this folder, not this machine
        run["log"] = str(Path(run["log"]).relative_to(HERE))
    report["script"] = "jkrdem/tools/calibrate/templates/heap.in"
    (HERE / "heap_results.json").write_text(json.dumps(report, indent=1) + "\n")
    shutil.copy(out / "calibration.png", HERE / "heap_calibration.png")
    print(describe(report))
    print(f"{report['run_seconds_total']:.0f} s in the runs, {report['this_invocation_wall_s']:.0f}"
          " s now -> heap_results.json, heap_calibration.png")
    return 0 if report["reached_within_1_degree"] and report["search_runs"] <= 12 else 1


if __name__ == "__main__":
    sys.exit(main())
