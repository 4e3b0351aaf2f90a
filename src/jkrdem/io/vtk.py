"""VTK dumps for ParaView: ``dump ID group custom/vtk N file*.vtu|.vtp|.vtk col ...`` (particles)
and ``dump ID group local/gran/vtk N file*.vtp computeID`` (contacts, for force chains), each
with a ``.pvd`` collection that lists every snapshot with its time.

Formats by suffix:

* ``.vtu`` — XML UnstructuredGrid of vertex (or line) cells, binary base64 inline and
  uncompressed (fast; zlib costs more time than it saves for particle data), written by meshio;
* ``.vtk`` — legacy VTK 4.2 binary UNSTRUCTURED_GRID, written by meshio (4.2 rather than 5.1 so
  that older ParaView/VisIt versions read it too);
* ``.vtp`` — XML PolyData, binary (base64 inline, UInt64 headers), written here (meshio has no
  PolyData writer): particles are vertices, contacts are lines.

Particles: the points are the centres; point data are the requested columns, with component
triples merged into vectors — ``vx vy vz`` → ``v``, ``fx fy fz`` → ``f``, ``omegax omegay omegaz``
→ ``omega``, ``tqx tqy tqz`` → ``tq``, ``ix iy iz`` → ``image``, ``xu yu zu`` → ``xu`` — and every
other column (``id``, ``type``, ``radius``, ``diameter``, ``mass``, ``density``, ``c_ID`` ...) as a
scalar of its own name; ``x y z`` are the points. Duplicated columns are written once.

Contacts: one line per contact from particle id1 to id2 (id1 < id2), with cell data ``force``
(total force on id1), ``force_normal``, ``force_tangential`` (vectors), ``normal_force`` (signed,
positive = repulsive), ``force_magnitude`` (|force|), ``delta`` (overlap, negative in the JKR
neck), ``contact_radius``, ``contactArea`` (π a²), ``neck`` (1 = held in the neck), ``id1``,
``id2``, ``periodic``.

The file name needs a ``*`` (one file per snapshot, as LIGGGHTS requires for VTK dumps). The
series file is the name without the ``*`` part (``post/dump_*.vtu`` → ``post/dump.pvd``); it is
rewritten atomically after each snapshot, so ParaView sees a growing time series. Every file is
written through :mod:`jkrdem.io.atomic`.
"""
from __future__ import annotations

import base64
import os
import sys
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..compute.attributes import rows_by_id
from ..compute.base import get_compute
from ..core.errors import InputError
from .atomic import atomic_path, atomic_write
from .dump_text import check_column, check_column_refs, peratom_column
from .outputs import Dump, SortedById, _yes_no

FORMATS = (".vtu", ".vtp", ".vtk")
VECTORS = {("vx", "vy", "vz"): "v", ("fx", "fy", "fz"): "f",
           ("omegax", "omegay", "omegaz"): "omega", ("tqx", "tqy", "tqz"): "tq",
           ("ix", "iy", "iz"): "image", ("xu", "yu", "zu"): "xu", ("xs", "ys", "zs"): "xs"}
_BYTE_ORDER = "LittleEndian" if sys.byteorder == "little" else "BigEndian"
_VTK_TYPES = {np.dtype(np.float64): "Float64", np.dtype(np.float32): "Float32",
              np.dtype(np.int64): "Int64", np.dtype(np.int32): "Int32",
              np.dtype(np.uint8): "UInt8"}


# -- .pvd ---------------------------------------------------------------------------------
# ParaView's .pvd reader hands each entry to an XML reader: a collection of legacy files opens
# as nothing, so legacy .vtk series get no .pvd
LEGACY_NO_PVD = ("no .pvd for legacy .vtk files (ParaView's .pvd reader opens XML files only: "
                 "use .vtu or .vtp for a series with times)")

def series_path(filename: str, dump_id: str) -> Path:
    """``post/dump_*.vtu`` → ``post/dump.pvd`` (the dump ID if nothing is left of the name)."""
    path = Path(filename)
    stem = path.name
    for suffix in FORMATS:
        if stem.endswith(suffix):
            stem = stem[: -len(suffix)]
            break
    stem = stem.replace("*", "").rstrip("_-.") or dump_id
    return path.parent / f"{stem}.pvd"


class Series:
    """A ParaView ``.pvd`` collection: (time, file) entries, rewritten atomically on each add."""

    def __init__(self, path: str | os.PathLike, fsync: bool = False):
        self.path = Path(path)
        self.fsync = fsync
        self.entries: list[tuple[float, int, str]] = []     # (time, step, file relative to pvd)

    def add(self, time: float, step: int, file: str | os.PathLike) -> None:
        rel = os.path.relpath(Path(file), self.path.parent)
        self.entries = [e for e in self.entries if e[2] != rel]
        self.entries.append((float(time), int(step), rel))
        self.entries.sort(key=lambda e: (e[0], e[1]))
        self.write()

    def text(self) -> str:
        lines = ['<?xml version="1.0"?>',
                 f'<VTKFile type="Collection" version="0.1" byte_order="{_BYTE_ORDER}">',
                 "  <Collection>"]
        for time, step, rel in self.entries:
            lines.append(f'    <DataSet timestep="{time!r}" group="" part="0" '
                         f'file={quoteattr(Path(rel).as_posix())}/>')
        lines += ["  </Collection>", "</VTKFile>", ""]
        return "\n".join(lines)

    def write(self) -> None:
        atomic_write(self.path, self.text(), fsync=self.fsync)


# -- .vtp (XML PolyData, written here) ------------------------------------------------------
def _data_array(values: np.ndarray, name: str | None, indent: str) -> str:
    a = np.ascontiguousarray(values)
    if a.dtype == np.bool_:
        a = a.astype(np.uint8)
    if a.dtype not in _VTK_TYPES:
        a = a.astype(np.float64 if a.dtype.kind == "f" else np.int64)
    a = a.astype(a.dtype.newbyteorder("="), copy=False)
    raw = a.tobytes()
    block = base64.b64encode(np.uint64(len(raw)).tobytes() + raw).decode("ascii")
    comps = f' NumberOfComponents="{a.shape[1]}"' if a.ndim == 2 else ""
    label = f" Name={quoteattr(name)}" if name is not None else ""
    return (f'{indent}<DataArray type="{_VTK_TYPES[a.dtype]}"{label}{comps} format="binary">'
            f"{block}</DataArray>")


def polydata_xml(points: np.ndarray, *, verts: bool = False, lines: np.ndarray | None = None,
                 point_data: dict | None = None, cell_data: dict | None = None) -> str:
    """A VTK XML PolyData document: points, optionally one vertex per point (``verts``) or
    ``lines`` (an (m, 2) array of point indices), with point and cell data (name → array)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = points.shape[0]
    nverts = n if verts else 0
    nlines = 0 if lines is None else len(lines)
    out = ['<?xml version="1.0"?>',
           f'<VTKFile type="PolyData" version="1.0" byte_order="{_BYTE_ORDER}" '
           'header_type="UInt64">',
           "  <PolyData>",
           f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{nverts}" NumberOfLines="{nlines}" '
           'NumberOfStrips="0" NumberOfPolys="0">']
    for tag, data in (("PointData", point_data), ("CellData", cell_data)):
        if data:
            out.append(f"      <{tag}>")
            out += [_data_array(v, k, "        ") for k, v in data.items()]
            out.append(f"      </{tag}>")
    out += ["      <Points>", _data_array(points, "Points", "        "), "      </Points>"]
    if verts:
        out += ["      <Verts>",
                _data_array(np.arange(n, dtype=np.int64), "connectivity", "        "),
                _data_array(np.arange(1, n + 1, dtype=np.int64), "offsets", "        "),
                "      </Verts>"]
    if lines is not None:
        conn = np.asarray(lines, dtype=np.int64).reshape(-1)
        out += ["      <Lines>",
                _data_array(conn, "connectivity", "        "),
                _data_array(np.arange(2, 2 * nlines + 1, 2, dtype=np.int64), "offsets",
                            "        "),
                "      </Lines>"]
    out += ["    </Piece>", "  </PolyData>", "</VTKFile>", ""]
    return "\n".join(out)


# -- .vtu / .vtk through meshio -------------------------------------------------------------
def _meshio():
    try:
        import meshio
    except ImportError:      # pragma: no cover - meshio is a dependency
        raise InputError("writing .vtu and legacy .vtk files needs the meshio package "
                         "(pip install meshio); .vtp files need nothing") from None
    return meshio


def _legacy_safe(a: np.ndarray) -> np.ndarray:
    """Legacy VTK readers know int (32 bit) better than vtktypeint64; floats stay doubles."""
    if a.dtype == np.bool_:
        return a.astype(np.int32)
    if a.dtype.kind in "iu":
        if a.size == 0 or (a.min() >= -2 ** 31 and a.max() < 2 ** 31):
            return a.astype(np.int32)
        return a.astype(np.int64)
    return a.astype(np.float64)


def write_meshio(path: str, fmt: str, points: np.ndarray, cells: tuple[str, np.ndarray],
                 point_data: dict | None = None, cell_data: dict | None = None,
                 fsync: bool = False) -> None:
    """Write ``.vtu`` or legacy ``.vtk`` atomically through meshio."""
    meshio = _meshio()
    if fmt == ".vtk":
        point_data = {k: _legacy_safe(np.asarray(v)) for k, v in (point_data or {}).items()}
        cell_data = {k: _legacy_safe(np.asarray(v)) for k, v in (cell_data or {}).items()}
    else:
        point_data = {k: (np.asarray(v).astype(np.uint8) if np.asarray(v).dtype == np.bool_
                          else np.asarray(v)) for k, v in (point_data or {}).items()}
        cell_data = {k: (np.asarray(v).astype(np.uint8) if np.asarray(v).dtype == np.bool_
                         else np.asarray(v)) for k, v in (cell_data or {}).items()}
    mesh = meshio.Mesh(np.asarray(points, dtype=np.float64).reshape(-1, 3),
                       [(cells[0], np.asarray(cells[1], dtype=np.int64))],
                       point_data=point_data,
                       cell_data={k: [v] for k, v in cell_data.items()})
    with atomic_path(path, fsync=fsync) as tmp:
        if fmt == ".vtk":
            meshio.write(tmp, mesh, file_format="vtk42", binary=True)
        else:       # uncompressed: fast, and meshio cannot read back an empty compressed array
            meshio.write(tmp, mesh, file_format="vtu", binary=True, compression=None)


def _suffix(filename: str) -> str:
    for suffix in FORMATS:
        if filename.endswith(suffix):
            return suffix
    raise InputError(f"VTK dump file '{filename}': the suffix chooses the format",
                     token=filename, allowed=list(FORMATS))


class VTKDump(Dump):
    """What the particle and the contact VTK dumps share: format, ``*`` and the series."""

    MODIFY_KEYS = Dump.MODIFY_KEYS + ("pvd",)

    def __init__(self, id, group, every, filename):
        super().__init__(id, group, every, filename)
        self.format = _suffix(self.filename)
        if not self.multifile:
            raise InputError(f"dump {self.style} writes one file per snapshot: put a '*' in "
                             f"the file name (e.g. post/{id}_*{self.format}), it becomes the "
                             "step number", token=self.filename)
        self.series = Series(series_path(self.filename, id))
        self.write_series = self.format != ".vtk"

    def _modify(self, key, value):
        if key == "pvd":
            on = _yes_no(value, "dump_modify pvd")
            if on and self.format == ".vtk":
                raise InputError(LEGACY_NO_PVD.format(id=self.id), token=value)
            self.write_series = on
        else:
            super()._modify(key, value)

    def check(self, sim) -> None:
        if self.format == ".vtk" and self.multifile:
            sim.warn(f"dump {self.id}: {LEGACY_NO_PVD.format(id=self.id)}; ParaView opens "
                     f"{self.filename} as a file series (without times)")
        self._check_series(sim)
        super().check(sim)

    def output_paths(self, step: int) -> list[str]:
        paths = super().output_paths(step)
        return paths + [os.fspath(self.series.path)] if self.write_series else paths

    def _check_series(self, sim) -> None:
        self._unique_series(sim)

    def _unique_series(self, sim) -> None:
        """Two VTK dumps whose names give the same .pvd (post/d_*.vtu and post/d_*.vtp): the
        later one (in definition order) writes ``<name>_<dump ID>.pvd`` instead, said once."""
        if not self.write_series:
            return
        for other in sim.outputs.values():
            if other is self:
                return
            if (isinstance(other, VTKDump) and other.write_series
                    and other.series.path == self.series.path):
                old = self.series.path
                self.series.path = old.with_name(f"{old.stem}_{self.id}.pvd")
                sim.warn(f"dump {self.id}: dump {other.id} writes the series {old} already; "
                         f"dump {self.id} writes {self.series.path}")
                return

    def publish_snapshot(self, sim, path: str) -> None:
        if self.write_series:
            self.series.fsync = self.fsync
            self.series.add(sim.time, sim.step, path)


class ParticleVTKDump(SortedById, VTKDump):
    """``dump ID group custom/vtk N file*.vtu|.vtp|.vtk col ...`` (LIGGGHTS)."""

    style = "custom/vtk"
    MODIFY_KEYS = VTKDump.MODIFY_KEYS + ("sort",)

    def __init__(self, id, group, every, filename, columns):
        super().__init__(id, group, every, filename)
        if not columns:
            raise InputError("dump custom/vtk needs columns (id type x y z vx vy vz radius ...)")
        for word in columns:
            check_column(word, self.style)
        self.columns = list(columns)
        self.sort = True
        self.arrays = self._plan()

    def _plan(self) -> list[tuple[str, tuple[str, ...]]]:
        """(array name, columns) in the order the columns first appear."""
        present = set(self.columns)
        plan, done = [], set()
        for word in self.columns:
            if word in done or word in ("x", "y", "z"):
                continue
            for triple, name in VECTORS.items():
                if word in triple and present.issuperset(triple):
                    plan.append((name, triple))
                    done.update(triple)
                    break
            else:
                plan.append((word, (word,)))
                done.add(word)
        return plan

    def check(self, sim) -> None:
        super().check(sim)
        for word in self.columns:
            check_column_refs(sim, word)

    def data(self, sim) -> tuple[np.ndarray, dict]:
        rows = rows_by_id(sim, self.group) if self.sort else sim.group_rows(self.group)
        cache: dict = {}
        point_data = {}
        for name, cols in self.arrays:
            values = [peratom_column(sim, c, rows, cache) for c in cols]
            point_data[name] = values[0] if len(cols) == 1 else np.column_stack(values)
        return sim.state.x[rows].copy(), point_data

    def snapshot(self, sim) -> None:
        points, point_data = self.data(sim)
        path = self.path_for(sim.step)
        if self.format == ".vtp":
            atomic_write(path, polydata_xml(points, verts=True, point_data=point_data),
                         fsync=self.fsync)
        else:
            n = points.shape[0]
            write_meshio(path, self.format, points,
                         ("vertex", np.arange(n, dtype=np.int64).reshape(n, 1)),
                         point_data=point_data, fsync=self.fsync)
        self.publish_snapshot(sim, path)


class ContactVTKDump(VTKDump):
    """``dump ID group local/gran/vtk N file*.vtp computeID`` (LIGGGHTS): contacts as lines.
    Which contacts: those of the compute (its group); the dump's group is not used, as for
    LAMMPS' local dumps."""

    style = "local/gran/vtk"

    def __init__(self, id, group, every, filename, compute_id: str):
        super().__init__(id, group, every, filename)
        self.compute_id = compute_id

    def check(self, sim) -> None:
        super().check(sim)
        c = get_compute(sim, self.compute_id, self.compute_id)
        if not hasattr(c, "table"):
            raise InputError(f"dump local/gran/vtk needs a compute pair/gran/local, and compute "
                             f"{self.compute_id} is {c.style}", token=self.compute_id)

    def data(self, sim) -> tuple[np.ndarray, np.ndarray, dict]:
        t = get_compute(sim, self.compute_id, self.compute_id).table(sim)
        m = t["id1"].size
        points = np.empty((2 * m, 3))
        points[0::2] = t["x1"]
        points[1::2] = t["x2"]
        lines = np.arange(2 * m, dtype=np.int64).reshape(m, 2)
        d = t["x1"] - t["x2"]
        dist = np.linalg.norm(d, axis=1)
        n = d / np.where(dist > 0, dist, 1.0)[:, None]
        force = t["fn"] + t["ft"]
        cell_data = {
            "force": force, "force_normal": t["fn"], "force_tangential": t["ft"],
            "normal_force": np.einsum("ij,ij->i", t["fn"], n),
            "force_magnitude": np.linalg.norm(force, axis=1),
            "delta": t["delta"], "contact_radius": t["contact_radius"],
            "contactArea": np.pi * t["contact_radius"] ** 2,
            "neck": t["neck"].astype(np.int32), "id1": t["id1"].astype(np.int64),
            "id2": t["id2"].astype(np.int64), "periodic": t["periodic"].astype(np.int32)}
        return points, lines, cell_data

    def snapshot(self, sim) -> None:
        points, lines, cell_data = self.data(sim)
        path = self.path_for(sim.step)
        if self.format == ".vtp":
            atomic_write(path, polydata_xml(points, lines=lines, cell_data=cell_data),
                         fsync=self.fsync)
        else:
            write_meshio(path, self.format, points, ("line", lines), cell_data=cell_data,
                         fsync=self.fsync)
        self.publish_snapshot(sim, path)

    def describe(self) -> str:
        return f"{super().describe()} {self.compute_id}"
