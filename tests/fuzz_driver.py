"""What the two fuzzers (restart and script) share: reading one driver process's batch."""
from __future__ import annotations

import json
import subprocess


def wait_batch(proc: subprocess.Popen, ncases: int, case_timeout: float, results: dict,
               tail: int) -> tuple[int | None, str]:
    """Wait for a driver process running ``ncases`` cases and store each case's JSON result
    line in ``results`` (by its ``k``). Returns (the case that was running when the process
    died or hung, or None; why, with the end of its stderr)."""
    try:
        stdout, stderr = proc.communicate(timeout=case_timeout * ncases + 120)
    except subprocess.TimeoutExpired:
        proc.kill()
        stdout, stderr = proc.communicate()
    started = None
    for line in stdout.splitlines():
        if line.startswith("START "):
            started = int(line.split()[1])
        elif line.startswith("{"):
            result = json.loads(line)
            results[result["k"]] = result
            started = None
    if started is None:
        if proc.returncode != 0:
            raise AssertionError(f"driver process failed: {stderr[-3000:]}")
        return None, ""
    why = ("hang (no result within the time limit)" if "Timeout" in stderr
           else f"the process ended with status {proc.returncode}"
           + (" (a signal)" if proc.returncode < 0 else ""))
    return started, f"{why}; its stderr ends: {stderr[-tail:]}"
