"""Thermodynamic output (``thermo``, ``thermo_style``, ``thermo_modify``) and the thermo keywords
that equal-style variables use.

:func:`thermo_keyword` evaluates one keyword (``step``, ``ke``, ``c_ID``, ``c_ID[2]``, ``f_ID[1]``,
``v_name`` ...). :class:`Thermo` prints, through ``sim.log``, a header and one aligned row at the
set-up of every run (the run's first step), every ``N`` steps, and at the last step of the run
(once, also when it is a multiple of N). ``thermo 0`` prints only the first and last step of
each run, as LAMMPS.

jkrdem's default style ``one`` is ``step atoms ke`` (LAMMPS' ``one`` has temperature and pressure,
which a granular run has no use for).
"""
from __future__ import annotations

import time

import numpy as np

from ..compute.base import check_global, get_compute, global_value, parse_reference
from ..core.errors import InputError, unknown
from .outputs import NEVER, FormatSettings, Output

THERMO_ID = "thermo"           # the key of the thermo output in sim.outputs
STYLES = {"one": ("step", "atoms", "ke")}

# keyword -> (column header, integer?, extensive?)
KEYWORDS = {
    "step": ("Step", True, False),
    "elapsed": ("Elapsed", True, False),
    "elaplong": ("Elaplong", True, False),
    "time": ("Time", False, False),
    "dt": ("Dt", False, False),
    "cpu": ("CPU", False, False),
    "atoms": ("Atoms", True, False),
    "ke": ("KinEng", False, True),
    "vol": ("Volume", False, False),
    "lx": ("Lx", False, False), "ly": ("Ly", False, False), "lz": ("Lz", False, False),
    "xlo": ("Xlo", False, False), "xhi": ("Xhi", False, False),
    "ylo": ("Ylo", False, False), "yhi": ("Yhi", False, False),
    "zlo": ("Zlo", False, False), "zhi": ("Zhi", False, False),
    "contacts": ("Contacts", True, False),          # jkrdem: particle-particle contacts now
    "neck_contacts": ("NeckContacts", True, False),  # jkrdem: of those, held in the JKR neck
    "coordination": ("Coord", False, False),        # jkrdem: mean contacts per particle
}
_REFERENCE_FORMS = ("c_ID", "c_ID[i]", "f_ID", "f_ID[i]", "v_name")
_VARIABLE_METHODS = ("number", "evaluate_numeric")   # script/variables.py: Variables.number


def thermo_keywords() -> list[str]:
    return list(KEYWORDS) + list(_REFERENCE_FORMS)


def _thermo_of(sim):
    out = sim.outputs.get(THERMO_ID)
    return out if isinstance(out, Thermo) else None


def variable_value(sim, name: str) -> float:
    """Numeric value of variable ``name`` from the script layer's store (``sim.variables``)."""
    store = sim.variables
    if store is None:
        raise InputError(f"variable '{name}' is not defined (no variables exist)", token=name)
    for method in _VARIABLE_METHODS:
        fn = getattr(store, method, None)
        if callable(fn):
            return float(fn(name))
    raise InputError(f"the variable store cannot evaluate '{name}'", token=name)


def _value(sim, word: str) -> tuple[float, bool, bool]:
    """(value, is_integer, extensive) of a thermo keyword."""
    if word in KEYWORDS:
        _, is_int, ext = KEYWORDS[word]
        return _builtin(sim, word), is_int, ext
    ref = parse_reference(word)
    if ref is None:
        raise unknown("thermo keyword", word, thermo_keywords())
    if ref.kind == "v":
        if ref.index is not None:
            raise InputError(f"'{word}': vector-style variables are not available", token=word)
        return variable_value(sim, ref.name), False, False
    value, ext = global_value(sim, ref, word)
    return value, False, ext


def _builtin(sim, word: str) -> float:
    s = sim.state
    if word == "step":
        return sim.step
    if word in ("elapsed", "elaplong"):
        th = _thermo_of(sim)
        start = th.run_start_step if th is not None and th.run_start_step is not None else sim.step
        if word == "elaplong" and th is not None and th.first_run_step is not None:
            start = th.first_run_step
        return sim.step - start
    if word == "time":
        return sim.time
    if word == "dt":
        return sim.dt
    if word == "cpu":
        th = _thermo_of(sim)
        return 0.0 if th is None or th.run_start_time is None else \
            time.perf_counter() - th.run_start_time
    if word == "atoms":
        return s.n
    if word == "ke":
        v = s.v
        return float(0.5 * np.dot(s.mass, np.einsum("ij,ij->i", v, v)))
    if word in ("contacts", "neck_contacts", "coordination"):
        if s.n == 0:
            return 0
        stats = sim.contact_stats()
        return stats[word]
    box = sim.box
    if box is None:
        raise InputError(f"thermo keyword '{word}' needs the box (create_box first)", token=word)
    if word == "vol":
        return box.volume()
    if word in ("lx", "ly", "lz"):
        return float(box.length["xyz".index(word[1])])
    d = "xyz".index(word[0])
    return float(box.lo[d] if word.endswith("lo") else box.hi[d])


def thermo_keyword(sim, word: str, *, norm: bool = False) -> float:
    """Value of one thermo keyword now; ``norm`` divides extensive ones by the atom count."""
    value, _, ext = _value(sim, word)
    if norm and ext and sim.state.n:
        value /= sim.state.n
    return float(value)


def check_keyword(sim, word: str) -> None:
    """Raise InputError if ``word`` is not a thermo keyword or refers to nothing defined."""
    if word in KEYWORDS:
        return
    ref = parse_reference(word)
    if ref is None:
        raise unknown("thermo keyword", word, thermo_keywords())
    if ref.kind == "c":
        check_global(get_compute(sim, ref.name, word), ref, word)
    elif ref.kind == "f" and ref.name not in sim.fixes:
        raise InputError(f"'{word}' refers to fix '{ref.name}', which is not defined",
                         token=ref.name, allowed=sorted(sim.fixes))


class Thermo(FormatSettings, Output):
    """The thermo table. ``keywords`` as ``thermo_style custom``; ``every`` as ``thermo N``."""

    INT_WIDTH, FLOAT_WIDTH = 10, 14
    FORMAT_COMMAND, FORMAT_WHAT, FORMAT_ITEM = "thermo_modify", "thermo", "keyword"
    FORMAT_KINDS = ("line", "int", "float", "N", "none")
    FORMAT_EXAMPLE = "%12.6e"

    def __init__(self, every: int = 0, keywords=STYLES["one"]):
        self.n = 0
        self.set_every(every)
        if not keywords:
            raise InputError("thermo_style custom needs at least one keyword",
                             allowed=thermo_keywords())
        for word in keywords:
            if word not in KEYWORDS and parse_reference(word) is None:
                raise unknown("thermo keyword", word, thermo_keywords())
        self.keywords = list(keywords)
        self.norm = False
        self.lost = "ignore"
        self.flush = True
        self.line_format: list[str] | None = None
        self.int_format: str | None = None
        self.float_format: str | None = None
        self.column_formats: dict[int, str] = {}
        self.run_start_step: int | None = None
        self.first_run_step: int | None = None
        self.run_start_time: float | None = None
        self._last: int | None = None

    # -- settings -------------------------------------------------------------------------
    def set_every(self, n: int) -> None:
        n = int(n)
        if n < 0:
            raise InputError(f"thermo needs N >= 0, got {n}", token=str(n))
        self.n = n

    @property
    def every(self) -> int:
        return self.n if self.n > 0 else NEVER

    def _format_items(self) -> list[str]:
        return self.keywords

    # -- output ---------------------------------------------------------------------------
    def headers(self) -> list[str]:
        return [KEYWORDS[w][0] if w in KEYWORDS else w for w in self.keywords]

    def values(self, sim) -> list[tuple[float, bool]]:
        out = []
        n = sim.state.n
        for word in self.keywords:
            value, is_int, ext = _value(sim, word)
            if self.norm and ext and n:
                value = value / n
            out.append((value, is_int))
        return out

    def _widths(self) -> list[int]:
        ints = [w in KEYWORDS and KEYWORDS[w][1] for w in self.keywords]
        return [max(self.INT_WIDTH if i else self.FLOAT_WIDTH, len(h))
                for i, h in zip(ints, self.headers())]

    def _cell(self, k: int, value: float, is_int: bool) -> str:
        fmt = self.column_formats.get(k + 1)
        if fmt is None and self.line_format is not None:
            fmt = self.line_format[k]
        if fmt is None:
            fmt = self.int_format if is_int else self.float_format
        if fmt is None:
            return f"{int(value):d}" if is_int else f"{value:.8g}"
        try:
            return fmt % (int(value) if is_int and "d" in fmt else value)
        except (TypeError, ValueError):
            raise InputError(f"thermo format '{fmt}' does not fit the value {value!r} of "
                             f"'{self.keywords[k]}'", token=fmt) from None

    def header_line(self) -> str:
        return " ".join(h.rjust(w) for h, w in zip(self.headers(), self._widths())).rstrip()

    def row_line(self, sim) -> str:
        vals = self.values(sim)
        cells = [self._cell(k, v, i) for k, (v, i) in enumerate(vals)]
        return " ".join(c.rjust(w) for c, w in zip(cells, self._widths()))

    def check(self, sim) -> None:
        for word in self.keywords:
            check_keyword(sim, word)

    def _print_row(self, sim) -> None:
        sim.log(self.row_line(sim))
        self._last = sim.step

    def start_run(self, sim) -> None:
        self.check(sim)
        self.run_start_step = sim.step
        if self.first_run_step is None:
            self.first_run_step = sim.step
        self.run_start_time = time.perf_counter()
        sim.log(self.header_line())
        self._print_row(sim)

    def write(self, sim) -> None:
        if self.n > 0 and sim.step != self._last:
            self._print_row(sim)

    def end_run(self, sim) -> None:
        if sim.step != self._last:
            self._print_row(sim)


def ensure_thermo(sim) -> Thermo:
    """The simulation's thermo output, created (``thermo 0``, style ``one``) if there is none."""
    th = _thermo_of(sim)
    if th is None:
        th = Thermo()
        sim.add_output(THERMO_ID, th)
    return th
