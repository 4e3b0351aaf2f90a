"""Running the cases: one at a time, or spread over worker processes (``--jobs``), each worker
running whole families of cases (registry.py) so that the kernels a family compiles and the
runs it caches are shared. Numba compiles on one core, and from a cold cache compilation is
most of ``--quick``: two workers on two cores nearly halve it. Workers are forked where that
is safe and spawned where not (:func:`start_method`); with neither the cases run in this
process."""
from __future__ import annotations

import multiprocessing
import queue as queue_module
import time
import traceback

from .result import CaseResult, Check

COMPILE_S = 5.0      # seconds to compile one model kernel from a cold cache
BASE_S = 25.0        # the engine's own kernels, compiled once per process from a cold cache


def _info(entry, name):
    """(family, kernels) of a registry entry; a bare (run, quick_s, full_s) is its own family."""
    return (getattr(entry, "family", "") or name), getattr(entry, "kernels", 0)


def crashed(name: str, text: str) -> CaseResult:
    return CaseResult(name, name, "", "", [Check("the case ran", float("inf"), 0.0,
                                                 "an exception", text)], [],
                      notes=f"The case raised {text}")


def run_case(name: str, quick: bool, debug: bool = False) -> CaseResult:
    """Run one case; an exception becomes a failed result (the report still gets written)."""
    from .registry import CASES
    start = time.perf_counter()
    try:
        result = CASES[name][0](quick)
    except Exception as exc:              # a crash is a failed case, shown in the report
        if debug:
            traceback.print_exc()
        result = crashed(name, " ".join(f"{type(exc).__name__}: {exc}".split()))
    result.seconds = time.perf_counter() - start
    return result


def plan(names: list[str], quick: bool, jobs: int) -> list[list[str]]:
    """The cases of each worker: families kept whole, the most expensive first onto the least
    loaded worker (cost: expected seconds + COMPILE_S per kernel); registry order within."""
    from .registry import CASES
    families: dict[str, list[str]] = {}
    cost: dict[str, float] = {}
    for name in names:
        family, kernels = _info(CASES[name], name)
        families.setdefault(family, []).append(name)
        cost[family] = cost.get(family, 0.0) + CASES[name][1 if quick else 2] + \
            COMPILE_S * kernels
    workers: list[list[str]] = [[] for _ in range(max(1, min(jobs, len(families))))]
    loads = [0.0] * len(workers)
    for family in sorted(families, key=lambda f: -cost[f]):
        k = loads.index(min(loads))
        workers[k] += families[family]
        loads[k] += cost[family]
    order = {n: i for i, n in enumerate(names)}
    return [sorted(w, key=order.get) for w in workers]


def weights(names: list[str], quick: bool, jobs: int) -> dict[str, float]:
    """Expected seconds of each case from a cold cache (the ETA's weights): its run, its new
    kernels, and the engine's own compilation for the first case of each worker."""
    from .registry import CASES
    first = {g[0] for g in plan(names, quick, jobs) if g}
    return {n: CASES[n][1 if quick else 2] + COMPILE_S * _info(CASES[n], n)[1]
            + (BASE_S if n in first else 0.0) for n in names}


def start_method() -> str | None:
    """``fork`` while this process has not started numba's OpenMP threads, else ``spawn``:
    libgomp aborts a forked child that uses OpenMP once its parent has (validate called after
    a simulation ran in the same process: a notebook, a test session), and a spawned worker
    imports the cases afresh (~0.3 s). None: neither exists here."""
    import numba.np.ufunc.parallel as numba_parallel
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and not getattr(numba_parallel, "_is_initialized", True):
        return "fork"
    return "spawn" if "spawn" in methods else None


def _work(names, quick, debug, results):
    for name in names:
        results.put((name, run_case(name, quick, debug)))


def run_all(names: list[str], quick: bool, jobs: int, progress, debug: bool = False):
    """The results in ``names`` order; ``progress.finished(name, result)`` as each arrives."""
    groups = plan(names, quick, jobs)
    method = start_method()
    if len(groups) == 1 or method is None:
        progress.open()
        out = []
        for name in names:
            progress.starting(name)
            out.append(run_case(name, quick, debug))
            progress.finished(name, out[-1])
        return out
    ctx = multiprocessing.get_context(method)
    results = ctx.Queue()
    workers = [ctx.Process(target=_work, args=(g, quick, debug, results), daemon=True)
               for g in groups]
    for w in workers:                 # start them before the progress bar starts its thread
        w.start()
    progress.open()
    done: dict[str, CaseResult] = {}
    try:
        while len(done) < len(names):
            try:
                name, result = results.get(timeout=0.5)
            except queue_module.Empty:
                if not any(w.is_alive() for w in workers) and results.empty():
                    break             # a worker died without reporting its cases
                continue
            done[name] = result
            progress.finished(name, result)
    finally:
        for w in workers:
            w.join(timeout=5)
            if w.is_alive():
                w.terminate()
    for name in names:
        if name not in done:
            code = [w.exitcode for w, g in zip(workers, groups) if name in g][0]
            done[name] = crashed(name, f"its worker process ended (exit code {code}) before "
                                       "reporting a result")
            progress.finished(name, done[name])
    return [done[n] for n in names]
