"""Mesh dumps (LIGGGHTS): ``dump ID group mesh/stl N file*.stl [binary] [region R] [meshID ...]``
and ``dump ID group mesh/vtk N file*.vtk|.vtp|.vtu [output face|interpolate] [stress] [id]
[vel] ... [meshID ...]``.

The meshes are the ``fix mesh/surface`` fixes (any fix with a ``mesh`` attribute: a triangle
mesh with ``vertices`` (ntri, 3, 3), ``normals``, ``areas`` and ``cell_data()``), all of them
in definition order unless mesh IDs are given; they are looked up at every snapshot, so a mesh
defined after the dump is written too. No mesh at all is an error at the start of the run. The
group is not used (as in LIGGGHTS). ``*`` in the file name becomes the step; without it, the one
file is rewritten at each snapshot (LIGGGHTS requires the ``*``; jkrdem allows this for
``write_dump``). Every file is written atomically.

mesh/stl writes all the meshes as one solid (corners as they are now, facet normals from the
corner order), ASCII (exact doubles) or, with ``binary``, binary (float32). ``local``,
``ghost`` and ``all`` are accepted: one process holds every triangle. ``region R`` keeps the
triangles whose centroid lies in region R.

mesh/vtk writes the triangles by suffix: legacy ASCII ``.vtk`` (written here, an
UNSTRUCTURED_GRID of triangles as LIGGGHTS writes it), XML PolyData ``.vtp`` (binary, written
here) or XML ``.vtu`` (meshio), with a ``.pvd`` series as the particle
VTK dumps (XML formats only: ParaView's .pvd reader opens no legacy files). With ``output face`` (the default) each triangle has its own three points and the
keywords give CELL_DATA; with ``output interpolate`` shared corners are merged and each point
gets the mean of the triangles around it, as LIGGGHTS. The keywords and the arrays they give
(LIGGGHTS' names): ``stress`` → pressure, shearstress; ``stresscomponents`` → stress (force /
area, vector); ``id`` → meshid; ``vel`` → v; ``wear`` → wear; ``temp`` → Temp; ``owner`` → owner
(always 0: one process); ``area`` → area; ``aedges`` → active_edges; ``acorners`` →
active_corners; ``index`` → index; ``nneighs`` → nneighs; ``distaa`` → min_active_edge_dist.
Data come from each mesh's ``cell_data()``; what no mesh has at a snapshot is left out, said
once, and a mesh that lacks what another has gets zeros (as LIGGGHTS).
"""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from .atomic import atomic_write
from .outputs import Dump
from .stl import write_stl
from .vtk import _BYTE_ORDER, Series, VTKDump, _data_array, _suffix, series_path, write_meshio

# keyword -> [(array name, cell_data keys it is read from, or None when computed here)]
VTK_KEYWORDS = {
    "stress": [("pressure", ("pressure", "sigma_n")),
               ("shearstress", ("shear_stress", "shearstress", "sigma_t"))],
    "stresscomponents": [("stress", ("force", "f"))],
    "id": [("meshid", ("id",))],
    "vel": [("v", ("velocity", "v"))],
    "wear": [("wear", ("wear",))],
    "temp": [("Temp", ("temperature", "T"))],
    "owner": [("owner", None)],
    "area": [("area", None)],
    "aedges": [("active_edges", ("active_edges", "n_active_edges"))],
    "acorners": [("active_corners", ("active_corners", "n_active_corners"))],
    "index": [("index", None)],
    "nneighs": [("nneighs", ("nneighs",))],
    "distaa": [("min_active_edge_dist", ("min_active_edge_dist", "minActiveEdgeDist"))],
}
_WHY = {"stress": "it needs fix mesh/surface/stress", "vel": "the mesh reports no velocity",
        "stresscomponents":
        "it needs fix mesh/surface/stress", "wear": "jkrdem has no wear model",
        "temp": "jkrdem has no heat transfer"}
STL_KEYWORDS = ("binary", "local", "ghost", "all", "region")


def mesh_fixes(sim) -> dict:
    """The fixes that carry a triangle mesh, by ID, in definition order."""
    return {fid: f for fid, f in sim.fixes.items()
            if hasattr(getattr(f, "mesh", None), "vertices")}


class MeshDump(Dump):
    """What both mesh dumps share: which meshes, and the file name without ``*``."""

    def __init__(self, id, group, every, filename, mesh_ids=()):
        super().__init__(id, group, every, filename)
        self.mesh_ids = list(mesh_ids)

    def meshes(self, sim) -> list[tuple[str, object]]:
        """(fix ID, mesh) of every mesh to write; InputError naming the dump if none."""
        fixes = mesh_fixes(sim)
        if not self.mesh_ids:
            if not fixes:
                raise InputError(f"dump {self.id} {self.style}: there is no mesh to write; "
                                 "define a fix mesh/surface first", token=self.id)
            return [(fid, f.mesh) for fid, f in fixes.items()]
        for mid in self.mesh_ids:
            if mid not in fixes:
                raise unknown(f"mesh for dump {self.id} {self.style}", mid, fixes)
        return [(mid, fixes[mid].mesh) for mid in self.mesh_ids]

    def check(self, sim) -> None:
        super().check(sim)
        self.meshes(sim)

    def describe(self) -> str:
        return " ".join([super().describe()] + self.describe_args())

    def describe_args(self) -> list[str]:
        return list(self.mesh_ids)


class MeshSTLDump(MeshDump):
    """``dump ID group mesh/stl N file*.stl [binary] [region R] [meshID ...]`` (LIGGGHTS)."""

    style = "mesh/stl"

    def __init__(self, id, group, every, filename, mesh_ids=(), *, binary=False, region=None):
        super().__init__(id, group, every, filename, mesh_ids)
        self.binary = bool(binary)
        self.region = region

    def check(self, sim) -> None:
        super().check(sim)
        if self.region is not None and self.region not in sim.regions:
            raise unknown(f"region for dump {self.id} mesh/stl", self.region, sim.regions)

    def triangles(self, sim) -> np.ndarray:
        tri = [np.asarray(m.vertices, dtype=np.float64).reshape(-1, 3, 3)
               for _, m in self.meshes(sim)]
        tri = np.concatenate(tri) if tri else np.zeros((0, 3, 3))
        if self.region is not None:
            tri = tri[sim.regions[self.region].contains(tri.mean(axis=1))]
        return tri

    def snapshot(self, sim) -> None:
        write_stl(self.path_for(sim.step), self.triangles(sim), name=f"jkrdem_{self.id}",
                  binary=self.binary, fsync=self.fsync)

    def describe_args(self):
        extra = (["binary"] if self.binary else []) + (["region", self.region]
                                                       if self.region else [])
        return extra + super().describe_args()


class MeshVTKDump(MeshDump, VTKDump):
    """``dump ID group mesh/vtk N file*.vtk|.vtp|.vtu [output face|interpolate] kw ...
    [meshID ...]`` (LIGGGHTS keywords; see the module)."""

    style = "mesh/vtk"

    def __init__(self, id, group, every, filename, keywords=(), mesh_ids=(), *,
                 interpolate=False):
        Dump.__init__(self, id, group, every, filename)   # VTKDump's own would require '*'
        self.mesh_ids = list(mesh_ids)
        self.format = _suffix(self.filename)
        self.series = Series(series_path(self.filename, id))
        self.write_series = self.multifile and self.format != ".vtk"
        for kw in keywords:
            if kw not in VTK_KEYWORDS:
                raise unknown("dump mesh/vtk keyword", kw, VTK_KEYWORDS)
        self.keywords = list(dict.fromkeys(keywords))
        self.interpolate = bool(interpolate)
        self._noted: set = set()

    def _note(self, sim, key, text) -> None:
        if key not in self._noted:
            self._noted.add(key)
            sim.log(f"dump {self.id} mesh/vtk: {text}")

    def data(self, sim) -> tuple[np.ndarray, dict]:
        """Triangles (ntri, 3, 3) of all the meshes and the requested per-triangle arrays."""
        meshes = self.meshes(sim)
        tri = [np.asarray(m.vertices, dtype=np.float64).reshape(-1, 3, 3) for _, m in meshes]
        cells = {}
        for kw in self.keywords:
            for name, keys in VTK_KEYWORDS[kw]:
                parts, have = [], []
                for (mid, m), t in zip(meshes, tri):
                    value = _cell_value(kw, keys, m, t.shape[0])
                    parts.append(value)
                    have.append(value is not None)
                what = kw if name == kw else f"{kw} ({name})"
                if not any(have):
                    why = _WHY.get(kw, "jkrdem does not compute it")
                    self._note(sim, name, f"{what} is not available at step {sim.step} "
                               f"({why}); left out while missing")
                    continue
                shape = next(p.shape[1:] for p in parts if p is not None)
                for i, (p, (mid, _)) in enumerate(zip(parts, meshes)):
                    if p is None:
                        parts[i] = np.zeros((tri[i].shape[0],) + shape)
                        self._note(sim, (name, mid), f"{what} is not available for mesh "
                                   f"{mid}; written as 0 there")
                cells[name] = np.concatenate(parts)
        tri = np.concatenate(tri) if tri else np.zeros((0, 3, 3))
        return tri, cells

    def snapshot(self, sim) -> None:
        tri, cells = self.data(sim)
        n = tri.shape[0]
        if self.interpolate:
            points, conn = np.unique(tri.reshape(-1, 3), axis=0, return_inverse=True)
            conn = conn.reshape(n, 3)
            point_data, cell_data = _to_points(cells, conn, points.shape[0]), {}
        else:
            points, conn = tri.reshape(-1, 3), np.arange(3 * n, dtype=np.int64).reshape(n, 3)
            point_data, cell_data = {}, cells
        path = self.path_for(sim.step)
        if self.format == ".vtk":
            text = legacy_vtk(points, conn, point_data=point_data, cell_data=cell_data,
                                   title=f"jkrdem dump {self.id} mesh/vtk step {sim.step}")
            atomic_write(path, text, fsync=self.fsync)
        elif self.format == ".vtp":
            atomic_write(path, polys_xml(points, conn, point_data, cell_data), fsync=self.fsync)
        else:
            write_meshio(path, ".vtu", points, ("triangle", conn), point_data=point_data,
                         cell_data=cell_data, fsync=self.fsync)
        self.publish_snapshot(sim, path)

    def describe_args(self):
        return (["output", "interpolate"] if self.interpolate else []) + self.keywords \
            + super().describe_args()


def _cell_value(kw: str, keys, mesh, ntri: int):
    """One mesh's array for one keyword, or None when the mesh does not have it."""
    if keys is None:
        if kw == "area":
            return np.asarray(mesh.areas, dtype=np.float64).reshape(ntri)
        return (np.zeros if kw == "owner" else np.arange)(ntri, dtype=np.int32)
    data = mesh.cell_data() or {}
    key = next((k for k in keys if k in data), None)
    if key is None:
        if kw == "id":        # a triangle's id is its place in its mesh unless the mesh says
            return np.arange(ntri, dtype=np.int64)
        return None
    value = np.asarray(data[key])
    if value.ndim == 3:        # per-corner values (node velocities): their mean, as LIGGGHTS
        value = value.mean(axis=1)
    if kw == "stresscomponents":
        areas = np.asarray(mesh.areas, dtype=np.float64).reshape(ntri, 1)
        value = np.divide(value, areas, out=np.zeros(value.shape), where=areas > 0)
    return value.reshape((ntri,) + value.shape[1:])


def _to_points(cells: dict, conn: np.ndarray, npoints: int) -> dict:
    """Cell values to the merged points: the mean over the triangles around each point."""
    count = np.bincount(conn.ravel(), minlength=npoints).astype(np.float64)
    out = {}
    for name, v in cells.items():
        v = np.asarray(v, dtype=np.float64)
        s = np.zeros((npoints,) + v.shape[1:])
        np.add.at(s, conn.ravel(), np.repeat(v, 3, axis=0))
        out[name] = s / count.reshape((-1,) + (1,) * (v.ndim - 1))
    return out


# -- writers -------------------------------------------------------------------------------
def _legacy_block(name: str, v: np.ndarray) -> str:
    name = "_".join(name.split())
    kind = "int" if v.dtype.kind in "iub" else "double"
    rows = v.astype(np.int64 if kind == "int" else np.float64).reshape(v.shape[0], -1)
    fmt = ("%d" if kind == "int" else "%r")
    body = "\n".join(" ".join([fmt] * rows.shape[1]) for _ in range(rows.shape[0]))
    body = body % tuple(rows.ravel().tolist()) if rows.size else ""
    if rows.shape[1] == 3:
        head = f"VECTORS {name} {kind}\n"
    else:
        head = f"SCALARS {name} {kind} {rows.shape[1]}\nLOOKUP_TABLE default\n"
    return head + body + ("\n" if rows.size else "")


def legacy_vtk(points, conn, *, point_data=None, cell_data=None, title="jkrdem") -> str:
    """A legacy ASCII VTK file (version 3.0) of the triangles ``conn`` (n, 3), exact doubles;
    arrays of 3 columns are VECTORS, others SCALARS. The dataset is an UNSTRUCTURED_GRID of
    VTK_TRIANGLE cells, as LIGGGHTS writes it (and meshio reads it; not POLYDATA)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    conn = np.asarray(conn, dtype=np.int64).reshape(-1, 3)
    n = conn.shape[0]
    head = ["# vtk DataFile Version 3.0", " ".join(title.split())[:255], "ASCII",
            "DATASET UNSTRUCTURED_GRID", f"POINTS {points.shape[0]} double", ""]
    text = "\n".join(head)
    text += ("%r %r %r\n" * points.shape[0]) % tuple(points.ravel().tolist())
    text += f"CELLS {n} {4 * n}\n" + ("3 %d %d %d\n" * n) % tuple(conn.ravel().tolist())
    text += f"CELL_TYPES {n}\n" + "5\n" * n          # 5 = VTK_TRIANGLE
    for tag, size, data in (("POINT_DATA", points.shape[0], point_data),
                            ("CELL_DATA", n, cell_data)):
        if data:
            text += f"{tag} {size}\n" + "".join(_legacy_block(k, np.asarray(v))
                                                for k, v in data.items())
    return text


def polys_xml(points, conn, point_data=None, cell_data=None) -> str:
    """VTK XML PolyData (binary, inline base64) of the triangles ``conn`` (n, 3)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    conn = np.asarray(conn, dtype=np.int64).reshape(-1, 3)
    n, ind = conn.shape[0], "        "
    out = ['<?xml version="1.0"?>',
           f'<VTKFile type="PolyData" version="1.0" byte_order="{_BYTE_ORDER}" '
           'header_type="UInt64">', "  <PolyData>",
           f'    <Piece NumberOfPoints="{points.shape[0]}" NumberOfVerts="0" NumberOfLines="0" '
           f'NumberOfStrips="0" NumberOfPolys="{n}">']
    for tag, data in (("PointData", point_data), ("CellData", cell_data)):
        if data:
            out += [f"      <{tag}>"] + [_data_array(np.asarray(v), k, ind)
                                        for k, v in data.items()] + [f"      </{tag}>"]
    out += ["      <Points>", _data_array(points, "Points", ind), "      </Points>",
            "      <Polys>", _data_array(conn.ravel(), "connectivity", ind),
            _data_array(np.arange(3, 3 * n + 1, 3, dtype=np.int64), "offsets", ind),
            "      </Polys>", "    </Piece>", "  </PolyData>", "</VTKFile>", ""]
    return "\n".join(out)


# -- script arguments ------------------------------------------------------------------------
def _mesh_id(sim, word: str, style: str, keywords) -> str:
    fixes = mesh_fixes(sim)
    if word in fixes:
        return word
    if word in sim.fixes:
        raise InputError(f"dump {style}: fix {word} is not a mesh (fix mesh/surface)",
                         token=word)
    raise unknown(f"dump {style} keyword or mesh ID", word, list(keywords) + list(fixes))


def stl_dump(sim, did, group, every, file, args) -> MeshSTLDump:
    """``dump ... mesh/stl`` from its script words."""
    binary, region, ids, i = False, None, [], 0
    while i < len(args):
        word = args[i]
        if word == "binary":
            binary = True
        elif word == "region":
            if i + 1 >= len(args):
                raise InputError("dump mesh/stl region needs a region ID", token=word)
            region = args[i + 1]
            if region not in sim.regions:
                raise unknown("region ID", region, sim.regions)
            i += 1
        elif word not in ("local", "ghost", "all"):   # one process: all triangles are local
            ids.append(_mesh_id(sim, word, "mesh/stl", STL_KEYWORDS))
        i += 1
    return MeshSTLDump(did, group, every, file, ids, binary=binary, region=region)


def vtk_dump(sim, did, group, every, file, args) -> MeshVTKDump:
    """``dump ... mesh/vtk`` from its script words."""
    keywords, ids, interpolate, i = [], [], False, 0
    while i < len(args):
        word = args[i]
        if word == "output":
            if i + 1 >= len(args) or args[i + 1] not in ("face", "interpolate"):
                raise unknown("dump mesh/vtk output mode", args[i + 1] if i + 1 < len(args)
                              else "", ("face", "interpolate"))
            interpolate = args[i + 1] == "interpolate"
            i += 1
        elif word in VTK_KEYWORDS:
            keywords.append(word)
        else:
            ids.append(_mesh_id(sim, word, "mesh/vtk", ("output",) + tuple(VTK_KEYWORDS)))
        i += 1
    return MeshVTKDump(did, group, every, file, keywords, ids, interpolate=interpolate)
