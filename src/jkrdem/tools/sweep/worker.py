"""One run of a sweep, in its own process (``python -m jkrdem.tools.sweep.worker SPEC``): the
script as ``jkrdem run`` runs it, in the run's folder, then the named results, written with the
run's status to ``result.json`` (atomically: its presence marks a finished run)."""
from __future__ import annotations

import importlib
import json
import os
import signal
import sys
import time
from pathlib import Path

from ...core.errors import InputError, JkrdemError
from ...io.atomic import atomic_write

RESULT = "result.json"
# a test hook, so that the tests can kill a run the way an out-of-memory killer does:
# "CASE:N[,CASE:N]" kills the first N attempts of run CASE
TEST_KILL = "JKRDEM_SWEEP_TEST_KILL"


def _test_kill(spec: dict) -> None:
    for rule in filter(None, os.environ.get(TEST_KILL, "").split(",")):
        case, _, times = rule.rpartition(":")
        if case == spec["case"] and spec["attempt"] <= int(times or 0):
            os.kill(os.getpid(), signal.SIGKILL)


def run_script(spec: dict):
    """The script run as ``jkrdem run`` runs it (its write confinement, its log file);
    returns the finished simulation and the script's ``quit`` status."""
    from ...cli import run_script as run_like_cli
    argv = [spec["script"], "--log", "log.jkrdem"]
    for name, value in spec["variables"].items():
        argv += ["-var", name, value]
    return run_like_cli(argv + ["--threads", str(spec["threads"])])


def evaluate(sim, results: list[list[str]]) -> dict:
    """Each ``[name, expr]``: an equal-style expression now, or ``py:module:function(sim)``;
    without any, every equal-style variable of the script that can be evaluated now."""
    out = {}
    if not results:
        store = sim.variables
        for name in store.names():
            if store.style(name) == "equal" and not name.startswith("_"):
                try:
                    out[name] = sim.extract_variable(name)
                except JkrdemError:
                    pass       # e.g. a variable of a compute that is gone: no column
        return out
    for k, (name, expr) in enumerate(results):
        if expr.startswith("py:"):
            module, _, func = expr[3:].partition(":")
            try:
                fn = getattr(importlib.import_module(module), func)
            except (ImportError, AttributeError) as exc:
                raise InputError(f"--result {name}: cannot load '{expr[3:]}': {exc}",
                                 token=expr) from None
            value = fn(sim)
        else:
            var = f"_sweep_result_{k}"
            try:
                sim.command(f'variable {var} equal "{expr}"')
                value = sim.extract_variable(var)
            except JkrdemError as err:
                raise InputError(f"--result {name}={expr}: {err}", token=expr) from None
        out[name] = float(value) if isinstance(value, (int, float)) else value
    return out


def main(argv: list[str]) -> int:
    spec_path = Path(argv[0]).resolve()
    spec = json.loads(spec_path.read_text())
    os.chdir(spec_path.parent)
    _test_kill(spec)
    start = time.time()
    record = {"case": spec["case"], "variables": spec["variables"],
              "script_sha256": spec["script_sha256"], "results_spec": spec["results"],
              "attempt": spec["attempt"], "status": "ok", "error": "", "results": {}}
    try:
        sim, status = run_script(spec)
        if status:
            record.update(status="failed", error=f"the script quit with status {status}")
        record["results"] = evaluate(sim, spec["results"])
    except JkrdemError as err:
        record.update(status="failed", error=" ".join(str(err).split()))
    except Exception as exc:       # an engine bug: reported in the table, not a lost pool
        record.update(status="failed", error=f"internal error: {type(exc).__name__}: {exc}")
    record["seconds"] = round(time.time() - start, 3)
    atomic_write(RESULT, (json.dumps(record, indent=1) + "\n").encode())
    print(f"sweep: {record['status']} {record['error']}".rstrip(), file=sys.stderr, flush=True)
    return 0 if record["status"] == "ok" else 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
