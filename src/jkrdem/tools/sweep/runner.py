"""Running the cases: each one a child process (:mod:`.worker`), so that a run that crashes
or is killed (out of memory, a signal) costs only that run, never the pool; a killed run is
started again up to ``retries`` times. :func:`run_case` is the unit of work of every backend
(a local thread or a dask worker), :func:`execute` drives a list of cases to their outcomes."""
from __future__ import annotations

import concurrent.futures as cf
import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from ...io.atomic import atomic_write
from .grid import Case
from .worker import RESULT

SCREEN = "screen.txt"


@dataclass
class RunConfig:
    """What every run of a sweep shares."""
    script: Path
    script_sha256: str
    out: Path
    results: list[list[str]] = field(default_factory=list)     # [name, expr]
    threads: int = 1
    retries: int = 1
    fixed: dict[str, str] = field(default_factory=dict)        # variables set in every run

    def run_dir(self, case: Case) -> Path:
        return self.out / "runs" / case.name

    def job(self, case: Case) -> dict:
        """The picklable description of one run (what a dask worker receives)."""
        spec = {"case": case.name, "script": str(self.script),
                "variables": {**self.fixed, **case.variables}, "results": self.results,
                "threads": self.threads, "script_sha256": self.script_sha256}
        return {"run_dir": str(self.run_dir(case).resolve()), "spec": spec,
                "retries": self.retries, "pythonpath": _package_root()}

    def finished(self, case: Case) -> dict | None:
        """The outcome of an earlier run of this case with this script and these results
        (the resume marker), else None; failed runs are run again."""
        record = read_result(self.run_dir(case))
        if (record is not None and record.get("status") == "ok"
                and record.get("script_sha256") == self.script_sha256
                and record.get("results_spec") == self.results
                and record.get("variables") == {**self.fixed, **case.variables}):
            return record
        return None


def _package_root() -> str:
    import jkrdem
    return str(Path(jkrdem.__file__).resolve().parents[1])


def read_result(run_dir: Path) -> dict | None:
    try:
        return json.loads((Path(run_dir) / RESULT).read_text())
    except (OSError, ValueError):
        return None


def run_case(job: dict) -> dict:
    """Run one case to its outcome (the record of result.json, or one made here for a run
    that left none): ``killed`` after a signal, retried ``retries`` times first."""
    run_dir = Path(job["run_dir"])
    run_dir.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    # the child imports the same jkrdem as this process, wherever it was started from
    env["PYTHONPATH"] = os.pathsep.join(p for p in (job["pythonpath"], env.get("PYTHONPATH"))
                                        if p)
    env.setdefault("NUMBA_NUM_THREADS", str(job["spec"]["threads"]))
    (run_dir / RESULT).unlink(missing_ok=True)
    start = time.time()
    attempt = 0
    while True:
        attempt += 1
        spec = {**job["spec"], "attempt": attempt}
        spec_path = run_dir / "spec.json"
        atomic_write(str(spec_path), json.dumps(spec, indent=1).encode())
        with open(run_dir / SCREEN, "w") as screen:
            rc = subprocess.call([sys.executable, "-m", "jkrdem.tools.sweep.worker",
                                  str(spec_path)], cwd=run_dir, env=env, stdout=screen,
                                 stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        record = read_result(run_dir)
        if record is not None:
            break
        if rc < 0 and attempt <= job["retries"]:
            continue
        why = (f"killed by signal {-rc}" if rc < 0 else f"the run process ended with status {rc}"
               " and no result")
        if rc < 0 and attempt > 1:
            why += f" ({attempt} attempts)"
        record = {"case": spec["case"], "variables": spec["variables"], "results": {},
                  "script_sha256": spec["script_sha256"], "results_spec": spec["results"],
                  "status": "killed" if rc < 0 else "crashed",
                  "error": why + _tail(run_dir / SCREEN)}
        break
    record["attempts"] = attempt
    record["wall_s"] = round(time.time() - start, 3)
    return record


def _tail(path: Path, n: int = 300) -> str:
    try:
        text = " ".join(path.read_text(errors="replace").split())
    except OSError:
        return ""
    return f"; last output: ...{text[-n:]}" if text else ""


def execute(cases: list[Case], config: RunConfig, backend, progress) -> dict[str, dict]:
    """Every case's outcome by name: those finished before are taken as they are (resume),
    the others are run on ``backend``; ``progress`` hears of each, and is ticked twice a
    second meanwhile (the per-run progress of the running ones)."""
    outcomes: dict[str, dict] = {}
    todo = []
    for case in cases:
        record = config.finished(case)
        if record is not None:
            record["resumed"] = True
            outcomes[case.name] = record
        else:
            todo.append(case)
    progress.start(len(cases), [(c.name, config.run_dir(c)) for c in todo])
    for case in todo:      # a screen file left by an earlier try is no progress of this one
        (config.run_dir(case) / SCREEN).unlink(missing_ok=True)
    pending = {backend.submit(config.job(c)): c for c in todo}
    try:
        while pending:
            done, _ = cf.wait(pending, timeout=0.5, return_when=cf.FIRST_COMPLETED)
            for future in done:
                case = pending.pop(future)
                try:
                    record = future.result()
                except Exception as exc:        # the backend lost it (a dask worker died)
                    record = {"case": case.name, "variables": case.variables, "results": {},
                              "status": "lost", "error": f"{type(exc).__name__}: {exc}"}
                record["resumed"] = False
                outcomes[case.name] = record
                progress.finished(case.name, record)
            progress.tick()
    finally:
        for future in pending:
            future.cancel()
        progress.close()
    return outcomes
