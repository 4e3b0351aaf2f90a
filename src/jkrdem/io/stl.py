"""STL triangle meshes: :func:`read_stl` and :func:`write_stl`.

Triangles are float64 arrays of shape (ntri, 3, 3): triangle, corner, coordinate. The facet
normal stored in a file is ignored on reading and recomputed on writing from the corner order,
``(v1 - v0) × (v2 - v0)`` (right-hand rule), as LIGGGHTS does; contacts with a mesh are
two-sided, so the orientation only matters for output and insertion faces.

Formats:

* ASCII is parsed and written here, in float64: ``vertex`` lines are read as doubles (as
  LIGGGHTS reads them, where numpy-stl would round them to float32) and written with the
  shortest representation that reads back to the same double, so an ASCII round trip is exact.
  Several ``solid`` blocks in one file are read as one mesh.
* Binary (80-byte header, uint32 count, 50 bytes per facet) is read and written with numpy-stl;
  the format stores float32, so a binary round trip is exact only to float32 (relative 6e-8).

A file is binary when its size is ``84 + 50 n`` for the count ``n`` in its header (some
exporters start binary headers with ``solid`` too), ASCII otherwise when it starts with
``solid``. Degenerate triangles are dropped on reading (see :func:`degenerate`).
"""
from __future__ import annotations

import io
import os
import struct
from pathlib import Path

import numpy as np

from ..core.errors import InputError
from .atomic import atomic_path, atomic_write

# A triangle thinner than this fraction of the mesh size is dropped: a collinear triangle stored
# in float32 (binary STL, relative precision 6e-8) comes back with a height of about 1e-7 of the
# coordinates, and a gap this thin is invisible to any particle.
DEGENERATE_HEIGHT = 1e-6
_HEADER, _FACET = 84, 50


def normals_and_areas(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit normals (right-hand rule over the corner order; zero for a degenerate triangle)
    and areas of (ntri, 3, 3) triangles."""
    t = np.asarray(triangles, dtype=np.float64).reshape(-1, 3, 3)
    cross = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    twice = np.linalg.norm(cross, axis=1)
    normals = np.divide(cross, twice[:, None], out=np.zeros_like(cross),
                        where=twice[:, None] > 0)
    return normals, 0.5 * twice


def degenerate(triangles: np.ndarray) -> np.ndarray:
    """Which triangles are degenerate: two corners equal, or a height (twice the area over the
    longest edge) below ``DEGENERATE_HEIGHT`` times the mesh size (its bounding-box diagonal)."""
    t = np.asarray(triangles, dtype=np.float64).reshape(-1, 3, 3)
    if t.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    edges = np.stack([t[:, 1] - t[:, 0], t[:, 2] - t[:, 1], t[:, 0] - t[:, 2]], axis=1)
    repeated = np.any(np.all(edges == 0.0, axis=2), axis=1)
    longest = np.linalg.norm(edges, axis=2).max(axis=1)
    _, area = normals_and_areas(t)
    pts = t.reshape(-1, 3)
    size = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
    height = np.divide(2.0 * area, longest, out=np.zeros_like(area), where=longest > 0)
    return repeated | (height <= DEGENERATE_HEIGHT * size)


# -- reading ---------------------------------------------------------------------------------
def read_stl(path: str | os.PathLike) -> tuple[np.ndarray, int]:
    """Read an ASCII or binary STL file: ``(triangles, dropped)`` with triangles float64
    (ntri, 3, 3) and ``dropped`` the number of degenerate triangles left out (the caller warns).
    A missing, unreadable, malformed or empty file is an :class:`InputError` naming the path."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"STL file '{path}' does not exist", token=str(path)) from None
    except OSError as err:
        raise InputError(f"cannot read STL file '{path}': {err.strerror or err}",
                         token=str(path)) from None
    if _is_binary(data):
        triangles = _read_binary(path, data)
    elif data.lstrip()[:5].lower() == b"solid":
        triangles = _parse_ascii(path, data)
    else:
        raise InputError(f"'{path}' is not an STL file: no 'solid' at the start (ASCII) and "
                         f"not 84 + 50 n bytes long (binary)", token=str(path))
    if triangles.shape[0] == 0:
        raise InputError(f"STL file '{path}' holds no triangles", token=str(path))
    if not np.all(np.isfinite(triangles)):
        bad = int(np.flatnonzero(~np.isfinite(triangles).all(axis=(1, 2)))[0])
        raise InputError(f"STL file '{path}': facet {bad + 1} has a coordinate that is not a "
                         "finite number", token=str(path))
    drop = degenerate(triangles)
    kept = triangles[~drop]
    if kept.shape[0] == 0:
        raise InputError(f"STL file '{path}': all {triangles.shape[0]} triangles are "
                         "degenerate (zero area)", token=str(path))
    return np.ascontiguousarray(kept), int(drop.sum())


def _is_binary(data: bytes) -> bool:
    if len(data) < _HEADER:
        return False
    (count,) = struct.unpack("<I", data[80:84])
    return len(data) == _HEADER + _FACET * count


def _read_binary(path: Path, data: bytes) -> np.ndarray:
    from stl import Mode
    from stl import mesh as stl_mesh
    try:
        m = stl_mesh.Mesh.from_file(str(path), calculate_normals=False, fh=io.BytesIO(data),
                                    mode=Mode.BINARY)
    except (AssertionError, ValueError, OSError, RuntimeError) as err:
        raise InputError(f"cannot read binary STL file '{path}': {err}",
                         token=str(path)) from None
    return np.asarray(m.vectors, dtype=np.float64).reshape(-1, 3, 3)


def _parse_ascii(path: Path, data: bytes) -> np.ndarray:
    tokens = data.lower().split()
    nfacets = tokens.count(b"facet")
    at = [i for i, t in enumerate(tokens) if t == b"vertex"]
    if len(at) != 3 * nfacets:
        raise InputError(f"ASCII STL file '{path}': {_bad_facet(tokens)}", token=str(path))
    if at and at[-1] + 3 >= len(tokens):
        raise InputError(f"ASCII STL file '{path}' ends inside facet {nfacets}",
                         token=str(path))
    words = [w for i in at for w in tokens[i + 1:i + 4]]
    try:
        values = np.array(words, dtype=np.bytes_).astype(np.float64)
    except ValueError:
        k = next(k for k, w in enumerate(words) if not _is_number(w))
        raise InputError(f"ASCII STL file '{path}': facet {k // 9 + 1}: "
                         f"'{words[k].decode(errors='replace')}' is not a number",
                         token=str(path)) from None
    return values.reshape(-1, 3, 3)


def _is_number(word: bytes) -> bool:
    try:
        float(word)
    except ValueError:
        return False
    return True


def _bad_facet(tokens: list[bytes]) -> str:
    """Which facet does not have three vertices (the first such)."""
    facet, count = 0, 0
    for t in tokens:
        if t == b"facet":
            if facet and count != 3:
                break
            facet, count = facet + 1, 0
        elif t == b"vertex":
            count += 1
    return f"facet {facet} has {count} vertices; a facet needs exactly 3"


# -- writing ---------------------------------------------------------------------------------
_ASCII_FACET = ("facet normal %r %r %r\n  outer loop\n    vertex %r %r %r\n"
                "    vertex %r %r %r\n    vertex %r %r %r\n  endloop\nendfacet\n")


def write_stl(path: str | os.PathLike, triangles, *, name: str = "jkrdem",
              binary: bool = False, fsync: bool = False) -> Path:
    """Write (ntri, 3, 3) triangles as an STL file, atomically; facet normals follow the
    corner order. ASCII is exact in float64, binary is float32."""
    t = np.asarray(triangles, dtype=np.float64).reshape(-1, 3, 3)
    normals, _ = normals_and_areas(t)
    name = " ".join(str(name).split()) or "jkrdem"
    if binary:
        _write_binary(path, t, normals, name, fsync)
    else:
        rows = np.concatenate([normals, t.reshape(-1, 9)], axis=1)
        body = (_ASCII_FACET * t.shape[0]) % tuple(rows.ravel().tolist())
        atomic_write(path, f"solid {name}\n{body}endsolid {name}\n", fsync=fsync)
    return Path(path)


def _write_binary(path, t: np.ndarray, normals: np.ndarray, name: str, fsync: bool) -> None:
    from stl import Mode
    from stl import mesh as stl_mesh
    data = np.zeros(t.shape[0], dtype=stl_mesh.Mesh.dtype)
    data["vectors"] = t
    data["normals"] = normals
    m = stl_mesh.Mesh(data, calculate_normals=False, name=name)
    with atomic_path(path, fsync=fsync) as tmp:
        m.save(tmp, mode=Mode.BINARY, update_normals=False)
