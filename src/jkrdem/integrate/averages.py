"""``fix ave/time`` (averages of global values), and the schedule it shares with
``fix ave/atom`` (per-atom averages, ``ave_atom.py``).

The schedule is LAMMPS's: the values are sampled on the Nrepeat steps, Nevery apart, that end
at each multiple of Nfreq (``Nevery 2 Nrepeat 3 Nfreq 100``: steps 96, 98, 100, 196, ...); the
average of those Nrepeat samples becomes the fix's output at the multiple of Nfreq and stays it
until the next one (0 before the first). A sample due at a run's set-up step (Nrepeat 1 and a
step that is a multiple of Nfreq, the fix not sampled there yet) is taken at the set-up, from
the state the run starts with. Its forces are those of the last force evaluation (the end of
the previous run, zero before the first): the fixes' ``setup`` comes before the set-up forces
in jkrdem, after them in LAMMPS. Between two multiples of Nfreq the output is the last average
(LAMMPS refuses to print it then in thermo: "not computed at compatible times").
``reset_timestep`` starts the schedule again from the new step (a partial average is dropped;
LAMMPS stops with "Invalid timestep reset"). The partial sums and the schedule are kept in
restarts (``state_dict``), so a continued run averages as the uninterrupted one.
"""
from __future__ import annotations

import json

import numpy as np

from ..compute.base import check_global, get_compute, global_value, parse_reference
from ..core.errors import InputError, unknown
from .fix_print import LineFile, variables_of
from .fixes import Fix

GLOBAL_FORMS = ("c_ID", "c_ID[I]", "f_ID", "f_ID[I]", "v_name")
ATTRIBUTES = {"x": ("x", 0), "y": ("x", 1), "z": ("x", 2), "vx": ("v", 0), "vy": ("v", 1),
              "vz": ("v", 2), "fx": ("f", 0), "fy": ("f", 1), "fz": ("f", 2)}
PER_ATOM_FORMS = tuple(ATTRIBUTES) + GLOBAL_FORMS
AVE_MODES = ("one", "running", "window")


def next_valid(step: int, nevery: int, nrepeat: int, nfreq: int, start: int = 0) -> int:
    """The first sampling step at or after ``step`` (LAMMPS ``nextvalid``): the start of the
    Nrepeat samples that end at the next multiple of Nfreq (not before ``start``), or ``step``
    itself when Nrepeat is 1 and ``step`` is such a multiple."""
    end = (step // nfreq) * nfreq + nfreq
    while end < start:
        end += nfreq
    if end - nfreq == step and nrepeat == 1:
        return step
    first = end - (nrepeat - 1) * nevery
    return first + nfreq if first < step else first


def reference(word: str, style: str, forms=GLOBAL_FORMS):
    """The Reference of a c_/f_/v_ value word, or InputError listing the forms."""
    if "[*]" in word or "*" in word.partition("[")[2]:
        raise InputError(f"fix {style} value '{word}': wildcards are not available; list the "
                         "columns one by one", token=word)
    ref = parse_reference(word)
    if ref is None or (ref.kind == "v" and ref.index is not None):
        raise unknown(f"fix {style} value", word, forms)
    return ref


def fix_of(sim, self_id: str, ref, word: str, defined_only: bool, style: str):
    fix = sim.fixes.get(ref.name)
    if ref.name == self_id:
        raise InputError(f"fix {self_id} ({style}) cannot average its own values", token=word)
    if fix is None and not defined_only:
        raise InputError(f"'{word}' refers to fix '{ref.name}', which is not defined",
                         token=word, allowed=sorted(sim.fixes))
    return fix


def variable_style(sim, name: str, word: str, defined_only: bool) -> str | None:
    store = sim.variables
    if store is None or name not in store:
        if defined_only:
            return None
        raise InputError(f"'{word}': variable '{name}' is not defined", token=word)
    return store.style(name)


def check_frequency(fix, nevery: int, word: str, attr: str) -> None:
    """A fix whose values change only every F steps (an average) can be read every k*F."""
    freq = getattr(fix, attr, None)
    if freq and nevery % freq:
        raise InputError(f"'{word}': fix {fix.id} computes its values every {freq} steps; "
                         f"Nevery {nevery} is not a multiple of it", token=word)


class Averaging(Fix):
    """What ``ave/time`` and ``ave/atom`` share: arguments, schedule, restart state."""

    style = ""

    def __init__(self, id: str, group: str, nevery: int, nrepeat: int, nfreq: int,
                 values: list[str], start: int = 0):
        super().__init__(id, group)
        for n, what in ((nevery, "Nevery"), (nrepeat, "Nrepeat"), (nfreq, "Nfreq")):
            if n < 1:
                raise InputError(f"fix {self.style}: {what} must be >= 1, got {n}", token=str(n))
        if nfreq % nevery or nrepeat * nevery > nfreq:
            raise InputError(f"fix {self.style}: Nfreq {nfreq} must be a multiple of Nevery "
                             f"{nevery} and at least Nevery*Nrepeat = {nevery * nrepeat}",
                             token=str(nfreq))
        if not values:
            raise InputError(f"fix {self.style} needs at least one value", token=str(nfreq))
        self.nevery, self.nrepeat, self.nfreq = int(nevery), int(nrepeat), int(nfreq)
        self.values = list(values)
        self.start = int(start)
        self._nvalid: int | None = None
        self._irepeat = 0
        self._stale_restart = False

    @property
    def global_freq(self) -> int:
        """Steps between two outputs (what another average reading this one checks)."""
        return self.nfreq

    def setup(self, sim) -> None:
        self.check(sim)
        if self._stale_restart:
            self._stale_restart = False
            sim.log(f"note: fix {self.id} ({self.style}): the restart holds the averages of a "
                    "fix of other arguments; this one starts afresh")
        if self._nvalid is None or self._nvalid < sim.step:
            self._irepeat = 0
            self._nvalid = next_valid(sim.step, self.nevery, self.nrepeat, self.nfreq,
                                      self.start)

    def setup_end(self, sim) -> None:
        # after the set-up forces, so that fx or a force compute sampled here is of this step
        if sim.step == self._nvalid:
            self._sample(sim)

    def check(self, sim, defined_only: bool = False) -> None:
        """The values refer to things that give what they must; ``defined_only``: only those
        defined already are checked (a fix line may come before a variable it uses)."""

    def next_due(self, hook: str, sim) -> int | None:
        if hook != "end_of_step":
            return None
        return sim.step if self._nvalid is None else self._nvalid

    def end_of_step(self, sim) -> None:
        if sim.step == self._nvalid:
            self._sample(sim)

    def reset_timestep(self, sim, old: int, new: int) -> None:
        self._nvalid = None
        self._irepeat = 0

    def _sample(self, sim) -> None:
        self._accumulate(sim, self._irepeat == 0)
        self._irepeat += 1
        if self._irepeat < self.nrepeat:
            self._nvalid += self.nevery
            return
        self._irepeat = 0
        self._nvalid = sim.step + self.nfreq - (self.nrepeat - 1) * self.nevery
        self._complete(sim)

    def _accumulate(self, sim, first: bool) -> None:
        raise NotImplementedError

    def _complete(self, sim) -> None:
        raise NotImplementedError

    def _params(self) -> str:
        return json.dumps(self.fingerprint())

    def state_dict(self) -> dict:
        return {"params": self._params(), "nvalid": self._nvalid, "irepeat": self._irepeat}

    def load_state(self, state: dict) -> None:
        if state.get("params") != self._params():
            self._stale_restart = True
            return
        self._nvalid = None if state["nvalid"] is None else int(state["nvalid"])
        self._irepeat = int(state["irepeat"])


class AveTime(Averaging):
    """``fix ID group ave/time Nevery Nrepeat Nfreq value1 ... [mode scalar|vector]
    [ave one|running|window M] [start S] [off M] [file F | append F] [format F] [title1 T]
    [title2 T] [title3 T]`` (LAMMPS). Values: ``c_ID`` / ``c_ID[I]`` (a compute's global
    scalar / vector element), ``f_ID`` / ``f_ID[I]`` (a fix's), ``v_name`` (an equal-style
    variable); with ``mode vector`` ``c_ID`` and ``f_ID`` are whole global vectors, averaged
    element by element. ``ave one``: the average of the Nrepeat samples; ``running``: the
    mean of all those averages so far; ``window M``: of the last M. ``off M``: value M is not
    averaged (its last sample). The group is not used (as LAMMPS).

    Output: ``f_ID`` (mode scalar, one value), ``f_ID[I]`` (mode scalar, value I; mode vector
    with one value, row I); :meth:`compute_array` (mode vector, several values: rows x values).
    ``file`` (``append``: after what the file holds): a header of ``#`` lines, then at every
    Nfreq step ``step v1 v2 ...`` (mode vector: ``step rows`` and one line ``row v1 v2 ...``
    per row), ``format`` (default ``%g``) each."""
    reads_global_state = True

    style = "ave/time"

    def __init__(self, id: str, nevery: int, nrepeat: int, nfreq: int, values: list[str], *,
                 mode: str = "scalar", ave: str = "one", window: int = 0, start: int = 0,
                 off=(), file: str | None = None, append: bool = False,
                 format: str | None = None, titles=(None, None, None), group: str = "all"):
        super().__init__(id, group, nevery, nrepeat, nfreq, values, start)
        if mode not in ("scalar", "vector"):
            raise unknown("fix ave/time mode", mode, ("scalar", "vector"))
        if ave not in AVE_MODES:
            raise unknown("fix ave/time ave setting", ave, AVE_MODES)
        if ave == "window" and window < 1:
            raise InputError(f"fix ave/time: ave window M needs M >= 1, got {window}",
                             token=str(window))
        self.mode, self.ave, self.window = mode, ave, int(window) if ave == "window" else 0
        self._refs = [reference(w, self.style) for w in self.values]
        for word, ref in zip(self.values, self._refs):
            if mode == "vector" and (ref.kind == "v" or ref.index is not None):
                raise InputError(f"fix ave/time mode vector: '{word}' is not a global vector "
                                 "(write c_ID or f_ID: jkrdem has no vector-style variables "
                                 "nor global arrays)", token=word)
        self.off = sorted({int(m) for m in off})
        for m in self.off:
            if not 1 <= m <= len(self.values):
                raise InputError(f"fix ave/time: off {m} is not one of the values "
                                 f"1..{len(self.values)}", token=str(m))
        self.file = file
        self.append = bool(append)
        self.format = format
        self.titles = list(titles)
        if format is not None:
            try:
                format % 1.5
            except (TypeError, ValueError):
                raise InputError(f"fix ave/time format '{format}' is not a C format of one "
                                 "number such as %.10g", token=format) from None
        self._fmt = " " + (format or "%g")
        self._off = np.array([k + 1 in self.off for k in range(len(self.values))])
        self._nrows: int | None = None if mode == "vector" else 0
        self._extensive = False
        self._vector = self._total = None
        self._norm = 0
        self._window: list = []
        self._iwindow = 0
        self._file = None if file is None else LineFile(
            id, file, self.append, f"fix ave/time {'append' if self.append else 'file'}",
            self._header())

    @property
    def extensive(self) -> bool:
        """A sum over atoms when every value is one (``thermo_modify norm yes`` divides it)."""
        return self._extensive

    def _header(self) -> str:
        t1, t2, t3 = self.titles
        lines = [t1 if t1 is not None else f"# Time-averaged data for fix {self.id}"]
        if self.mode == "scalar":
            lines.append(t2 if t2 is not None else "# TimeStep " + " ".join(self.values))
        else:
            lines.append(t2 if t2 is not None else "# TimeStep Number-of-rows")
            lines.append(t3 if t3 is not None else "# Row " + " ".join(self.values))
        return "\n".join(lines) + "\n"

    # -- values ------------------------------------------------------------------------
    def check(self, sim, defined_only: bool = False) -> None:
        extensive, rows = [], []
        for word, ref in zip(self.values, self._refs):
            if ref.kind == "c":
                c = (sim.computes.get(ref.name) if defined_only
                     else get_compute(sim, ref.name, word))
                if c is None:           # defined_only: checked again at the run
                    continue
                if self.mode == "scalar":
                    check_global(c, ref, word)
                elif not c.vector_size:
                    raise InputError(f"'{word}': compute {c.id} ({c.style}) has no global "
                                     "vector (mode vector)", token=word)
                else:
                    rows.append((word, c.vector_size))
                extensive.append(bool(c.extensive))
            elif ref.kind == "f":
                fix = fix_of(sim, self.id, ref, word, defined_only, self.style)
                if fix is None:
                    continue
                need = "compute_scalar" if ref.index is None and self.mode == "scalar" \
                    else "compute_vector"
                if not hasattr(fix, need):
                    what = "global scalar" if need == "compute_scalar" else "global vector"
                    raise InputError(f"fix {ref.name} provides no {what} for '{word}'",
                                     token=word)
                check_frequency(fix, self.nevery, word, "global_freq")
                if self.mode == "vector" and not defined_only:
                    rows.append((word, len(fix.compute_vector(sim))))
                extensive.append(bool(getattr(fix, "extensive", False)))
            else:
                style = variable_style(sim, ref.name, word, defined_only)
                if style == "atom":
                    raise InputError(f"'{word}' is an atom-style variable; fix ave/time "
                                     "averages one number (per-atom averages: fix ave/atom)",
                                     token=word)
                extensive.append(False)
        if defined_only:
            return
        self._extensive = all(extensive)
        if self.mode == "vector":
            if len({n for _, n in rows}) > 1:
                raise InputError("fix ave/time mode vector: the vectors have different lengths: "
                                 + ", ".join(f"{w} has {n}" for w, n in rows), token=rows[-1][0])
            if self._nrows is not None and self._nrows != rows[0][1]:
                self._vector = self._total = None    # the vectors changed size: start again
                self._norm, self._window, self._iwindow, self._irepeat = 0, [], 0, 0
            self._nrows = rows[0][1]

    def _evaluate(self, sim) -> np.ndarray:
        out = []
        for word, ref in zip(self.values, self._refs):
            if self.mode == "vector":
                source = sim.computes[ref.name] if ref.kind == "c" else sim.fixes[ref.name]
                vec = np.asarray(source.compute_vector(sim), dtype=np.float64)
                if vec.shape != (self._nrows,):
                    raise InputError(f"fix {self.id} (ave/time): '{word}' has {vec.size} "
                                     f"values now, {self._nrows} at the set-up", token=word)
                out.append(vec)
            elif ref.kind == "v":
                out.append(float(variables_of(sim).number(ref.name)))
            else:
                out.append(global_value(sim, ref, word)[0])
        return np.column_stack(out) if self.mode == "vector" else np.array(out)

    def _accumulate(self, sim, first: bool) -> None:
        values = self._evaluate(sim)
        if first or self._vector is None:
            self._vector = np.zeros_like(values)
        self._vector = np.where(self._off, values, self._vector + values)

    def _complete(self, sim) -> None:
        mean = np.where(self._off, self._vector, self._vector / self.nrepeat)
        if self._total is None or self.ave == "one":
            self._total = np.zeros_like(mean)
            self._norm = 0
        if self.ave == "one":
            self._total, self._norm = mean, 1
        elif self.ave == "running":
            self._total = self._total + mean
            self._norm += 1
        else:
            self._total = self._total + mean
            if len(self._window) == self.window:
                self._total = self._total - self._window[self._iwindow]
                self._window[self._iwindow] = mean
            else:
                self._window.append(mean)
            self._iwindow = (self._iwindow + 1) % self.window
            self._norm = len(self._window)
        self._total = np.where(self._off, mean * self._norm, self._total)
        if self._file is not None:
            self._file.write(sim, self._line(sim.step))

    def _line(self, step: int) -> str:
        result = self.compute_array(None) if self.mode == "vector" else self._result()
        if self.mode == "scalar":
            return f"{step}" + "".join(self._fmt % v for v in result.tolist()) + "\n"
        rows = [f"{i + 1}" + "".join(self._fmt % v for v in row) + "\n"
                for i, row in enumerate(result.tolist())]
        return f"{step} {len(rows)}\n" + "".join(rows)

    # -- outputs -----------------------------------------------------------------------
    def _result(self) -> np.ndarray:
        if self._total is None or not self._norm:
            shape = (self._nrows or 0, len(self.values)) if self.mode == "vector" \
                else (len(self.values),)
            return np.zeros(shape)
        return self._total / self._norm

    def compute_scalar(self, sim) -> float:
        if self.mode != "scalar" or len(self.values) != 1:
            n = len(self.values) if self.mode == "scalar" else self._nrows
            raise InputError(f"fix {self.id} (ave/time) gives a global vector of {n} values: "
                             f"write f_{self.id}[1] .. f_{self.id}[{n}]", token=f"f_{self.id}")
        return float(self._result()[0])

    def compute_vector(self, sim) -> np.ndarray:
        if self.mode == "scalar" and len(self.values) == 1:
            raise InputError(f"fix {self.id} (ave/time) gives a global scalar: write "
                             f"f_{self.id}", token=f"f_{self.id}")
        if self.mode == "vector" and len(self.values) > 1:
            raise InputError(f"fix {self.id} (ave/time) gives a global array ({self._nrows} "
                             f"rows x {len(self.values)} values): f_{self.id}[I][J] is not "
                             "available; average one vector per fix to get f_ID[I]",
                             token=f"f_{self.id}")
        result = self._result()
        return result[:, 0].copy() if self.mode == "vector" else result

    def compute_array(self, sim) -> np.ndarray:
        """Mode vector: the averages, one row per vector element, one column per value."""
        if self.mode != "vector":
            raise InputError(f"fix {self.id} (ave/time) is mode scalar: it has no array")
        return self._result()

    # -- restarts ------------------------------------------------------------------------
    def state_dict(self) -> dict:
        state = super().state_dict()
        state.update(vector=None if self._vector is None else self._vector.tolist(),
                     total=None if self._total is None else self._total.tolist(),
                     norm=self._norm, window=[w.tolist() for w in self._window],
                     iwindow=self._iwindow, rows=self._nrows)
        return state

    def load_state(self, state: dict) -> None:
        super().load_state(state)
        if self._stale_restart:
            return
        as_array = (lambda v: None if v is None else np.array(v, dtype=np.float64))
        self._vector, self._total = as_array(state["vector"]), as_array(state["total"])
        self._norm, self._iwindow = int(state["norm"]), int(state["iwindow"])
        self._window = [np.array(w, dtype=np.float64) for w in state["window"]]
        self._nrows = state["rows"]
