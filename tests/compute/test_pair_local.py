"""Per-contact output: compute pair/gran/local, dump local (text) and dump local/gran/vtk."""
import base64
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from helpers import W, JKRTheory, e_star, make_sim, place_pair, set_gap

R = 1e-3


def read_local_dump(text):
    """ITEM: TIMESTEP / NUMBER OF ENTRIES / BOX BOUNDS / ENTRIES cols -> {step: (cols, rows)}."""
    lines = text.splitlines()
    out, i = {}, 0
    while i < len(lines):
        assert lines[i] == "ITEM: TIMESTEP" and lines[i + 2] == "ITEM: NUMBER OF ENTRIES"
        step, n = int(lines[i + 1]), int(lines[i + 3])
        assert lines[i + 4].startswith("ITEM: BOX BOUNDS")
        head = lines[i + 8].split()
        assert head[:2] == ["ITEM:", "ENTRIES"]
        rows = [lines[i + 9 + k].split() for k in range(n)]
        out[step] = (head[2:], rows)
        i += 9 + n
    return out


def vtp_cells(path):
    root = ET.parse(path).getroot()
    piece = root.find("PolyData/Piece")
    types = {"Float64": "<f8", "Int64": "<i8", "Int32": "<i4"}

    def decode(da):
        raw = base64.b64decode(da.text.strip())
        assert int(np.frombuffer(raw[:8], "<u8")[0]) == len(raw) - 8
        a = np.frombuffer(raw[8:], types[da.get("type")])
        k = int(da.get("NumberOfComponents", "1"))
        return a.reshape(-1, k) if k > 1 else a

    cells = {da.get("Name"): decode(da) for da in piece.find("CellData")}
    points = decode(piece.find("Points/DataArray"))
    lines = {da.get("Name"): decode(da) for da in piece.find("Lines")}
    return int(piece.get("NumberOfLines")), points, lines, cells


def pair_sim(tmp_path):
    sim = make_sim("model jkr/general tangential history", e=1.0)
    place_pair(sim, R, R, gap=-1e-5)          # well past the zero-force overlap: repulsive
    sim.command("compute cc all pair/gran/local pos id force force_normal force_tangential "
                "delta contactArea contactRadius neck")
    sim.command(f"dump loc all local 1 {tmp_path}/contacts.txt " +
                " ".join(f"c_cc[{k}]" for k in range(1, 23)) + " index")
    sim.command(f"dump vt all local/gran/vtk 1 {tmp_path}/post/chains_*.vtp cc")
    return sim


def test_normal_force_equals_particle_force_and_neck_flag(tmp_path):
    th = JKRTheory(W, e_star(), R / 2)
    sim = pair_sim(tmp_path)
    sim.run(1)                                 # overlapping: contact flag set; snapshots 0, 1
    f_pressed = sim.extract("f")[0].copy()
    x_pressed = sim.extract("x")
    set_gap(sim, R, R, 0.5 * th.delta_c)       # pulled apart into the neck
    sim.run(1)                                 # snapshot 2
    f_neck = sim.extract("f")[0].copy()
    snaps = read_local_dump((tmp_path / "contacts.txt").read_text())
    assert sorted(snaps) == [0, 1, 2]
    cols, rows = snaps[1]
    assert len(cols) == 23 and len(rows) == 1
    row = [float(w) for w in rows[0]]
    x1, x2 = np.array(row[0:3]), np.array(row[3:6])
    assert rows[0][6:9] == ["1", "2", "0"] and rows[0][22] == "1"   # ids, not periodic, index
    assert x1.tolist() == x_pressed[0].tolist() and x2.tolist() == x_pressed[1].tolist()
    force, fn, ft = np.array(row[9:12]), np.array(row[12:15]), np.array(row[15:18])
    np.testing.assert_allclose(fn, f_pressed, rtol=1e-12, atol=1e-12 * th.Fc)
    np.testing.assert_allclose(force, f_pressed, rtol=1e-12, atol=1e-12 * th.Fc)
    assert np.all(np.abs(ft) <= 1e-12 * th.Fc)
    assert fn[0] < 0                                        # repulsive: pushes 1 towards -x
    assert row[18] == pytest.approx(1e-5, rel=1e-9)         # delta
    a = row[20]
    assert row[19] == pytest.approx(np.pi * a * a, rel=1e-12) and a > 0
    assert rows[0][21] == "0"                                # not in the neck
    # in the neck: the row is still there, delta < 0, attractive, neck flag 1
    cols, rows = snaps[2]
    assert len(rows) == 1
    row = [float(w) for w in rows[0]]
    np.testing.assert_allclose(row[12:15], f_neck, rtol=1e-12, atol=1e-12 * th.Fc)
    assert row[12] > 0 and row[18] == pytest.approx(-0.5 * th.delta_c, rel=1e-9)
    assert rows[0][21] == "1"
    expected = float(th.force(th.a_hat_of_delta(-0.5 * th.delta_c)))     # negative: pull
    assert -row[12] == pytest.approx(expected, rel=1e-6)
    # the same contact in the VTK dump: one line per contact, cell data
    n, points, lines, cells = vtp_cells(tmp_path / "post/chains_2.vtp")
    assert n == 1 and points.shape == (2, 3)
    assert lines["connectivity"].tolist() == [0, 1] and lines["offsets"].tolist() == [2]
    assert points.tolist() == sim.extract("x").tolist()
    np.testing.assert_allclose(cells["force_normal"][0], f_neck, rtol=1e-12, atol=1e-12 * th.Fc)
    assert cells["neck"].tolist() == [1] and cells["id1"].tolist() == [1]
    assert cells["normal_force"][0] == pytest.approx(-np.linalg.norm(f_neck), rel=1e-12)
    assert cells["delta"][0] == pytest.approx(-0.5 * th.delta_c, rel=1e-9)
    n, _, _, cells = vtp_cells(tmp_path / "post/chains_1.vtp")
    assert cells["neck"].tolist() == [0] and cells["normal_force"][0] > 0
    assert cells["force_magnitude"][0] == pytest.approx(np.linalg.norm(f_pressed), rel=1e-12)
    assert (tmp_path / "post/chains.pvd").exists()


def test_orientation_lower_id_first_and_no_contact(tmp_path):
    sim = make_sim("model jkr/general tangential history", e=1.0)
    # particle 1 on +x of particle 2 this time, so the kernel may list the pair either way
    sim.add_particles([[0.0021, 0, 0], [0.0, 0, 0], [0.02, 0.02, 0.02]], radius=R, density=2500.0)
    sim.command("compute cc all pair/gran/local id force_normal")
    sim.state.permute(np.array([1, 2, 0]))
    sim.run(0)
    loc = sim.computes["cc"].compute_local(sim)
    assert loc.shape == (0, 6)                                  # 0.1 mm apart: no contact
    sim.state.x[sim.state.index_of([1])[0], 0] = 0.0019
    sim.run(0)
    loc = sim.computes["cc"].compute_local(sim)
    assert loc.shape == (1, 6) and loc[0, :3].tolist() == [1, 2, 0]
    np.testing.assert_allclose(loc[0, 3:], sim.extract("f")[0], rtol=1e-12)
    assert loc[0, 3] > 0                                        # pushes 1 to +x


def test_local_dump_errors(tmp_path):
    from jkrdem import InputError
    sim = make_sim("model jkr/general tangential history")
    place_pair(sim, R, R, gap=-1e-6)
    sim.command("compute k all ke")
    sim.command("compute cc all pair/gran/local pos")
    with pytest.raises(InputError, match="expected c_ID, c_ID\\[i\\] or index"):
        sim.command("dump d all local 1 f.txt x")
    sim.command(f"dump d all local 1 {tmp_path}/f.txt c_cc[7]")
    with pytest.raises(InputError, match="gives 6 local columns"):
        sim.run(0)
    sim.command("undump d")
    sim.command(f"dump d all local/gran/vtk 1 {tmp_path}/g*.vtp k")
    with pytest.raises(InputError, match="needs a compute pair/gran/local"):
        sim.run(0)
