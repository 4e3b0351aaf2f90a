"""``jkrdem sweep``: one script run over the Cartesian product of variable values, each run a
child process in its own folder (``OUT/runs/NAME1=v1_NAME2=v2/``), in parallel on local
processes or a ``dask.distributed`` cluster; the named results of the runs are collected into
``OUT/results.csv`` (and .parquet, .png). Rerunning the same command resumes. docs/sweep.md."""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

from ... import __version__
from .backends import make_backend
from .grid import Case, cartesian, check_manifest, script_hash
from .options import USAGE, SweepOptions, parse
from .progress import Progress
from .results import table, write_csv, write_parquet, write_plot
from .runner import RunConfig, execute

__all__ = ["main", "sweep", "SweepOutcome", "RunConfig", "execute", "Case"]


@dataclass
class SweepOutcome:
    columns: list[str]
    rows: list[dict]
    launched: int            # runs started in this call (not the resumed ones)
    files: list[Path]


def sweep(opts: SweepOptions) -> SweepOutcome:
    out = Path(opts.out)
    out.mkdir(parents=True, exist_ok=True)
    sha = script_hash(opts.script)
    results = [[r.name, r.expr] for r in opts.results]
    check_manifest(out, {"script": str(opts.script), "script_sha256": sha,
                         "grid": opts.grid, "results": results, "jkrdem": __version__},
                   opts.fresh)
    config = RunConfig(opts.script, sha, out, results, opts.threads, opts.retries)
    cases = cartesian(opts.grid)
    backend = make_backend(opts.workers, opts.scheduler)
    progress = Progress(opts.quiet)
    if not opts.quiet:
        print(f"sweep: {len(cases)} runs of {opts.script.name} on {backend.describe()}, "
              f"in {out}/runs", file=sys.stderr)
    try:
        outcomes = execute(cases, config, backend, progress)
    finally:
        backend.close()
    columns, rows = table(cases, outcomes, out, [r.name for r in opts.results])
    files = [out / "results.csv"]
    write_csv(files[0], columns, rows)
    if write_parquet(out / "results.parquet", columns, rows):
        files.append(out / "results.parquet")
    names = list(opts.grid)
    if write_plot(out / "results.png", names, columns[len(names):-5], rows):
        files.append(out / "results.png")
    launched = sum(not o.get("resumed") for o in outcomes.values())
    return SweepOutcome(columns, rows, launched, files)


def main(argv: list[str]) -> int:
    opts = parse(argv)
    if opts.help:
        print(USAGE + "\n\nSee docs/sweep.md.")
        return 0
    outcome = sweep(opts)
    bad = [r for r in outcome.rows if r["status"] != "ok"]
    if not opts.quiet:
        print(f"sweep: {len(outcome.rows) - len(bad)} of {len(outcome.rows)} runs ok; "
              + ", ".join(str(f) for f in outcome.files), file=sys.stderr)
        for row in bad:
            print(f"sweep: failed: {row['log']}: {row['status']}: {row['error'][:200]}",
                  file=sys.stderr)
    return 3 if bad else 0
