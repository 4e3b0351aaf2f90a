"""Read a LAMMPS data file of ``atom_style sphere`` (what ``write_data`` writes): the header
(counts, box), ``Atoms # sphere`` (id type diameter density x y z [ix iy iz]) and optionally
``Velocities`` (id vx vy vz ωx ωy ωz)."""
from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.errors import InputError

_SECTIONS = ("Atoms", "Velocities", "Masses")


@dataclass
class SphereData:
    ntypes: int
    lo: np.ndarray
    hi: np.ndarray
    id: np.ndarray
    type: np.ndarray
    radius: np.ndarray
    density: np.ndarray
    x: np.ndarray
    image: np.ndarray
    v: np.ndarray
    omega: np.ndarray


_NUMBER_START = frozenset("0123456789+-.")   # a row of numbers, no leading blank


def _table(rows: list[str]) -> np.ndarray:
    """Rows of numbers (comments already cut) as a 2-D array: one split of the whole block
    and one conversion in C; rows of unequal length go through np.loadtxt for its message."""
    words = " ".join(rows).split()
    cols = len(rows[0].split()) if rows else 0
    if not rows or len(words) != cols * len(rows):
        return np.loadtxt(io.StringIO("\n".join(rows)), dtype=np.float64, ndmin=2)
    try:
        return np.array(words, dtype=np.float64).reshape(len(rows), cols)
    except ValueError:
        return np.loadtxt(io.StringIO("\n".join(rows)), dtype=np.float64, ndmin=2)


def read_sphere_data(path: str | Path) -> SphereData:
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise InputError(f"cannot read data file '{path}': {exc.strerror}", token=str(path)) from None
    natoms = ntypes = None
    lo, hi = np.zeros(3), np.zeros(3)
    sections: dict[str, list[str]] = {}
    current = None
    for raw in lines[1:]:                  # the first line is a title
        if current is not None and raw[:1] in _NUMBER_START and "#" not in raw:
            sections[current].append(raw)  # the common case, a plain row of a section
            continue
        line = raw.split("#")[0].strip()
        head = raw.strip().split(" ")[0] if raw.strip() else ""
        if head in _SECTIONS:
            current = head
            sections[current] = []
            if head == "Atoms" and "#" in raw and raw.split("#")[1].strip() != "sphere":
                raise InputError(f"{path}: Atoms section style '{raw.split('#')[1].strip()}' is "
                                 "not supported; allowed: sphere", token=raw.strip())
            continue
        if not line:
            continue
        if current is not None:
            sections[current].append(line)
            continue
        words = line.split()
        if words[-1] == "atoms":
            natoms = int(words[0])
        elif words[-2:] == ["atom", "types"]:
            ntypes = int(words[0])
        elif len(words) == 4 and words[2][1:] == "lo" and words[3][1:] == "hi":
            ax = "xyz".index(words[2][0])
            lo[ax], hi[ax] = float(words[0]), float(words[1])
    if natoms is None or ntypes is None or "Atoms" not in sections:
        raise InputError(f"{path}: not a LAMMPS data file with atom count, atom types and an "
                         "Atoms section", token=str(path))
    atoms = _table(sections["Atoms"])
    if atoms.shape != (natoms, 10) and atoms.shape != (natoms, 7):
        raise InputError(f"{path}: Atoms section has {atoms.shape[0]} rows of {atoms.shape[1]} "
                         f"columns; expected {natoms} rows of 7 or 10 (id type diameter density "
                         "x y z [ix iy iz])", token=str(path))
    order = np.argsort(atoms[:, 0])
    atoms = atoms[order]
    image = atoms[:, 7:10].astype(np.int32) if atoms.shape[1] == 10 else np.zeros((natoms, 3), np.int32)
    v = np.zeros((natoms, 3))
    omega = np.zeros((natoms, 3))
    if "Velocities" in sections:
        vel = _table(sections["Velocities"])
        vel = vel[np.argsort(vel[:, 0])]
        if vel.shape != (natoms, 7) or not np.array_equal(vel[:, 0], atoms[:, 0]):
            raise InputError(f"{path}: Velocities section does not match the atoms", token=str(path))
        v, omega = vel[:, 1:4], vel[:, 4:7]
    return SphereData(ntypes, lo, hi, atoms[:, 0].astype(np.int64), atoms[:, 1].astype(np.int32),
                      0.5 * atoms[:, 2], atoms[:, 3], atoms[:, 4:7].copy(), image, v.copy(),
                      omega.copy())


def write_sphere_data(path: str | Path, data: SphereData, title: str = "jkrdem") -> None:
    """Write ``data`` as a LAMMPS data file (``Atoms # sphere`` and ``Velocities``), atomically."""
    path = Path(path)
    n = data.id.shape[0]
    head = [f"LAMMPS data file written by {title}", "", f"{n} atoms", f"{data.ntypes} atom types", ""]
    for ax, name in enumerate("xyz"):
        head.append(f"{float(data.lo[ax])!r} {float(data.hi[ax])!r} {name}lo {name}hi")
    atoms = np.column_stack([data.id, data.type, 2.0 * data.radius, data.density, data.x,
                             data.image])
    vel = np.column_stack([data.id, data.v, data.omega])
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as fh:
        fh.write("\n".join(head) + "\n\nAtoms # sphere\n\n")
        np.savetxt(fh, atoms, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g", "%.17g",
                                   "%d", "%d", "%d"])
        fh.write("\nVelocities\n\n")
        np.savetxt(fh, vel, fmt=["%d"] + ["%.17g"] * 6)
    tmp.replace(path)


def tile(data: SphereData, nx: int, ny: int) -> SphereData:
    """Periodic tiling nx × ny in x and y (as LAMMPS ``replicate nx ny 1``), ids renumbered."""
    length = data.hi - data.lo
    shifts = [(i, j) for j in range(ny) for i in range(nx)]
    k = len(shifts)
    off = np.repeat(np.array([(i * length[0], j * length[1], 0.0) for i, j in shifts]),
                    data.id.shape[0], axis=0)
    wrapped = data.lo + np.mod(data.x - data.lo, length)
    wrapped[:, 2] = data.x[:, 2]
    ids = np.concatenate([data.id + s * int(data.id.max()) for s in range(k)])
    hi = data.hi.copy()
    hi[0] = data.lo[0] + nx * length[0]
    hi[1] = data.lo[1] + ny * length[1]
    image = np.zeros((ids.shape[0], 3), dtype=np.int32)
    return SphereData(data.ntypes, data.lo.copy(), hi, ids, np.tile(data.type, k),
                      np.tile(data.radius, k), np.tile(data.density, k), np.tile(wrapped, (k, 1)) + off,
                      image, np.tile(data.v, (k, 1)), np.tile(data.omega, (k, 1)))
