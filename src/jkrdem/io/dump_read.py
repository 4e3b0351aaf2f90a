"""Reading LAMMPS text dumps back (``dump custom``, ``write_dump ... custom``) as columns, for
the analysis scripts users write after a run: heap angles, packing profiles, force chains.

    snap = read_dump("post/heap.txt")        # the last snapshot
    snap["z"], snap.timestep, snap.box       # columns by their header names, the step, the box
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.errors import JkrdemError


class DumpReadError(JkrdemError):
    """A file that is not a LAMMPS text dump, or asks for a snapshot it does not hold."""


@dataclass(frozen=True)
class Snapshot:
    """One snapshot: its columns by header name, its time step and its box bounds (3 × 2)."""
    timestep: int
    box: np.ndarray
    columns: dict[str, np.ndarray]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def __contains__(self, name: str) -> bool:
        return name in self.columns

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()), ()))


def read_dump(path, snapshot: int = -1) -> Snapshot:
    """Snapshot number ``snapshot`` (Python indexing: -1 the last) of a text dump."""
    lines = Path(path).read_text().splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise DumpReadError(f"{path}: no 'ITEM: TIMESTEP' line; not a LAMMPS text dump")
    try:
        first = starts[snapshot]
    except IndexError:
        raise DumpReadError(f"{path}: snapshot {snapshot} asked for; the file holds "
                            f"{len(starts)}") from None
    end = next((s for s in starts if s > first), len(lines))
    return _parse(path, lines[first:end])


def read_dumps(path) -> list[Snapshot]:
    """Every snapshot of a text dump, in file order."""
    lines = Path(path).read_text().splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    ends = starts[1:] + [len(lines)]
    return [_parse(path, lines[a:b]) for a, b in zip(starts, ends)]


def _parse(path, block: list[str]) -> Snapshot:
    """One snapshot from its TIMESTEP line on; the row count comes from its NUMBER OF ATOMS
    (or ENTRIES, a local dump) item, so what follows (the next snapshot's UNITS or TIME items)
    is not read as rows."""
    try:
        timestep = int(block[1].split()[0])
        count_at = next(k for k, line in enumerate(block) if line.startswith("ITEM: NUMBER OF"))
        n = int(block[count_at + 1].split()[0])
        box_at = next(k for k, line in enumerate(block) if line.startswith("ITEM: BOX BOUNDS"))
        box = np.array([[float(v) for v in block[box_at + 1 + d].split()[:2]] for d in range(3)])
        head = next(k for k, line in enumerate(block)
                    if line.startswith(("ITEM: ATOMS", "ITEM: ENTRIES")))
    except (IndexError, ValueError, StopIteration):
        raise DumpReadError(f"{path}: a snapshot without its TIMESTEP, NUMBER OF ATOMS, BOX "
                            "BOUNDS or ATOMS items") from None
    names = block[head].split()[2:]
    rows = block[head + 1:head + 1 + n]
    if len(rows) < n:
        raise DumpReadError(f"{path}: step {timestep} announces {n} rows and holds {len(rows)} "
                            "(a file cut short?)")
    data = np.loadtxt(rows, ndmin=2) if n else np.empty((0, len(names)))
    return Snapshot(timestep, box, {name: data[:, k] for k, name in enumerate(names)})
