"""Read a LAMMPS data file of ``atom_style sphere`` (what ``write_data`` writes): the header
(counts, box), ``Atoms # sphere`` (id type diameter density x y z [ix iy iz]) and optionally
``Velocities`` (id vx vy vz ωx ωy ωz)."""
from __future__ import annotations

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
    atoms = np.array([row.split() for row in sections["Atoms"]], dtype=np.float64)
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
        vel = np.array([row.split() for row in sections["Velocities"]], dtype=np.float64)
        vel = vel[np.argsort(vel[:, 0])]
        if vel.shape != (natoms, 7) or not np.array_equal(vel[:, 0], atoms[:, 0]):
            raise InputError(f"{path}: Velocities section does not match the atoms", token=str(path))
        v, omega = vel[:, 1:4], vel[:, 4:7]
    return SphereData(ntypes, lo, hi, atoms[:, 0].astype(np.int64), atoms[:, 1].astype(np.int32),
                      0.5 * atoms[:, 2], atoms[:, 3], atoms[:, 4:7].copy(), image, v.copy(),
                      omega.copy())
