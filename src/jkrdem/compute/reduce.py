"""``compute ID group reduce mode input1 input2 ...``: a global scalar (one input) or vector
(several) reducing per-atom attributes (x, vx, fx, radius, mass ...), per-atom computes
(``c_ID``, ``c_ID[i]``), per-atom fix values (``f_ID``, ``f_ID[i]``: ``fix ave/atom``) or
atom-style variables (``v_name``) over the group."""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from ..domain.reduce import extreme, partial, total
from .attributes import ATTRIBUTES, atom_values
from .base import Compute, column, parse_reference, peratom_source

MODES = ("sum", "min", "max", "ave", "sumsq", "avesq", "sumabs", "aveabs")


class Reduce(Compute):
    """Reduction of per-atom quantities over the group. An empty group gives 0 for sums and
    averages and NaN for min/max (there is no extreme value of nothing)."""
    style = "reduce"

    def __init__(self, id: str, group: str, mode: str, inputs: list[str]):
        super().__init__(id, group)
        if mode not in MODES:
            raise unknown("compute reduce mode", mode, MODES)
        if not inputs:
            raise InputError("compute reduce needs at least one input after the mode "
                             "(x, vx, fx, radius, mass, c_ID ...)")
        for word in inputs:
            ref = parse_reference(word)
            if ref is None:
                if word not in ATTRIBUTES:
                    raise unknown("compute reduce input", word,
                                  list(ATTRIBUTES) + ["c_ID", "c_ID[i]"])
            elif ref.kind == "v" and ref.index is not None:
                raise InputError(f"compute reduce input '{word}': write an atom-style variable "
                                 "as v_name", token=word)
        self.mode = mode
        self.inputs = list(inputs)
        self.scalar = len(inputs) == 1
        self.vector_size = 0 if self.scalar else len(inputs)
        self.extensive = mode in ("sum", "sumsq", "sumabs")

    def check(self, sim) -> None:
        super().check(sim)
        for word in self.inputs:
            ref = parse_reference(word)
            if ref is not None and ref.kind in ("c", "f"):
                peratom_source(sim, ref, word)
            elif ref is not None:
                _atom_variable(sim, ref.name, word)

    def _values(self, sim, word: str, rows: np.ndarray) -> np.ndarray:
        ref = parse_reference(word)
        if ref is None:
            return atom_values(sim, word, rows).astype(np.float64)
        if ref.kind == "v":
            return np.asarray(_atom_variable(sim, ref.name, word), dtype=np.float64)[rows]
        source = peratom_source(sim, ref, word)
        return np.asarray(column(np.asarray(source.compute_peratom(sim)), ref),
                          dtype=np.float64)[rows]

    def _reduce(self, a: np.ndarray, sim=None) -> float:
        if sim is not None and partial(sim):
            return self._reduce_ranks(a, sim)
        m = self.mode
        if a.size == 0:
            return float("nan") if m in ("min", "max") else 0.0
        if m == "sum":
            return float(a.sum())
        if m == "min":
            return float(a.min())
        if m == "max":
            return float(a.max())
        if m == "ave":
            return float(a.mean())
        if m == "sumsq":
            return float(np.dot(a, a))
        if m == "avesq":
            return float(np.dot(a, a) / a.size)
        if m == "sumabs":
            return float(np.abs(a).sum())
        return float(np.abs(a).mean())

    def _reduce_ranks(self, a: np.ndarray, sim) -> float:
        """The reduction over every rank's particles (in a run over MPI, domain/reduce.py)."""
        m = self.mode
        if m in ("min", "max"):
            largest = m == "max"
            own = (a.max() if largest else a.min()) if a.size else (
                -np.inf if largest else np.inf)
            value = float(extreme(sim, float(own), largest))
            return value if np.isfinite(value) else float("nan")
        if m in ("sum", "ave"):
            part = a.sum()
        elif m in ("sumsq", "avesq"):
            part = np.dot(a, a)
        else:
            part = np.abs(a).sum()
        summed, count = total(sim, np.array([float(part), float(a.size)]))
        if m.startswith("sum"):
            return float(summed)
        return float(summed / count) if count else 0.0

    def compute_vector(self, sim) -> np.ndarray:
        if self.scalar:
            return super().compute_vector(sim)
        rows = sim.group_rows(self.group)
        return np.array([self._reduce(self._values(sim, w, rows), sim) for w in self.inputs])

    def compute_scalar(self, sim) -> float:
        if not self.scalar:
            return super().compute_scalar(sim)
        rows = sim.group_rows(self.group)
        return self._reduce(self._values(sim, self.inputs[0], rows), sim)

    def describe(self) -> str:
        return f"{super().describe()} {self.mode} {' '.join(self.inputs)}"


def _atom_variable(sim, name: str, word: str):
    """Per-row values of an atom-style variable of the script layer."""
    variables = sim.variables
    if variables is None or getattr(variables, "style", lambda n: None)(name) != "atom":
        raise InputError(f"compute reduce input '{word}': no atom-style variable '{name}'",
                         token=word)
    return variables.evaluate_atom(name)
