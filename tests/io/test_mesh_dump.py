"""Mesh dumps (mesh/stl, mesh/vtk) written from stand-in mesh fixes and read back: STL with
numpy-stl and read_stl, legacy .vtk and .vtu with meshio, .vtp with a strict XML parse; the
cell data, the interpolated point data, the .pvd series, the notes about missing data, and
the errors (no mesh, unknown words)."""
import base64
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import jkrdem
from helpers import make_sim
from jkrdem import InputError
from jkrdem.integrate.fixes import Fix
from jkrdem.io import mesh_dump
from jkrdem.io.stl import normals_and_areas, read_stl
from jkrdem.walls import shapes

meshio = pytest.importorskip("meshio")
stl_mesh = pytest.importorskip("stl.mesh")


class StandInMesh:
    """What a mesh dump reads from a TriangleMesh."""

    def __init__(self, vertices, cell_data=None):
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.normals, self.areas = normals_and_areas(self.vertices)
        self._cells = cell_data or {}

    def cell_data(self):
        return dict(self._cells)


class StandInFix(Fix):
    """A mesh fix that moves its mesh by ``step_dx`` along x after every step."""

    def __init__(self, id, mesh, step_dx=0.0):
        super().__init__(id)
        self.mesh = mesh
        self.step_dx = step_dx

    def end_of_step(self, sim):
        self.mesh.vertices = self.mesh.vertices + [self.step_dx, 0.0, 0.0]


def stressed(tri, seed=0):
    rng = np.random.default_rng(seed)
    n = len(tri)
    return {"force": rng.normal(size=(n, 3)), "pressure": rng.normal(size=n),
            "shear_stress": rng.uniform(size=n), "velocity": rng.normal(size=(n, 3))}


def sim_with_meshes(step_dx=0.0):
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.create_box((-0.1, -0.1, -0.1), (0.1, 0.1, 0.1), ntypes=1)
    box = shapes.box((-0.05, -0.05, 0.0), (0.05, 0.05, 0.08), 2, open_top=True)
    floor = shapes.rectangle((-0.1, -0.1, 0.0), (0.2, 0.0, 0.0), (0.0, 0.2, 0.0), 3, 2)
    sim.add_fix(StandInFix("cad", StandInMesh(box, stressed(box)), step_dx))
    sim.add_fix(StandInFix("floor", StandInMesh(floor)))
    return sim


def snapshot(sim, words, path):
    style = words[0]
    make = mesh_dump.stl_dump if style == "mesh/stl" else mesh_dump.vtk_dump
    dump = make(sim, "d", "all", 1, str(path), words[1:])
    dump.check(sim)
    dump.write(sim)
    return dump


# -- mesh/stl ------------------------------------------------------------------------------
def test_stl_dump_writes_all_meshes_in_one_file(tmp_path):
    sim = sim_with_meshes()
    snapshot(sim, ["mesh/stl"], tmp_path / "m_*.stl")
    want = np.concatenate([sim.fixes["cad"].mesh.vertices, sim.fixes["floor"].mesh.vertices])
    back, dropped = read_stl(tmp_path / "m_0.stl")
    assert dropped == 0 and np.array_equal(back, want)          # ASCII: exact
    other = stl_mesh.Mesh.from_file(str(tmp_path / "m_0.stl"))
    assert np.array_equal(other.vectors, want.astype(np.float32))
    assert (tmp_path / "m_0.stl").read_text().startswith("solid jkrdem_d\n")


def test_stl_dump_mesh_ids_binary_and_region(tmp_path):
    sim = sim_with_meshes()
    sim.command("region low block -1 1 -1 1 -1 0.03")
    snapshot(sim, ["mesh/stl", "binary", "all", "floor"], tmp_path / "f_*.stl")
    back, _ = read_stl(tmp_path / "f_0.stl")
    floor = sim.fixes["floor"].mesh.vertices
    assert np.array_equal(back, floor.astype(np.float32))
    snapshot(sim, ["mesh/stl", "region", "low", "cad"], tmp_path / "r_*.stl")
    back, _ = read_stl(tmp_path / "r_0.stl")
    cad = sim.fixes["cad"].mesh.vertices
    assert np.array_equal(back, cad[cad.mean(axis=1)[:, 2] <= 0.03])
    assert 0 < len(back) < len(cad)


def test_stl_dump_in_a_run_follows_the_moving_mesh(tmp_path):
    sim = make_sim("model hertz tangential history", gamma=None)
    sim.add_particles([[0.0, 0.0, 0.0]], radius=1e-3, density=2500.0)
    sim.add_fix(jkrdem.NVESphere("nve"))
    tri = shapes.disc(0.01, 0.04, 8)
    sim.add_fix(StandInFix("lid", StandInMesh(tri), step_dx=1e-3))
    sim.dt = 1e-6
    sim.command(f"dump s all mesh/stl 2 {tmp_path}/post/lid_*.stl")
    sim.command(f"dump v all mesh/vtk 2 {tmp_path}/post/lid_*.vtp vel")
    sim.run(5)
    for step in (0, 2, 4):
        back, _ = read_stl(tmp_path / f"post/lid_{step}.stl")
        np.testing.assert_allclose(back, tri + [step * 1e-3, 0, 0], rtol=0, atol=1e-15)
    assert not (tmp_path / "post/lid_5.stl").exists()
    series = ET.parse(tmp_path / "post/lid.pvd").getroot().find("Collection")
    assert [d.get("file") for d in series] == ["lid_0.vtp", "lid_2.vtp", "lid_4.vtp"]
    assert [float(d.get("timestep")) for d in series] == pytest.approx([0, 2e-6, 4e-6])


def test_write_dump_writes_one_file_without_a_star(tmp_path):
    sim = sim_with_meshes()
    sim.command(f"write_dump all mesh/stl {tmp_path}/now.stl floor")
    assert np.array_equal(read_stl(tmp_path / "now.stl")[0], sim.fixes["floor"].mesh.vertices)
    sim.command(f"write_dump all mesh/vtk {tmp_path}/now.vtk stress area")
    m = meshio.read(tmp_path / "now.vtk")
    assert len(m.cells[0].data) == 40 + 12 and {"pressure", "area"} <= set(m.cell_data)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["now.stl", "now.vtk"]   # no .pvd


# -- mesh/vtk ------------------------------------------------------------------------------
KEYWORDS = ["stress", "stresscomponents", "id", "vel", "area", "owner", "index", "wear"]


def expected_cells(sim):
    cad, floor = sim.fixes["cad"].mesh, sim.fixes["floor"].mesh
    c, nf = cad.cell_data(), len(floor.vertices)
    zeros, zeros3 = np.zeros(nf), np.zeros((nf, 3))
    return {
        "pressure": np.concatenate([c["pressure"], zeros]),
        "shearstress": np.concatenate([c["shear_stress"], zeros]),
        "stress": np.concatenate([c["force"] / cad.areas[:, None], zeros3]),
        "meshid": np.concatenate([np.arange(len(cad.vertices)), np.arange(nf)]),
        "v": np.concatenate([c["velocity"], zeros3]),
        "area": np.concatenate([cad.areas, floor.areas]),
        "owner": np.zeros(len(cad.vertices) + nf),
        "index": np.concatenate([np.arange(len(cad.vertices)), np.arange(nf)]),
    }


def check_cells(points, conn, cells, sim):
    tri = np.concatenate([sim.fixes["cad"].mesh.vertices, sim.fixes["floor"].mesh.vertices])
    np.testing.assert_array_equal(points[conn], tri)
    want = expected_cells(sim)
    assert set(cells) == set(want)                       # wear: not available, left out
    for name, value in want.items():
        np.testing.assert_allclose(np.asarray(cells[name]).reshape(value.shape), value,
                                   rtol=1e-15, atol=0, err_msg=name)


@pytest.mark.parametrize("suffix", [".vtk", ".vtu"])
def test_vtk_dump_cell_data_read_back_with_meshio(tmp_path, suffix):
    sim = sim_with_meshes()
    snapshot(sim, ["mesh/vtk"] + KEYWORDS, tmp_path / f"w_*{suffix}")
    m = meshio.read(tmp_path / f"w_0{suffix}")
    assert [c.type for c in m.cells] == ["triangle"]
    check_cells(m.points, m.cells[0].data, {k: v[0] for k, v in m.cell_data.items()}, sim)
    if suffix == ".vtk":
        head = (tmp_path / "w_0.vtk").read_text().splitlines()[:4]
        assert head[2:] == ["ASCII", "DATASET UNSTRUCTURED_GRID"]
    # a .pvd lists XML files only (ParaView's reader opens no legacy ones)
    assert (tmp_path / "w.pvd").exists() == (suffix != ".vtk")


def read_vtp(path):
    types = {"Float64": "<f8", "Int64": "<i8", "Int32": "<i4", "UInt8": "u1"}
    piece = ET.parse(path).getroot().find("PolyData/Piece")

    def decode(da):
        raw = base64.b64decode(da.text.strip(), validate=True)
        assert int(np.frombuffer(raw[:8], "<u8")[0]) == len(raw) - 8
        a = np.frombuffer(raw[8:], types[da.get("type")])
        k = int(da.get("NumberOfComponents", "1"))
        return a.reshape(-1, k) if k > 1 else a

    arrays = lambda tag: {da.get("Name"): decode(da) for da in piece.findall(f"{tag}/DataArray")}
    polys = arrays("Polys")
    n = int(piece.get("NumberOfPolys"))
    assert polys["offsets"].tolist() == list(range(3, 3 * n + 1, 3))
    return (arrays("Points")["Points"].reshape(-1, 3), polys["connectivity"].reshape(n, 3),
            arrays("CellData"), arrays("PointData"))


def test_vtp_dump_strict_parse_and_notes(tmp_path):
    sim = sim_with_meshes()
    dump = snapshot(sim, ["mesh/vtk"] + KEYWORDS, tmp_path / "w_*.vtp")
    points, conn, cells, _ = read_vtp(tmp_path / "w_0.vtp")
    check_cells(points, conn, cells, sim)
    sim.step = 10
    dump.write(sim)
    notes = [m for m in sim.messages if m.startswith("dump d mesh/vtk")]
    print("\n".join(notes))
    assert len(notes) == 5            # each said once, not again at step 10
    assert any("wear is not available at step 0 (jkrdem has no wear model)" in m for m in notes)
    assert any("stress (pressure) is not available for mesh floor; written as 0" in m
               for m in notes)


def test_vtk_output_interpolate_averages_over_the_triangles_at_a_point(tmp_path):
    sim = sim_with_meshes()
    snapshot(sim, ["mesh/vtk", "output", "interpolate", "stress", "area", "cad"],
             tmp_path / "i_*.vtk")
    m = meshio.read(tmp_path / "i_0.vtk")
    tri = sim.fixes["cad"].mesh.vertices
    assert len(m.points) == len(np.unique(tri.reshape(-1, 3), axis=0)) < 3 * len(tri)
    conn = m.cells[0].data
    np.testing.assert_array_equal(m.points[conn], tri)
    pressure = sim.fixes["cad"].mesh.cell_data()["pressure"]
    for p in range(len(m.points)):
        around = np.flatnonzero((conn == p).any(axis=1))
        assert np.ravel(m.point_data["pressure"])[p] == pytest.approx(pressure[around].mean(),
                                                                      rel=1e-14)
    assert not m.cell_data


def test_vtp_with_vtk_reader(tmp_path):
    vtk = pytest.importorskip("vtk")
    sim = sim_with_meshes()
    snapshot(sim, ["mesh/vtk", "stress"], tmp_path / "w_*.vtp")
    snapshot(sim, ["mesh/vtk", "stress"], tmp_path / "w_*.vtk")
    for reader, name in ((vtk.vtkXMLPolyDataReader(), "w_0.vtp"),
                         (vtk.vtkUnstructuredGridReader(), "w_0.vtk")):
        reader.SetFileName(str(tmp_path / name))
        reader.Update()
        out = reader.GetOutput()
        assert out.GetNumberOfCells() == 40 + 12
        assert out.GetCellData().GetArray("pressure") is not None


# -- errors --------------------------------------------------------------------------------
def test_no_mesh_is_an_error_naming_the_dump(tmp_path):
    sim = make_sim("model hertz tangential history", gamma=None)
    sim.add_particles([[0.0, 0.0, 0.0]], radius=1e-3, density=2500.0)
    sim.command(f"dump walls all mesh/stl 10 {tmp_path}/m_*.stl")
    with pytest.raises(InputError, match="dump walls mesh/stl: there is no mesh to write"):
        sim.run(1)
    sim.command("undump walls")
    sim.command(f"dump walls all mesh/vtk 10 {tmp_path}/m_*.vtk stress")
    with pytest.raises(InputError, match="dump walls mesh/vtk: there is no mesh"):
        sim.run(1)


def test_unknown_words_and_vanished_meshes(tmp_path):
    sim = sim_with_meshes()
    sim.add_fix(jkrdem.NVESphere("nve"))
    with pytest.raises(InputError, match="did you mean stress"):
        mesh_dump.vtk_dump(sim, "d", "all", 1, "m_*.vtk", ["stres"])
    with pytest.raises(InputError, match="fix nve is not a mesh"):
        mesh_dump.stl_dump(sim, "d", "all", 1, "m_*.stl", ["nve"])
    with pytest.raises(InputError, match="output mode"):
        mesh_dump.vtk_dump(sim, "d", "all", 1, "m_*.vtk", ["output", "sideways"])
    with pytest.raises(InputError, match="suffix"):
        mesh_dump.vtk_dump(sim, "d", "all", 1, "m_*.stl", ["stress"])
    dump = mesh_dump.stl_dump(sim, "d", "all", 1, str(tmp_path / "m_*.stl"), ["floor"])
    sim.unfix("floor")
    with pytest.raises(InputError, match="unknown mesh for dump d mesh/stl 'floor'"):
        dump.check(sim)
