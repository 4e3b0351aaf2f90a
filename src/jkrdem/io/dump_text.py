"""LAMMPS text dumps (what OVITO, VMD and LAMMPS' ``read_dump`` read):
``dump ID group custom N file col ...`` (per atom) and ``dump ID group local N file c_ID[i] ...``
(per contact, from ``compute pair/gran/local``).

Snapshot format (``custom``)::

    ITEM: TIMESTEP
    100
    ITEM: NUMBER OF ATOMS
    2
    ITEM: BOX BOUNDS pp pp ff
    -5.0000000000000003e-02 5.0000000000000003e-02
    ...
    ITEM: ATOMS id type x y z
    1 1 0 0 0
    ...

``local`` writes ``NUMBER OF ENTRIES`` and ``ENTRIES c_1[1] ...`` instead. Box flags are the
boundary styles doubled (p → pp, f → ff, s → ss, m → mm). Columns are written as given,
duplicates included (LIGGGHTS tutorials write ``id type type x y z``). Floats default to the
shortest text that reads back as the same double (``0.005``, ``1e-05``: exact, unlike LAMMPS'
``%g``), integers to ``%d``; ``dump_modify format`` sets C formats. Rows are sorted by particle
id unless ``dump_modify sort off`` (LAMMPS writes them unsorted by default).

Files: a ``*`` in the name gives one file per snapshot, each written atomically. Without ``*``
all snapshots go to one file, published atomically at the end of every run (and when the dump
is closed, or at exit): the snapshots of a run are appended to a hidden working copy next to
the file, and the copy replaces the file when the run ends. So the file is always a whole
number of whole snapshots — never a half-written one — at the price that a run's snapshots
show up under the final name only when the run is over (use ``*`` to watch a run live).
"""
from __future__ import annotations

import itertools
import weakref

import numpy as np

from ..compute.attributes import ATTRIBUTES, INTEGER_ATTRIBUTES, atom_values, rows_by_id
from ..compute.base import (check_local, column, get_compute, parse_reference,
                             peratom_source)
from ..core.errors import InputError, unknown
from .atomic import AtomicAppender, atomic_write
from .confine import write_error
from .outputs import Dump, FormatSettings, SortedById, _yes_no

DEFAULT_FLOAT = "%r"        # Python repr: the shortest text that reads back as the same double
DEFAULT_INT = "%d"


def box_item(sim) -> str:
    box = sim.box
    flags = " ".join(b + b for b in box.boundary)
    lines = [f"ITEM: BOX BOUNDS {flags}"]
    for d in range(3):
        lines.append(f"{box.lo[d]:-1.16e} {box.hi[d]:-1.16e}")
    return "\n".join(lines) + "\n"


def format_rows(columns: list[np.ndarray], formats: list[str]) -> str:
    """Rows of text from equal-length columns, one C format per column (fast: one % call)."""
    if not columns:
        return ""
    m = len(columns[0])
    if m == 0:
        return ""
    line = " ".join(formats) + "\n"
    flat = tuple(itertools.chain.from_iterable(zip(*[c.tolist() for c in columns])))
    try:
        return (line * m) % flat
    except (TypeError, ValueError) as exc:
        raise InputError(f"dump format '{line.strip()}' does not fit the values: {exc}") from None


PERATOM_COLUMNS = list(ATTRIBUTES) + ["c_ID", "c_ID[i]", "f_ID", "f_ID[i]", "v_name"]


def check_column(word: str, style: str) -> None:
    """A per-atom dump column: an attribute, ``c_ID``/``c_ID[i]`` of a per-atom compute,
    ``f_ID``/``f_ID[i]`` of a fix with per-atom values (``fix ave/atom``) or ``v_name`` of an
    atom-style variable."""
    ref = parse_reference(word)
    if ref is None:
        if word not in ATTRIBUTES:
            raise unknown(f"dump {style} column", word, PERATOM_COLUMNS)
    elif ref.kind == "v" and ref.index is not None:
        raise InputError(f"dump column '{word}': write an atom-style variable as v_name",
                         token=word)


def check_column_refs(sim, word: str) -> None:
    """The compute or variable a column refers to exists and gives per-atom values."""
    ref = parse_reference(word)
    if ref is None:
        return
    if ref.kind in ("c", "f"):
        peratom_source(sim, ref, word)
    elif ref.kind == "v":
        store = sim.variables
        if store is None or ref.name not in store:
            raise InputError(f"dump column '{word}': variable '{ref.name}' is not defined",
                             token=ref.name)


def peratom_column(sim, word: str, rows: np.ndarray, cache: dict) -> np.ndarray:
    """Values of one per-atom column for the particles at ``rows`` (in that order); ``cache``
    keeps each compute's result for the snapshot (one evaluation per compute)."""
    ref = parse_reference(word)
    if ref is None:
        a = atom_values(sim, word, rows)
        return a.astype(np.int64) if word in INTEGER_ATTRIBUTES else a
    key = str(ref.kind) + "_" + ref.name
    if key not in cache:
        if ref.kind in ("c", "f"):
            cache[key] = np.asarray(peratom_source(sim, ref, word).compute_peratom(sim))
        else:
            check_column_refs(sim, word)
            cache[key] = np.asarray(sim.variables.evaluate_atom(ref.name), dtype=np.float64)
    values = cache[key]
    return np.asarray(values if ref.kind == "v" else column(values, ref), dtype=np.float64)[rows]


def _publish_quietly(appender: AtomicAppender) -> None:
    """At exit (or when the dump is garbage): publish, but never fail the interpreter's exit."""
    try:
        appender.publish()
    except OSError:
        pass


class TextDump(FormatSettings, Dump):
    """What ``custom`` and ``local`` share: formats, extra items, the file handling."""

    MODIFY_KEYS = Dump.MODIFY_KEYS + ("format", "time", "units", "append", "flush")

    def __init__(self, id, group, every, filename, columns):
        super().__init__(id, group, every, filename)
        if self.filename.endswith((".gz", ".zst", ".bin")):
            raise InputError(f"dump file '{self.filename}': compressed or binary dumps are not "
                             "available in jkrdem; write plain text", token=self.filename)
        if not columns:
            raise InputError(f"dump {self.style} needs at least one column")
        self.columns = list(columns)
        self.line_format: list[str] | None = None
        self.int_format: str | None = None
        self.float_format: str | None = None
        self.column_formats: dict[int, str] = {}
        self.time_item = False
        self.units_item = False
        self.append = False
        self.flush = True
        self._appender: AtomicAppender | None = None
        self._finalizer = None

    # -- settings -------------------------------------------------------------------------
    def _format_items(self) -> list[str]:
        return self.columns

    def _modify(self, key, value):
        if key == "time":
            self.time_item = _yes_no(value, "dump_modify time")
        elif key == "units":
            self.units_item = _yes_no(value, "dump_modify units")
        elif key == "append":
            self.append = _yes_no(value, "dump_modify append")
            if self.multifile and self.append:
                raise InputError("dump_modify append yes needs a file name without '*'",
                                 token=value)
        elif key == "flush":
            self.flush = _yes_no(value, "dump_modify flush")
        else:
            super()._modify(key, value)

    def formats(self, is_int: list[bool]) -> list[str]:
        out = []
        for k, integer in enumerate(is_int):
            fmt = self.column_formats.get(k + 1)
            if fmt is None and self.line_format is not None:
                fmt = self.line_format[k]
            if fmt is None:
                fmt = (self.int_format or DEFAULT_INT) if integer else \
                      (self.float_format or DEFAULT_FLOAT)
            out.append(fmt)
        return out

    # -- writing --------------------------------------------------------------------------
    def head(self, sim) -> str:
        text = ""
        if self.units_item:
            text += f"ITEM: UNITS\n{sim.units.name}\n"
        if self.time_item:
            text += f"ITEM: TIME\n{float(sim.time)!r}\n"
        return text + f"ITEM: TIMESTEP\n{sim.step}\n"

    def snapshot(self, sim) -> None:
        text = self.snapshot_text(sim).encode()
        if self.multifile:
            atomic_write(self.path_for(sim.step), text, fsync=self.fsync)
            return
        if self._appender is None:
            self._appender = AtomicAppender(self.filename, keep_existing=self.append,
                                            fsync=self.fsync)
            # publish what was written if the program ends without end_run (an error mid-run)
            self._finalizer = weakref.finalize(self, _publish_quietly, self._appender)
        self._appender.write(text)
        if self.flush:
            self._appender.flush()

    def snapshot_text(self, sim) -> str:
        raise NotImplementedError

    def publish(self, step: int | None = None) -> None:
        """Make the snapshots written so far visible under the file name (single-file dumps)."""
        if self._appender is not None:
            try:
                self._appender.publish()
            except OSError as exc:
                raise write_error(f"dump {self.id}", self.filename, step, exc) from None

    def end_run(self, sim) -> None:
        self.publish(sim.step)

    def close(self) -> None:
        self.publish()
        if self._finalizer is not None:
            self._finalizer.detach()
            self._finalizer = None


class CustomDump(SortedById, TextDump):
    """``dump ID group custom N file col ...``: per-atom columns; ``c_ID``/``c_ID[i]`` read a
    per-atom compute."""

    style = "custom"
    MODIFY_KEYS = TextDump.MODIFY_KEYS + ("sort",)

    def __init__(self, id, group, every, filename, columns):
        super().__init__(id, group, every, filename, columns)
        for word in self.columns:
            check_column(word, self.style)
        self.sort = True

    def check(self, sim) -> None:
        super().check(sim)
        for word in self.columns:
            check_column_refs(sim, word)

    def rows(self, sim) -> np.ndarray:
        return rows_by_id(sim, self.group) if self.sort else sim.group_rows(self.group)

    def column_values(self, sim, rows) -> tuple[list[np.ndarray], list[bool]]:
        cache: dict = {}
        values = [peratom_column(sim, word, rows, cache) for word in self.columns]
        return values, [word in INTEGER_ATTRIBUTES for word in self.columns]

    def snapshot_text(self, sim) -> str:
        rows = self.rows(sim)
        values, ints = self.column_values(sim, rows)
        return (self.head(sim) + f"ITEM: NUMBER OF ATOMS\n{rows.size}\n" + box_item(sim)
                + f"ITEM: ATOMS {' '.join(self.columns)}\n"
                + format_rows(values, self.formats(ints)))


class LocalDump(TextDump):
    """``dump ID group local N file c_ID[i] ... | c_ID | index``: one row per local item of
    local computes (all referenced computes must give the same number of rows)."""

    style = "local"

    def __init__(self, id, group, every, filename, columns):
        super().__init__(id, group, every, filename, columns)
        for word in self.columns:
            if word == "index":
                continue
            ref = parse_reference(word)
            if ref is None or ref.kind != "c":
                raise InputError(f"dump local column '{word}': expected c_ID, c_ID[i] or index",
                                 token=word, allowed=["c_ID", "c_ID[i]", "index"])
        if all(w == "index" for w in self.columns):
            raise InputError("dump local needs at least one compute column (c_ID[i])")

    def check(self, sim) -> None:
        super().check(sim)
        for word in self.columns:
            if word != "index":
                ref = parse_reference(word)
                check_local(get_compute(sim, ref.name, word), ref, word)

    def column_values(self, sim) -> tuple[list[np.ndarray | None], list[bool]]:
        cache: dict[str, np.ndarray] = {}
        values, ints = [], []
        count = None
        for word in self.columns:
            if word == "index":
                values.append(None)
                ints.append(True)
                continue
            ref = parse_reference(word)
            c = get_compute(sim, ref.name, word)
            check_local(c, ref, word)
            if ref.name not in cache:
                cache[ref.name] = np.asarray(c.compute_local(sim))
                rows = cache[ref.name].shape[0]
                if count is not None and rows != count:
                    raise InputError(f"dump local {self.id}: the computes give different numbers "
                                     f"of rows ({count} and {rows} for {ref.name})")
                count = rows
            values.append(column(cache[ref.name], ref))
            ints.append((ref.index or 1) in getattr(c, "local_int_cols", ()))
        count = count or 0
        values = [np.arange(1, count + 1) if v is None else v for v in values]
        values = [v.astype(np.int64) if i else v for v, i in zip(values, ints)]
        return values, ints

    def snapshot_text(self, sim) -> str:
        values, ints = self.column_values(sim)
        count = len(values[0]) if values else 0
        return (self.head(sim) + f"ITEM: NUMBER OF ENTRIES\n{count}\n" + box_item(sim)
                + f"ITEM: ENTRIES {' '.join(self.columns)}\n"
                + format_rows(values, self.formats(ints)))
