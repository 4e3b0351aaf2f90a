"""What a run tells its user: the start-up summary per type pair, time-step checks against the
Rayleigh and Hertz contact times (docs/spec.md §9), the progress bar, the end-of-run summary, and
the likely cause of a blow-up. Functions of a :class:`~jkrdem.Simulation`, kept out of its class
so the step loop stays readable."""
from __future__ import annotations

import time

import numba
import numpy as np

from .contact.summary import hertz_time, pair_lines, smallest_pair, wall_lines
from .contact import registry
from .integrate import kernels


def run_summary(sim, steps: int, seconds: float) -> None:
    """What LAMMPS prints after a run (loop time, neighbour builds), plus the contacts."""
    n = sim.state.n
    threads = numba.get_num_threads()
    domain = getattr(sim, "domain", None)
    on = (f"{domain.size} ranks x {threads} thread(s)" if domain is not None
          else f"{threads} thread(s)")
    sim.log(f"Loop time of {seconds:.4g} s on {on} for {steps} steps with {n} particles "
            f"({n * steps / max(seconds, 1e-12):.3g} particle-steps/s)")
    if domain is not None:
        sim.log(f"Decomposition: {domain.grid.describe()} grid of subdomains; {domain.builds} "
                f"exchanges, {domain.migrated} particles migrated, {domain.ghost_count} ghosts "
                "on rank 0 at the last")
    walls = sum(f.contact_count(sim) for f in sim.fixes.values()
                if callable(getattr(f, "contact_count", None)))
    if n and sim.pair is not None:
        c = sim.contact_stats()
        # only a normal model that declares a neck holds contacts apart; wall contacts are
        # counted apart, as LIGGGHTS' pair and wall statistics are
        neck = (f", {c['neck_contacts']} held in the JKR neck"
                if registry.get("normal", sim.pair.model.normal).neck else "")
        sim.log(f"Contacts: {c['contacts']} between particles (mean coordination "
                 f"{c['coordination']:.3g}{neck}), {walls} with walls; neighbour list builds: "
                 f"{sim.neighbor.builds}")
    elif n and walls:
        sim.log(f"Contacts: {walls} with walls")


def run_with_progress(sim, steps: int) -> None:
    from rich.progress import (BarColumn, Progress, TaskProgressColumn, TextColumn,
                               TimeRemainingColumn)
    columns = (TextColumn("step {task.fields[step]}"), BarColumn(), TaskProgressColumn(),
               TextColumn("{task.fields[rate]} steps/s"), TextColumn("t = {task.fields[t]}"),
               TimeRemainingColumn())
    start = time.perf_counter()
    with Progress(*columns, transient=False) as bar:
        task = bar.add_task("run", total=steps, step=sim.step, rate="-", t=f"{sim.time:.4g}")
        done = 0
        last = start
        while done < steps:
            sim.advance()
            done += 1
            now = time.perf_counter()
            if now - last > 0.2 or done == steps:
                rate = done / max(now - start, 1e-12)
                bar.update(task, completed=done, step=sim.step, rate=f"{rate:.0f}",
                           t=f"{sim.time:.4g}")
                last = now


class ScriptProgress:
    """A whole script's progress, when its run lengths are known from its text
    (:func:`jkrdem.script.steps.script_steps`): the runs report their steps here, the ETA comes
    from the steps per second of the runs so far. On a terminal one bar spans every run of
    the script (started at the first run, closed by :meth:`close` when the script ends)."""

    def __init__(self, total: int):
        self.total = int(total)
        self.done = 0
        self.seconds = 0.0           # spent in runs (set-up between runs is not counted)
        self._bar = None
        self._task = None
        self._logged_tenth = 0

    def fraction(self, extra: int = 0) -> float:
        return min(1.0, (self.done + extra) / max(self.total, 1))

    def left(self, extra: int = 0, extra_seconds: float = 0.0) -> float:
        done, seconds = self.done + extra, self.seconds + extra_seconds
        return max(self.total - done, 0) * seconds / done if done else float("nan")

    def text(self, extra: int = 0, extra_seconds: float = 0.0) -> str:
        return (f"script {100 * self.fraction(extra):.0f}% of {self.total} steps, "
                f"{_duration(self.left(extra, extra_seconds))} left")

    def finish_run(self, steps: int, seconds: float) -> None:
        self.done += steps
        self.seconds += seconds

    def bar(self):
        if self._bar is None:
            from rich.progress import (BarColumn, Progress, TaskProgressColumn, TextColumn,
                                       TimeRemainingColumn)
            columns = (TextColumn("script: step {task.fields[step]}"), BarColumn(),
                       TaskProgressColumn(), TextColumn("{task.fields[rate]} steps/s"),
                       TextColumn("t = {task.fields[t]}"), TimeRemainingColumn())
            from rich.console import Console
            # soft_wrap: the thermo and summary lines printed between runs stay whole lines
            self._bar = Progress(*columns, transient=False, console=Console(soft_wrap=True))
            self._bar.start()
            self._task = self._bar.add_task("script", total=self.total, step=0, rate="-",
                                            t="0")
        return self._bar, self._task

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
            self._bar = None


def run_in_script_bar(sim, steps: int, script: ScriptProgress) -> None:
    """A run on a terminal inside a script whose length is known: the script's one bar."""
    bar, task = script.bar()
    start = last = time.perf_counter()
    done = 0
    while done < steps:
        sim.advance()
        done += 1
        now = time.perf_counter()
        if now - last > 0.2 or done == steps:
            rate = (script.done + done) / max(script.seconds + now - start, 1e-12)
            bar.update(task, completed=min(script.done + done, script.total), step=sim.step,
                       rate=f"{rate:.0f}", t=f"{sim.time:.4g}")
            last = now


PROGRESS_AFTER_S = 2.0           # a run shorter than this says nothing in a batch log
SCRIPT_PROGRESS_AFTER_S = 2.0    # nor a script whose runs have taken less time so far


def run_with_progress_lines(sim, steps: int, script: ScriptProgress | None = None) -> None:
    """Progress without a terminal (a batch job's log): the run in tenths, and after each
    tenth, once the run has lasted ``PROGRESS_AFTER_S``, one line with steps/s and the time
    left; with a whole script's progress also the script's share and time left, and a line
    each time the script passes another tenth (a script of many short runs). The step loop
    itself is the plain one (no per-step work added)."""
    start = time.perf_counter()
    done = 0
    for tenth in range(1, 11):
        target = steps * tenth // 10
        for _ in range(target - done):
            sim.advance()
        done = target
        if done == 0:           # a run shorter than ten steps: its first tenths are empty
            continue
        elapsed = time.perf_counter() - start
        run_line = done < steps and elapsed >= PROGRESS_AFTER_S
        script_line = False
        if (script is not None and done < steps
                and script.seconds + elapsed >= SCRIPT_PROGRESS_AFTER_S):
            reached = int(10 * script.fraction(done))
            if reached > script._logged_tenth and script.fraction(done) < 1.0:
                script._logged_tenth = reached
                script_line = True
        if not (run_line or script_line):
            continue
        rate = done / max(elapsed, 1e-12)
        text = (f"progress: step {sim.step} ({100 * done // steps}% of this run of {steps}), "
                f"{rate:.4g} steps/s, {_duration((steps - done) / rate)} left")
        if script is not None and script.total != steps:   # a one-run script: said already
            text += "; " + script.text(done, elapsed)
        sim.log(text)


def _duration(seconds: float) -> str:
    if not np.isfinite(seconds):
        return "? s"
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    if seconds < 3600:
        return f"{seconds // 60} min {seconds % 60:02d} s"
    return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"


def likely_cause(sim) -> str:
    frac = sim.dt / sim.rayleigh_time() if sim.state.n else float("nan")
    return (f"the time step {sim.dt:g} is too large ({100 * frac:.3g}% of the Rayleigh "
            "time; keep it below 20%) or particles started overlapping")


def typical_radius(sim) -> np.ndarray:
    s = sim.state
    out = np.zeros(sim.ntypes)
    for t in range(sim.ntypes):
        sel = s.type == t + 1
        out[t] = s.radius[sel].mean() if sel.any() else 0.0
    return out


def report_setup(sim) -> None:
    if sim.state.n == 0 or not sim.materials.has("youngsModulus"):
        return
    key = (sim.pair.model if sim.pair else None, sim.dt, sim.ntypes,
           tuple((f.id, getattr(f, "model", None)) for f in sim.fixes.values()))
    if sim.summary_changed(key):
        typical = typical_radius(sim, )
        if sim.pair is not None:
            sim.log(f"contact model: {sim.pair.model.describe()}")
            for line in pair_lines(sim.pair.model, sim.pair.coef, typical):
                sim.log("  " + line)
        for fix in sim.fixes.values():
            for material_type in getattr(fix, "wall_material_types", ()):
                for line in wall_lines(fix.id, fix.model, fix.coef, typical, material_type):
                    sim.log("  " + line)
        check_timestep(sim, first=True)
    grids = sim.neighbor.grids
    if grids is not None:
        text = f"neighbour list: skin {sim.neighbor.skin:g}, {grids.describe()}"
        if grids.count > 1 and sim.summary_changed(text, "neighbour"):
            sim.log(text)


def check_timestep(sim, first: bool) -> None:
    t_r = sim.rayleigh_time()
    frac = sim.dt / t_r
    if first:
        sim.log(f"time step {sim.dt:g} = {100 * frac:.3g}% of the Rayleigh time {t_r:.6g}")
    if frac > 1.0:
        sim.warn(f"time step {sim.dt:g} is {100 * frac:.0f}% of the Rayleigh time {t_r:.4g}: "
                  "the run is very likely unstable (keep it below 20%)", once=False)
    elif frac > 0.2 * (1 + 1e-6) and first:
        sim.warn(f"time step {sim.dt:g} is {100 * frac:.0f}% of the Rayleigh time {t_r:.4g} "
                  "(recommended: below 20%)")
    v_max = float(kernels.max_speed(sim.state.v))
    # the Hertz contact time says nothing about a linear spring (hooke: its time is fixed)
    if first and v_max > 0.0 and sim.pair is not None and sim.pair.model.normal != "hooke":
        check_contact_time(sim, v_max)


def check_contact_time(sim, v_max: float) -> None:
    c, R, m = smallest_pair(sim.state, sim.pair.coef)
    t_hertz = hertz_time(c, R, m, v_max)
    sim.log(f"Hertz contact time at the current largest speed {v_max:.4g}: {t_hertz:.4g} "
             f"(time step = {100 * sim.dt / t_hertz:.3g}% of it)")
    if sim.dt > 0.1 * t_hertz:
        sim.warn(f"time step {sim.dt:g} exceeds 10% of the Hertz contact time {t_hertz:.4g}")
    for decl in registry.chosen(sim.pair.model):
        why = decl.resolution(c, R, sim.dt, v_max) if decl.resolution is not None else ""
        if why:
            sim.warn(why)


def end_of_run_checks(sim) -> None:
    if sim.state.n and sim.materials.has("youngsModulus"):
        if sim.dt / sim.rayleigh_time() > 1.0:
            check_timestep(sim, first=False)
