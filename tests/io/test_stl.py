"""STL reading and writing: exact ASCII round trip (float64), binary round trip (float32, the
format's precision), facet normals, degenerate triangles dropped and counted, errors that name
the file, and the LIGGGHTS tutorial meshes."""
import os
import struct
from pathlib import Path

import numpy as np
import pytest

from jkrdem import InputError
from jkrdem.io.stl import DEGENERATE_HEIGHT, degenerate, normals_and_areas, read_stl, write_stl

stl_mesh = pytest.importorskip("stl.mesh")

_REPO = Path(__file__).resolve().parents[2]
_TUTORIALS = [p / "peer" / "liggghts-tutorials" for p in (_REPO.parent / "shared",
                                                          Path("/work/shared"))]
TUTORIALS = next((p for p in _TUTORIALS if p.is_dir()), None)
# triangle counts of the tutorial meshes (counted from their 'facet' lines)
TUTORIAL_COUNTS = {"conveyor/meshes/box.stl": 10, "conveyor/meshes/conveyor.stl": 2,
                   "conveyor/meshes/insertion_face.stl": 2, "insert_stream/meshes/face.stl": 86,
                   "meshGran/meshes/insertion_face.stl": 2, "meshGran/meshes/mesh.stl": 92,
                   "movingMeshGran/meshes/bucket.stl": 28}


def random_triangles(n=500, seed=3, scale=0.05):
    """Random doubles (17 significant digits), so that the round trip is tested beyond short
    decimals; a mesh of one size (triangles much smaller than the mesh would be dropped)."""
    rng = np.random.default_rng(seed)
    return scale * rng.normal(size=(n, 3, 3)) + rng.normal(size=(1, 1, 3))


def test_ascii_round_trip_is_exact(tmp_path):
    tri = random_triangles()
    write_stl(tmp_path / "a.stl", tri, name="my part")
    back, dropped = read_stl(tmp_path / "a.stl")
    assert dropped == 0 and back.dtype == np.float64
    assert np.array_equal(back, tri)                      # bit for bit
    text = (tmp_path / "a.stl").read_text()
    assert text.startswith("solid my part\n") and text.endswith("endsolid my part\n")
    # another reader agrees (numpy-stl reads ASCII into float32)
    other = stl_mesh.Mesh.from_file(str(tmp_path / "a.stl"))
    assert np.array_equal(other.vectors, tri.astype(np.float32))
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


def test_binary_round_trip_is_exact_to_float32(tmp_path):
    """Binary STL stores float32: what comes back is the float32 rounding of what was written,
    exactly, so the error is at most half a float32 ulp (relative 2**-24 = 6e-8)."""
    tri = random_triangles()
    write_stl(tmp_path / "b.stl", tri, binary=True)
    raw = (tmp_path / "b.stl").read_bytes()
    assert len(raw) == 84 + 50 * len(tri) and not raw.startswith(b"solid")
    back, dropped = read_stl(tmp_path / "b.stl")
    assert dropped == 0
    assert np.array_equal(back, tri.astype(np.float32).astype(np.float64))
    rel = np.abs(back - tri) / np.abs(tri)
    print(f"binary STL round trip: max relative error {rel.max():.3g}")
    assert rel.max() <= 2.0 ** -24


def test_facet_normals_follow_the_corner_order(tmp_path):
    tri = random_triangles(50)
    expected, _ = normals_and_areas(tri)
    for binary in (False, True):
        write_stl(tmp_path / "n.stl", tri, binary=binary)
        m = stl_mesh.Mesh.from_file(str(tmp_path / "n.stl"), calculate_normals=False)
        assert np.allclose(m.normals, expected, atol=1e-6)
    # LIGGGHTS' convention: counter-clockwise seen from where the normal points
    n, a = normals_and_areas([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    assert np.array_equal(n, [[0, 0, 1]]) and a[0] == 0.5


def test_binary_file_whose_header_starts_with_solid(tmp_path):
    tri = random_triangles(7)
    write_stl(tmp_path / "b.stl", tri, binary=True)
    raw = bytearray((tmp_path / "b.stl").read_bytes())
    raw[:12] = b"solid thing "           # as some CAD exporters write binary headers
    (tmp_path / "b.stl").write_bytes(bytes(raw))
    back, _ = read_stl(tmp_path / "b.stl")
    assert np.array_equal(back, tri.astype(np.float32))


def degenerate_set():
    good = random_triangles(10, seed=5, scale=1.0)
    L = 1.0      # less than the mesh size: the sliver below is degenerate whatever the mesh
    bad = np.array([
        [[0, 0, 0], [1, 0, 0], [1, 0, 0]],                       # repeated corner
        [[0, 0, 0], [0, 0, 0], [0, 0, 0]],                       # a point
        [[0, 0, 0], [1, 1, 1], [2, 2, 2]],                       # collinear
        [[0, 0, 0], [2, 0, 0], [1, 1e-3 * DEGENERATE_HEIGHT * L, 0]],  # a sliver
    ], dtype=np.float64)
    kept_sliver = np.array([[[0, 0, 0], [2, 0, 0], [1, 1e-3, 0]]])  # thin but real
    tri = np.concatenate([good[:4], bad[:2], good[4:], bad[2:], kept_sliver])
    return tri, np.concatenate([good, kept_sliver]), len(bad)


@pytest.mark.parametrize("binary", [False, True])
def test_degenerate_triangles_are_dropped_and_counted(tmp_path, binary):
    tri, kept, nbad = degenerate_set()
    assert degenerate(tri).sum() == nbad
    write_stl(tmp_path / "d.stl", tri, binary=binary)
    back, dropped = read_stl(tmp_path / "d.stl")
    assert dropped == nbad == 4
    want = kept.astype(np.float32) if binary else kept
    assert np.array_equal(back, want)


def test_multi_solid_and_upper_case_ascii(tmp_path):
    a, b = random_triangles(3, seed=1), random_triangles(2, seed=2)
    write_stl(tmp_path / "a.stl", a, name="a")
    write_stl(tmp_path / "b.stl", b, name="b")
    text = (tmp_path / "a.stl").read_text() + (tmp_path / "b.stl").read_text().upper()
    (tmp_path / "ab.stl").write_text(text)
    back, _ = read_stl(tmp_path / "ab.stl")
    assert np.array_equal(back, np.concatenate([a, b]))


def _message(path):
    with pytest.raises(InputError) as err:
        read_stl(path)
    assert str(path) in str(err.value)
    return str(err.value)


def test_errors_name_the_file(tmp_path):
    assert "does not exist" in _message(tmp_path / "missing.stl")
    (tmp_path / "dir.stl").mkdir()
    assert "cannot read" in _message(tmp_path / "dir.stl")
    (tmp_path / "junk.stl").write_text("hello world\n" * 20)
    assert "not an STL file" in _message(tmp_path / "junk.stl")
    (tmp_path / "empty.stl").write_text("solid x\nendsolid x\n")
    assert "no triangles" in _message(tmp_path / "empty.stl")
    good = random_triangles(3)
    write_stl(tmp_path / "g.stl", good)
    text = (tmp_path / "g.stl").read_text()
    lines = text.splitlines(keepends=True)
    (tmp_path / "two.stl").write_text("".join(lines[:4] + lines[5:]))      # facet 1: 2 vertices
    assert "facet 1 has 2 vertices" in _message(tmp_path / "two.stl")
    (tmp_path / "num.stl").write_text(text.replace(lines[11].split()[1], "1.2.3", 1))
    assert "facet 2: '1.2.3' is not a number" in _message(tmp_path / "num.stl")
    (tmp_path / "nan.stl").write_text(text.replace(lines[11].split()[1], "nan", 1))
    assert "facet 2 has a coordinate that is not a finite number" in _message(
        tmp_path / "nan.stl")
    (tmp_path / "cut.stl").write_text(text[:text.rindex("vertex") + 9])
    assert "ends inside facet 3" in _message(tmp_path / "cut.stl")
    flat = np.array([[[0, 0, 0], [1, 1, 1], [2, 2, 2]]], dtype=float)
    write_stl(tmp_path / "flat.stl", flat)
    assert "all 1 triangles are degenerate" in _message(tmp_path / "flat.stl")
    write_stl(tmp_path / "bin.stl", good, binary=True)
    raw = (tmp_path / "bin.stl").read_bytes()
    (tmp_path / "short.stl").write_bytes(raw[:80] + struct.pack("<I", 5) + raw[84:])
    assert "not an STL file" in _message(tmp_path / "short.stl")


@pytest.mark.skipif(TUTORIALS is None, reason="the LIGGGHTS tutorials (shared/peer) are absent")
@pytest.mark.parametrize("rel", sorted(TUTORIAL_COUNTS))
def test_liggghts_tutorial_meshes_read(rel):
    path = TUTORIALS / rel
    tri, dropped = read_stl(path)
    nfacets = sum(1 for w in path.read_bytes().lower().split() if w == b"facet")
    print(f"{rel}: {tri.shape[0]} triangles, {dropped} dropped")
    assert tri.shape == (TUTORIAL_COUNTS[rel], 3, 3) and dropped == 0
    assert nfacets == TUTORIAL_COUNTS[rel]
    other = stl_mesh.Mesh.from_file(str(path))
    assert np.array_equal(tri.astype(np.float32), other.vectors)
