"""Read a LAMMPS data file of ``atom_style sphere`` (what ``write_data`` writes): the header
(counts, box), ``Atoms # sphere`` (id type diameter density x y z [ix iy iz]) and optionally
``Velocities`` (id vx vy vz ωx ωy ωz)."""
from __future__ import annotations

import io
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.errors import InputError
from .atomic import atomic_path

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


_SECTIONS = ("Atoms", "Velocities", "Masses")


def _headers(text: str) -> list[tuple[str, int, int]]:
    """(name, start, end) of each section header line in file order: the keyword first on its
    line (blanks before it allowed, as LAMMPS trims lines), found by plain string search — a
    regular expression tried at every line of a large file cost more than parsing it."""
    found = []
    title_end = text.find("\n") if "\n" in text else len(text)     # line 1 is a title
    for name in _SECTIONS:
        pos = text.find(name, title_end)
        while pos >= 0:
            line_start = text.rfind("\n", 0, pos) + 1
            after = text[pos + len(name):pos + len(name) + 1]
            if not text[line_start:pos].strip(" \t") and not (after.isalnum() or after == "_"):
                end = text.find("\n", pos)
                found.append((name, line_start, len(text) if end < 0 else end))
            pos = text.find(name, pos + len(name))
    return sorted(found, key=lambda h: h[1])


def _line_no(text: str, pos: int) -> int:
    return text.count("\n", 0, pos) + 1


def _first_bad_row(path: Path, body: str, first_line: int, cols: int | None) -> InputError:
    """The error for the first row of a section that is not ``cols`` numbers (file:line)."""
    for k, raw in enumerate(body.split("\n")):
        words = raw.split("#")[0].split()
        if not words:
            continue
        if cols is None:
            cols = len(words)
        where = f"{path}:{first_line + k}"
        for word in words:
            try:
                float(word)
            except ValueError:
                return InputError(f"{where}: '{word}' is not a number", token=word)
        if len(words) != cols:
            return InputError(f"{where}: row of {len(words)} numbers, the section's rows have "
                              f"{cols}", token=raw.strip())
    return InputError(f"{path}: unreadable section starting at line {first_line}",
                      token=str(path))


def _section(path: Path, text: str, start: int, end: int) -> np.ndarray:
    """Rows of numbers between ``start`` and ``end`` of ``text`` as a 2-D array: one parse of
    the whole block in numpy's C reader; a malformed row is reported at its line."""
    body = text[start:end]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")         # an empty section: reported by the caller
            table = np.loadtxt(io.StringIO(body), dtype=np.float64, comments="#", ndmin=2)
    except ValueError:
        raise _first_bad_row(path, body, _line_no(text, start), None) from None
    return table


def read_sphere_data(path: str | Path) -> SphereData:
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) else "not a text file"
        raise InputError(f"cannot read data file '{path}': {reason}", token=str(path)) from None
    natoms = ntypes = None
    lo, hi = np.zeros(3), np.zeros(3)
    headers = _headers(text)
    head_end = headers[0][1] if headers else len(text)
    for k, raw in enumerate(text[:head_end].split("\n")[1:], start=2):   # line 1: a title
        words = raw.split("#")[0].split()
        if not words:
            continue
        try:
            if words[-1] == "atoms":
                natoms = int(words[0])
            elif words[-2:] == ["atom", "types"]:
                ntypes = int(words[0])
            elif len(words) == 4 and words[2][1:] == "lo" and words[3][1:] == "hi":
                ax = "xyz".index(words[2][0])
                lo[ax], hi[ax] = float(words[0]), float(words[1])
        except ValueError:
            raise InputError(f"{path}:{k}: '{words[0]}' is not a number", token=words[0]) from None
    sections: dict[str, np.ndarray] = {}
    for m, (name, start, end) in enumerate(headers):
        line = text[start:end]
        style = line.split("#")[1].strip() if "#" in line else "sphere"
        if name == "Atoms" and style != "sphere":
            raise InputError(f"{path}:{_line_no(text, start)}: Atoms section style '{style}' is "
                             "not supported; allowed: sphere", token=line.strip())
        if name in sections:
            raise InputError(f"{path}:{_line_no(text, start)}: a second {name} section",
                             token=name)
        following = headers[m + 1][1] if m + 1 < len(headers) else len(text)
        sections[name] = _section(path, text, end, following)
    if natoms is None or ntypes is None or "Atoms" not in sections:
        raise InputError(f"{path}: not a LAMMPS data file with atom count, atom types and an "
                         "Atoms section", token=str(path))
    atoms = sections["Atoms"]
    if atoms.shape != (natoms, 10) and atoms.shape != (natoms, 7):
        raise InputError(f"{path}: Atoms section has {atoms.shape[0]} rows of {atoms.shape[1]} "
                         f"columns; expected {natoms} rows of 7 or 10 (id type diameter density "
                         "x y z [ix iy iz])", token=str(path))
    _check_atoms(path, atoms, ntypes)
    order = np.argsort(atoms[:, 0])
    atoms = atoms[order]
    image = atoms[:, 7:10].astype(np.int32) if atoms.shape[1] == 10 else np.zeros((natoms, 3), np.int32)
    v = np.zeros((natoms, 3))
    omega = np.zeros((natoms, 3))
    if "Velocities" in sections:
        vel = sections["Velocities"]
        vel = vel[np.argsort(vel[:, 0])]
        if vel.shape != (natoms, 7) or not np.array_equal(vel[:, 0], atoms[:, 0]):
            raise InputError(f"{path}: Velocities section does not match the atoms", token=str(path))
        if not np.isfinite(vel).all():
            raise InputError(f"{path}: Velocities section holds a value that is not finite "
                             "(nan or inf)", token="nan")
        v, omega = vel[:, 1:4], vel[:, 4:7]
    return SphereData(ntypes, lo, hi, atoms[:, 0].astype(np.int64), atoms[:, 1].astype(np.int32),
                      0.5 * atoms[:, 2], atoms[:, 3], atoms[:, 4:7].copy(), image, v.copy(),
                      omega.copy())


def _check_atoms(path: Path, atoms: np.ndarray, ntypes: int) -> None:
    """Values no particle can have, named with the atom's id (before any kernel sees them)."""
    checks = ((~np.isfinite(atoms).all(axis=1), "holds a value that is not finite (nan or inf)"),
              ((atoms[:, 1] < 1) | (atoms[:, 1] > ntypes) | (atoms[:, 1] != np.rint(atoms[:, 1])),
               f"has a type outside 1..{ntypes}"),
              (~(atoms[:, 2] > 0.0), "has a diameter that is not positive"),
              (~(atoms[:, 3] > 0.0), "has a density that is not positive"))
    for bad, what in checks:
        if bad.any():
            k = int(np.argmax(bad))
            raise InputError(f"{path}: atom {atoms[k, 0]:g} {what} ({int(bad.sum())} atoms)",
                             token=f"{atoms[k, 0]:g}")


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
    with atomic_path(path) as tmp, open(tmp, "w") as fh:
        fh.write("\n".join(head) + "\n\nAtoms # sphere\n\n")
        np.savetxt(fh, atoms, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g", "%.17g",
                                   "%d", "%d", "%d"])
        fh.write("\nVelocities\n\n")
        np.savetxt(fh, vel, fmt=["%d"] + ["%.17g"] * 6)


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
