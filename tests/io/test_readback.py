"""Every kind of file jkrdem writes for a viewer, read back as the viewers read it: particle,
contact and mesh VTK files (and the .pvd series) with the real ``vtk`` package, as ParaView
does; the LAMMPS text dump and the .vtp particle files with ``ovito``, as OVITO does (issue 12).
Values are compared with the simulation's own arrays: the XML files hold float64 and exact
integers, so equality is exact; binary STL holds float32 (rel 1e-7)."""
from __future__ import annotations

import glob
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import jkrdem
from helpers import hertz_lines

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

MESH_STL = Path(__file__).parents[1] / "scripts_corpus" / "valid" / "meshes" / "cup.stl"
COLS = "id type x y z vx vy vz fx fy fz omegax omegay omegaz radius"
SCRIPT = f"""
units si
atom_style granular
region reg block -0.03 0.03 -0.03 0.03 -0.005 0.08 units box
create_box 1 reg
neighbor 0.001 bin
{hertz_lines(E=5e6, nu=0.45, e=0.3)}timestep 1e-5
fix nve all nve/sphere
fix g all gravity 9.81 vector 0 0 -1
fix cup all mesh/surface/stress file {MESH_STL} type 1 move -20 -20 0 scale 0.001
fix cupwall all wall/gran model hertz tangential history mesh n_meshes 1 meshes cup
region fill block -0.012 0.012 -0.012 0.012 0.003 0.02 units box
fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.002
fix pdd all particledistribution/discrete 15485867 1 pts 1.0
fix ins all insert/pack seed 32452843 distributiontemplate pdd insert_every once &
    overlapcheck yes all_in yes particles_in_region 40 region fill
compute c all pair/gran/local pos id force
run 3000
dump pu all custom/vtk 100 post/pu_*.vtu {COLS}
dump pp all custom/vtk 100 post/pp_*.vtp {COLS}
dump pl all custom/vtk 100 post/pl_*.vtk {COLS}
dump tx all custom 100 post/tx_*.txt {COLS}
dump cl all local/gran/vtk 100 post/cl_*.vtp c
dump mv all mesh/vtk 100 post/mv_*.vtk stress vel
dump mp all mesh/vtk 100 post/mp_*.vtp stress vel
dump mu all mesh/vtk 100 post/mu_*.vtu stress vel
dump sa all mesh/stl 100 post/sa_*.stl
dump sb all mesh/stl 100 post/sb_*.stl binary
run 100
"""
LAST = 3100


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    folder = tmp_path_factory.mktemp("readback")
    sim = jkrdem.Simulation(quiet=True)
    here = os.getcwd()
    os.chdir(folder)
    try:
        sim.commands_string(SCRIPT)
    finally:
        os.chdir(here)
    order = np.argsort(sim.extract("id"))
    particles = {name: sim.extract(name)[order] for name in ("id", "type", "x", "v", "f",
                                                             "omega", "radius")}
    mesh = sim.fixes["cup"].mesh
    return folder / "post", particles, mesh, sim


def _read(reader, path):
    reader.SetFileName(str(path))
    reader.Update()
    assert reader.GetErrorCode() == 0, path
    return reader.GetOutput()


def _arrays(data):
    return {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k))
            for k in range(data.GetNumberOfArrays())}


@pytest.mark.parametrize("suffix, reader", [
    (".vtu", vtk.vtkXMLUnstructuredGridReader), (".vtp", vtk.vtkXMLPolyDataReader),
    (".vtk", vtk.vtkUnstructuredGridReader)])
def test_particle_files_read_with_vtk(written, suffix, reader):
    post, want, _, _ = written
    name = {".vtu": "pu", ".vtp": "pp", ".vtk": "pl"}[suffix]
    out = _read(reader(), post / f"{name}_{LAST}{suffix}")
    assert out.GetNumberOfPoints() == len(want["id"]) == 40
    got = _arrays(out.GetPointData())
    order = np.argsort(got["id"])
    np.testing.assert_array_equal(got["id"][order], want["id"])
    np.testing.assert_array_equal(got["type"][order], want["type"])
    np.testing.assert_array_equal(vtk_to_numpy(out.GetPoints().GetData())[order], want["x"])
    for key, col in (("v", "v"), ("f", "f"), ("omega", "omega")):
        np.testing.assert_array_equal(got[key][order], want[col])
    np.testing.assert_array_equal(got["radius"][order], want["radius"])


def _pvd_entries(path):
    root = ET.parse(path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


@pytest.mark.parametrize("series", ["pu", "pp", "cl", "mp", "mu"])
def test_every_pvd_lists_xml_files_vtk_reads(written, series):
    post, _, _, sim = written
    entries = _pvd_entries(post / f"{series}.pvd")
    assert [t for t, _ in entries] == pytest.approx([3000 * 1e-5, 3100 * 1e-5])
    for _, name in entries:
        assert Path(name).suffix in (".vtu", ".vtp")
        reader = vtk.vtkXMLGenericDataObjectReader()
        out = _read(reader, post / name)
        assert out.GetNumberOfPoints() > 0


def test_no_pvd_for_legacy_files(written):
    post = written[0]
    assert not (post / "pl.pvd").exists() and not (post / "mv.pvd").exists()


def test_contact_file_reads_with_vtk(written):
    post, _, _, sim = written
    out = _read(vtk.vtkXMLPolyDataReader(), post / f"cl_{LAST}.vtp")
    table = sim.computes["c"].compute_local(sim)
    assert out.GetNumberOfLines() == len(table) > 0
    assert out.GetNumberOfPoints() == 2 * len(table)


@pytest.mark.parametrize("suffix, reader", [
    (".vtk", vtk.vtkUnstructuredGridReader), (".vtp", vtk.vtkXMLPolyDataReader),
    (".vtu", vtk.vtkXMLUnstructuredGridReader)])
def test_mesh_files_read_with_vtk(written, suffix, reader):
    post, _, mesh, _ = written
    name = {".vtk": "mv", ".vtp": "mp", ".vtu": "mu"}[suffix]
    out = _read(reader(), post / f"{name}_{LAST}{suffix}")
    assert out.GetNumberOfCells() == mesh.ntri
    cells = _arrays(out.GetCellData())
    np.testing.assert_array_equal(cells["pressure"], mesh.cell_data()["pressure"])
    assert np.ptp(cells["pressure"]) > 0      # the particles press on some triangles only
    points = vtk_to_numpy(out.GetPoints().GetData())
    np.testing.assert_array_equal(points.reshape(-1, 3, 3), mesh.vertices)


@pytest.mark.parametrize("name", ["sa", "sb"])
def test_stl_files_read_with_vtk(written, name):
    post, _, mesh, _ = written
    out = _read(vtk.vtkSTLReader(), post / f"{name}_{LAST}.stl")
    assert out.GetNumberOfCells() == mesh.ntri
    corners = vtk_to_numpy(out.GetPoints().GetData())
    # the STL reader merges shared corners: every corner of the mesh is one of its points
    conn = vtk_to_numpy(out.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    # vtkSTLReader keeps float32 points, ASCII files too: float32 rounding, rel 2**-23
    np.testing.assert_allclose(corners[conn], mesh.vertices, rtol=1.2e-7, atol=1e-12)


@pytest.mark.parametrize("pattern", ["tx_*.txt", "pp_*.vtp", "pp.pvd"])
def test_ovito_reads_the_text_dump_and_the_vtp_particles(written, pattern):
    ovito_io = pytest.importorskip("ovito.io")
    post, want, _, _ = written
    pipeline = ovito_io.import_file(str(post / pattern))
    assert pipeline.source.num_frames == 2
    data = pipeline.compute(1)
    ids = np.asarray(data.particles["Particle Identifier"])
    order = np.argsort(ids)
    np.testing.assert_array_equal(ids[order], want["id"])
    np.testing.assert_allclose(np.asarray(data.particles["Position"])[order], want["x"],
                               rtol=0, atol=1e-12 if pattern.endswith(".txt") else 0)
    # OVITO keeps radii in float32
    np.testing.assert_allclose(np.asarray(data.particles["Radius"])[order], want["radius"],
                               rtol=1.2e-7)
    assert sorted(glob.glob(str(post / "tx_*.txt")))
