"""Base classes of the outputs the run loop drives (thermo, dumps).

:meth:`Simulation.run` calls ``start_run(sim)`` on every output after the set-up (forces of the
first step known), ``write(sim)`` after every step with ``sim.step % every == 0`` and
``end_run(sim)`` after the last step; :meth:`Simulation.remove_output` calls ``close()``.
``check(sim)`` validates references (computes, variables, groups) without writing anything.
"""
from __future__ import annotations

import os
import re

from ..core.errors import InputError, unknown
from .confine import policy_of, write_error

# `every` of an output that only writes at the start and end of a run (thermo 0): the step loop
# computes step % every, so this must be a positive integer that no step reaches
NEVER = 1 << 62


class Output:
    every: int = NEVER

    def check(self, sim) -> None:
        """Raise InputError if something the output refers to is missing."""

    def start_run(self, sim) -> None:
        pass

    def write(self, sim) -> None:
        pass

    def end_run(self, sim) -> None:
        pass

    def close(self) -> None:
        pass


def _yes_no(value: str, what: str) -> bool:
    if value not in ("yes", "no"):
        raise unknown(what, value, ("yes", "no"))
    return value == "yes"


def _positive_int(value: str, what: str, minimum: int = 1) -> int:
    try:
        n = int(value)
    except ValueError:
        raise InputError(f"bad integer '{value}': expected {what}", token=value) from None
    if n < minimum:
        raise InputError(f"{what} must be >= {minimum}, got {n}", token=value)
    return n


class Dump(Output):
    """A snapshot every ``every`` steps of the particles in ``group`` (or of a compute's rows).

    Schedule (as LAMMPS): a snapshot at the start of a run when the step is a multiple of
    ``every`` and was not written yet, or, with ``first`` (``dump_modify first yes``), at the start
    of the first run after the dump was defined; then at every step that is a multiple of
    ``every``. A ``*`` in the file name makes one file per snapshot (``*`` → the step number,
    zero-padded to ``pad`` digits); a ``%`` makes one file per MPI rank. In ``sim.check_mode``
    nothing is written.
    """

    style = ""
    # dump_modify keywords this dump accepts (each takes one value)
    MODIFY_KEYS = ("every", "first", "pad", "fsync")

    def __init__(self, id: str, group: str, every: int, filename: str):
        self.id = id
        self.group = group
        self._every = _positive_int(str(every), "the dump interval N")
        self.filename = os.fspath(filename)
        if not self.filename:
            raise InputError("dump needs a file name")
        self.multifile = "*" in self.filename
        # ``%`` (LAMMPS' multi-processor files): over MPI each rank writes its own particles
        # to its own file, % → the rank, with no gathering (huge runs); one process writes 0
        self.per_rank = "%" in self.filename
        self.rank = 0
        self.pad = 0
        self.first = False
        self.fsync = False
        self.last_step: int | None = None
        self._started = False

    @property
    def every(self) -> int:
        return self._every

    @every.setter
    def every(self, n: int) -> None:
        self._every = _positive_int(str(n), "the dump interval N")

    def path_for(self, step: int) -> str:
        name = self.filename.replace("%", str(self.rank)) if self.per_rank else self.filename
        if not self.multifile:
            return name
        return name.replace("*", f"{step:0{self.pad}d}", 1)

    # -- dump_modify -------------------------------------------------------------------
    def modify(self, key: str, value: str) -> None:
        if key not in self.MODIFY_KEYS:
            raise unknown(f"dump_modify keyword for a {self.style} dump", key, self.MODIFY_KEYS)
        if key == "every":
            self.every = _positive_int(value, "dump_modify every N")
        elif key == "first":
            self.first = _yes_no(value, "dump_modify first")
        elif key == "pad":
            self.pad = _positive_int(value, "dump_modify pad N", minimum=0)
        elif key == "fsync":
            self.fsync = _yes_no(value, "dump_modify fsync")
        else:
            self._modify(key, value)

    def _modify(self, key: str, value: str) -> None:
        raise unknown("dump_modify keyword", key, self.MODIFY_KEYS)

    # -- run loop ------------------------------------------------------------------------
    def output_paths(self, step: int) -> list[str]:
        """Every file a snapshot at ``step`` writes."""
        return [self.path_for(step)]

    def check(self, sim) -> None:
        sim.group_bit(self.group)
        policy = policy_of(sim)
        for path in self.output_paths(sim.step):
            policy.check(path, f"dump {self.id} file")

    def start_run(self, sim) -> None:
        self.check(sim)
        due = sim.step % self.every == 0 or (self.first and not self._started)
        self._started = True
        if due and self.last_step != sim.step:
            self.write(sim)

    def write(self, sim) -> None:
        if sim.check_mode:
            return
        policy = policy_of(sim)
        paths = self.output_paths(sim.step)
        for path in paths:
            policy.prepare(path, f"dump {self.id} file")
        try:
            self.snapshot(sim)
        except BrokenPipeError:     # the screen (a closed pipe), not the file: the CLI's affair
            raise
        except OSError as exc:
            raise write_error(f"dump {self.id}", paths[0], sim.step, exc) from None
        self.last_step = sim.step

    def snapshot(self, sim) -> None:
        raise NotImplementedError

    def describe(self) -> str:
        return f"dump {self.id} {self.group} {self.style} {self.every} {self.filename}"


class SortedById:
    """``dump_modify ID sort id|off`` for per-particle dumps (jkrdem sorts by id by default)."""

    sort = True

    def _modify(self, key, value):
        if key == "sort":
            if value not in ("id", "off"):
                raise unknown("dump_modify sort setting", value, ("id", "off"))
            self.sort = value == "id"
        else:
            super()._modify(key, value)


MAX_FORMAT_WIDTH = 200      # characters per value: wider only fills the disk (100 MB a line)
_WIDTHS = re.compile(r"%[-+ #0]*(\d*)(?:\.(\d*))?")


def c_format(fmt: str, what: str, example: str = "%20.15g") -> str:
    """A user's C-style format for one value, checked by using it once (after its width and
    precision, so that a format of a million characters is refused before it is made)."""
    for width, precision in _WIDTHS.findall(fmt):
        for number in (width, precision):
            if number and int(number) > MAX_FORMAT_WIDTH:
                raise InputError(f"{what} '{fmt[:40]}{'...' if len(fmt) > 40 else ''}': width "
                                 f"or precision {int(number)} exceeds {MAX_FORMAT_WIDTH}",
                                 token=fmt[:40])
    try:
        fmt % (1,)
    except (TypeError, ValueError):
        raise InputError(f"bad {what} '{fmt}': expected one C-style conversion such as %d, %g "
                         f"or {example}", token=fmt) from None
    return fmt


class FormatSettings:
    """``dump_modify``/``thermo_modify format line|int|float|N string|none`` for an output whose
    items are ``_format_items()``; the class attributes word the messages."""

    FORMAT_COMMAND = "dump_modify"
    FORMAT_WHAT = "dump"
    FORMAT_ITEM = "column"
    FORMAT_KINDS = ("line", "int", "float", "none", "M (a column number)")
    FORMAT_EXAMPLE = "%20.15g"

    def _format_items(self) -> list[str]:
        raise NotImplementedError

    def _format(self, fmt: str, what: str) -> str:
        return c_format(fmt, what, self.FORMAT_EXAMPLE)

    def set_format(self, which: str, fmt: str | None = None) -> None:
        items = self._format_items()
        what = self.FORMAT_WHAT
        if which == "none":
            self.line_format = self.int_format = self.float_format = None
            self.column_formats = {}
        elif which == "line":
            parts = fmt.split()
            if len(parts) != len(items):
                raise InputError(f"{self.FORMAT_COMMAND} format line needs {len(items)} formats "
                                 f"(one per {self.FORMAT_ITEM}), got {len(parts)}", token=fmt)
            self.line_format = [self._format(p, f"{what} format") for p in parts]
        elif which == "int":
            self.int_format = self._format(fmt, f"{what} int format")
        elif which == "float":
            self.float_format = self._format(fmt, f"{what} float format")
        else:
            try:
                col = int(which)
            except ValueError:
                raise unknown(f"{self.FORMAT_COMMAND} format kind", which,
                              self.FORMAT_KINDS) from None
            if not 1 <= col <= len(items):
                raise InputError(f"{self.FORMAT_COMMAND} format column {col} is not in "
                                 f"1..{len(items)}", token=which)
            self.column_formats[col] = self._format(fmt, f"{what} format")
