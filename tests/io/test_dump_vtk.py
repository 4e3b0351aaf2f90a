"""VTK dumps read back: .vtu and .vtk with meshio, .vtp with a strict XML parse that decodes
the binary arrays (and with VTK's own reader when the vtk package is installed), .pvd series."""
import base64
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import jkrdem
from helpers import make_sim
from jkrdem import InputError

meshio = pytest.importorskip("meshio")

COLS = "id type type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius mass".split()
_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "UInt8": "u1",
          "UInt64": "<u8"}


def sim_with_particles(n=5):
    sim = make_sim("model hertz tangential history", gamma=None, boundary=("p", "p", "f"))
    rng = np.random.default_rng(11)
    x = np.column_stack([np.linspace(-0.04, 0.04, n), rng.uniform(-0.02, 0.02, n),
                         rng.uniform(-0.02, 0.02, n)])
    sim.add_particles(x, radius=rng.uniform(1e-3, 2e-3, n), density=2500.0,
                      v=rng.normal(0, 0.3, (n, 3)), omega=rng.normal(0, 30, (n, 3)))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", 9.81))
    sim.dt = 1e-5
    return sim


def expected(sim):
    return {"points": sim.extract("x"), "id": sim.extract("id"), "type": sim.extract("type"),
            "image": sim.extract("image"), "v": sim.extract("v"), "f": sim.extract("f"),
            "omega": sim.extract("omega"), "radius": sim.extract("radius"),
            "mass": sim.extract("mass")}


def read_vtp(path) -> dict:
    """Strict reader of the XML PolyData jkrdem writes: every DataArray is inline binary with
    a UInt64 byte count, and sizes must agree with the Piece's counts."""
    root = ET.parse(path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "PolyData"
    assert root.get("header_type") == "UInt64" and root.get("byte_order") == "LittleEndian"
    (piece,) = root.find("PolyData").findall("Piece")
    npts, nverts, nlines = (int(piece.get(k)) for k in ("NumberOfPoints", "NumberOfVerts",
                                                          "NumberOfLines"))

    def decode(da):
        assert da.get("format") == "binary"
        raw = base64.b64decode(da.text.strip(), validate=True)
        size = int(np.frombuffer(raw[:8], "<u8")[0])
        assert len(raw) == 8 + size
        a = np.frombuffer(raw[8:], _TYPES[da.get("type")])
        comps = int(da.get("NumberOfComponents", "1"))
        assert a.size % comps == 0
        return a.reshape(-1, comps) if comps > 1 else a

    out = {"npts": npts, "nverts": nverts, "nlines": nlines, "point": {}, "cell": {}}
    out["points"] = decode(piece.find("Points/DataArray")).reshape(-1, 3)
    assert out["points"].shape[0] == npts
    for tag, key, count in (("PointData", "point", npts), ("CellData", "cell", nverts + nlines)):
        node = piece.find(tag)
        for da in ([] if node is None else node.findall("DataArray")):
            a = decode(da)
            assert a.shape[0] == count, da.get("Name")
            out[key][da.get("Name")] = a
    for cells in ("Verts", "Lines"):
        node = piece.find(cells)
        if node is not None:
            arrays = {da.get("Name"): decode(da) for da in node.findall("DataArray")}
            out[cells] = (arrays["connectivity"], arrays["offsets"])
    return out


def read_pvd(path):
    root = ET.parse(path).getroot()
    assert root.get("type") == "Collection"
    return [(float(d.get("timestep")), d.get("file")) for d in root.find("Collection")]


def run_with_snapshots(sim, chunks=3, every=4):
    want = {}
    sim.run(0)
    want[0] = (sim.time, expected(sim))
    for _ in range(chunks):
        sim.state.permute(np.roll(np.arange(sim.state.n), 1))
        sim.run(every)
        want[sim.step] = (sim.time, expected(sim))
    return want


def check_arrays(point_data, points, want):
    np.testing.assert_array_equal(points, want["points"])
    assert set(point_data) == {"id", "type", "image", "v", "f", "omega", "radius", "mass"}
    for name, value in point_data.items():
        np.testing.assert_array_equal(np.asarray(value).reshape(want[name].shape), want[name],
                                      err_msg=name)


@pytest.mark.parametrize("suffix", [".vtu", ".vtk"])
def test_vtu_and_legacy_vtk_read_back_with_meshio(tmp_path, suffix):
    sim = sim_with_particles()
    sim.command(f"dump v all custom/vtk 4 {tmp_path}/post/p_*{suffix} " + " ".join(COLS))
    want = run_with_snapshots(sim)
    for step, (_, w) in want.items():
        mesh = meshio.read(tmp_path / f"post/p_{step}{suffix}")
        assert mesh.points.shape == (5, 3)
        assert sum(len(c.data) for c in mesh.cells) == 5 and mesh.cells[0].type == "vertex"
        check_arrays(mesh.point_data, mesh.points, w)
    if suffix == ".vtk":
        # ParaView's .pvd reader opens XML files only: a legacy series gets none, said once
        assert not (tmp_path / "post/p.pvd").exists()
        assert sum("no .pvd for legacy .vtk files" in m for m in sim.messages) == 1
        with pytest.raises(jkrdem.InputError, match="no .pvd for legacy .vtk files"):
            sim.command("dump_modify v pvd yes")
        return
    series = read_pvd(tmp_path / "post/p.pvd")
    assert series == [(t, f"p_{s}{suffix}") for s, (t, _) in sorted(want.items())]


def test_vtp_strict_parse_and_series(tmp_path):
    sim = sim_with_particles()
    sim.command(f"dump v all custom/vtk 4 {tmp_path}/out/part*.vtp " + " ".join(COLS))
    want = run_with_snapshots(sim)
    for step, (_, w) in want.items():
        d = read_vtp(tmp_path / f"out/part{step}.vtp")
        assert d["npts"] == d["nverts"] == 5 and d["nlines"] == 0
        conn, off = d["Verts"]
        assert conn.tolist() == list(range(5)) and off.tolist() == list(range(1, 6))
        check_arrays(d["point"], d["points"], w)
        assert d["point"]["id"].dtype == np.int64 and d["point"]["v"].shape == (5, 3)
    series = read_pvd(tmp_path / "out/part.pvd")
    assert [f for _, f in series] == [f"part{s}.vtp" for s in sorted(want)]
    assert [t for t, _ in series] == [want[s][0] for s in sorted(want)]


def test_vtp_with_vtk_reader(tmp_path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy
    sim = sim_with_particles()
    sim.command(f"dump v all custom/vtk 4 {tmp_path}/p*.vtp " + " ".join(COLS))
    want = run_with_snapshots(sim, chunks=1)
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(tmp_path / "p4.vtp"))
    reader.Update()
    poly = reader.GetOutput()
    assert poly.GetNumberOfPoints() == 5 and poly.GetNumberOfVerts() == 5
    pd = poly.GetPointData()
    got = {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k)) for k in range(pd.GetNumberOfArrays())}
    check_arrays(got, vtk_to_numpy(poly.GetPoints().GetData()), want[4][1])
    pvd = vtk.vtkPVDReader() if hasattr(vtk, "vtkPVDReader") else None
    if pvd is not None:
        pvd.SetFileName(str(tmp_path / "p.pvd"))
        pvd.UpdateInformation()
        assert pvd.GetNumberOfTimeSteps() == 2


def test_partial_vectors_stay_scalars_and_empty_group(tmp_path):
    sim = sim_with_particles(3)
    sim.define_group("none", np.zeros(0, dtype=np.int64))
    sim.command(f"dump a all custom/vtk 1 {tmp_path}/a_*.vtu id x y z vx vy fz diameter")
    sim.command(f"dump e none custom/vtk 1 {tmp_path}/e_*.vtp id x y z vx vy vz")
    sim.command(f"dump f none custom/vtk 1 {tmp_path}/f_*.vtu id x y z vx vy vz")
    sim.run(0)
    mesh = meshio.read(tmp_path / "a_0.vtu")
    assert set(mesh.point_data) == {"id", "vx", "vy", "fz", "diameter"}
    np.testing.assert_array_equal(mesh.point_data["vy"], sim.extract("v")[:, 1])
    np.testing.assert_array_equal(mesh.point_data["diameter"], 2 * sim.extract("radius"))
    d = read_vtp(tmp_path / "e_0.vtp")
    assert d["npts"] == 0 and d["point"]["v"].shape == (0, 3)
    # meshio cannot read an empty grid back (its reader indexes the first offset): check the XML
    piece = ET.parse(tmp_path / "f_0.vtu").getroot().find("UnstructuredGrid/Piece")
    assert piece.get("NumberOfPoints") == "0" and piece.get("NumberOfCells") == "0"


def test_series_name_and_errors(tmp_path):
    from jkrdem.io.vtk import series_path
    assert series_path("post/dump_*.vtu", "d") == Path("post/dump.pvd")
    assert series_path("post/cohesion_*.vtk", "d") == Path("post/cohesion.pvd")
    assert series_path("*.vtp", "d1") == Path("d1.pvd")
    sim = sim_with_particles(2)
    with pytest.raises(InputError, match=r"put a '\*' in the file name"):
        sim.command("dump v all custom/vtk 10 post/single.vtu id x y z")
    with pytest.raises(InputError, match="the suffix chooses the format") as e:
        sim.command("dump v all custom/vtk 10 post/d*.vti id x y z")
    assert e.value.allowed == [".vtu", ".vtp", ".vtk"]
    with pytest.raises(InputError, match="unknown dump custom/vtk column 'velocity'"):
        sim.command("dump v all custom/vtk 10 post/d*.vtu id velocity")
    sim.command(f"dump v all custom/vtk 10 {tmp_path}/d*.vtu id x y z")
    with pytest.raises(InputError, match="keyword for a custom/vtk dump 'format'"):
        sim.command("dump_modify v format float %g")
    sim.command("dump_modify v pvd no every 1")
    sim.run(1)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d0.vtu", "d1.vtu"]


def test_two_dumps_with_the_same_series_name_get_two_series(tmp_path):
    sim = sim_with_particles(2)
    sim.command(f"dump a all custom/vtk 1 {tmp_path}/d_*.vtu id x y z")
    sim.command(f"dump b all custom/vtk 1 {tmp_path}/d_*.vtp id x y z")
    sim.run(1)
    assert [f for _, f in read_pvd(tmp_path / "d.pvd")] == ["d_0.vtu", "d_1.vtu"]
    assert [f for _, f in read_pvd(tmp_path / "d_b.pvd")] == ["d_0.vtp", "d_1.vtp"]
    assert any("writes the series" in m for m in sim.messages)
