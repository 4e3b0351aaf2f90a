"""``fix ave/atom``: per-atom averages on the schedule of ``averages.py``."""
from __future__ import annotations

import numpy as np

from ..compute.base import check_peratom, column, get_compute
from ..core.errors import InputError
from .averages import (ATTRIBUTES, PER_ATOM_FORMS, Averaging, check_frequency, fix_of,
                       reference, variable_style)
from .fix_print import variables_of


class AveAtom(Averaging):
    """``fix ID group ave/atom Nevery Nrepeat Nfreq value1 ...`` (LAMMPS): per-atom averages of
    ``x y z vx vy vz fx fy fz``, ``c_ID`` / ``c_ID[I]`` (per-atom computes), ``f_ID`` /
    ``f_ID[I]`` (per-atom values of fixes, another ave/atom) and ``v_name`` (atom-style
    variables), for the particles of the group (0 for the others). The running sums and the
    averages are per-atom fields of ``sim.state``, so they follow the particles through every
    reordering, and a particle inserted during an averaging window starts with a sum of 0 (its
    average counts the samples it was there for, over Nrepeat, as LAMMPS). Output: per-atom
    ``f_ID`` (one value) or ``f_ID[I]`` (:meth:`compute_peratom`), the last complete average."""

    style = "ave/atom"

    def __init__(self, id: str, group: str, nevery: int, nrepeat: int, nfreq: int,
                 values: list[str]):
        super().__init__(id, group, nevery, nrepeat, nfreq, values)
        self._refs = [None if w in ATTRIBUTES else reference(w, self.style, PER_ATOM_FORMS)
                      for w in self.values]
        self._sums = f"ave/atom {id} sums"
        self._averages = f"ave/atom {id}"

    @property
    def peratom_cols(self) -> int:
        return 0 if len(self.values) == 1 else len(self.values)

    @property
    def peratom_freq(self) -> int:
        return self.nfreq

    def setup(self, sim) -> None:
        s = sim.state
        width = (len(self.values),)
        for name in (self._sums, self._averages):
            if s.has_field(name) and s.field(name).shape[1:] != width:
                s.remove_field(name)
            if not s.has_field(name):
                s.add_field(name, width)
        super().setup(sim)

    def remove(self, sim) -> None:
        sim.state.remove_field(self._sums)
        sim.state.remove_field(self._averages)

    def check(self, sim, defined_only: bool = False) -> None:
        for word, ref in zip(self.values, self._refs):
            if ref is None:
                continue
            if ref.kind == "c":
                c = (sim.computes.get(ref.name) if defined_only
                     else get_compute(sim, ref.name, word))
                if c is None:           # defined_only: checked again at the run
                    continue
                check_peratom(c, ref, word)
            elif ref.kind == "f":
                fix = fix_of(sim, self.id, ref, word, defined_only, self.style)
                if fix is None:
                    continue
                cols = getattr(fix, "peratom_cols", None)
                if cols is None:
                    raise InputError(f"'{word}': fix {fix.id} has no per-atom values",
                                     token=word)
                if (cols == 0) != (ref.index is None) or (cols and not 1 <= ref.index <= cols):
                    want = f"f_{fix.id}" if cols == 0 else f"f_{fix.id}[1] .. f_{fix.id}[{cols}]"
                    raise InputError(f"'{word}': fix {fix.id} gives per-atom values as {want}",
                                     token=word)
                check_frequency(fix, self.nevery, word, "peratom_freq")
            else:
                style = variable_style(sim, ref.name, word, defined_only)
                if style is not None and style != "atom":
                    raise InputError(f"'{word}': fix ave/atom needs an atom-style variable, "
                                     f"'{ref.name}' is {style}", token=word)

    def _values(self, sim, word: str, ref) -> np.ndarray:
        """The value of every particle row (one array, no loop over particles)."""
        s = sim.state
        if ref is None:
            name, d = ATTRIBUTES[word]
            return getattr(s, name)[:, d]
        if ref.kind == "c":
            return column(np.asarray(sim.computes[ref.name].compute_peratom(sim)), ref)
        if ref.kind == "f":
            values = np.asarray(sim.fixes[ref.name].compute_peratom(sim))
            return values if values.ndim == 1 else values[:, ref.index - 1]
        return variables_of(sim).evaluate_atom(ref.name)

    def _accumulate(self, sim, first: bool) -> None:
        sums = sim.state.field(self._sums)
        if first:
            sums[:] = 0.0
        rows = sim.group_rows(self.group)
        for k, (word, ref) in enumerate(zip(self.values, self._refs)):
            sums[rows, k] += np.asarray(self._values(sim, word, ref), dtype=np.float64)[rows]

    def _complete(self, sim) -> None:
        s = sim.state
        s.field(self._averages)[:] = s.field(self._sums) / self.nrepeat

    def compute_peratom(self, sim) -> np.ndarray:
        s = sim.state
        if not s.has_field(self._averages):
            values = np.zeros((s.n, len(self.values)))
        else:
            values = s.field(self._averages).copy()
        return values[:, 0] if len(self.values) == 1 else values
