"""jkrdem.io.dump_read reads back what the text dumps write: columns, steps, box, every
snapshot, the UNITS/TIME items between snapshots, and a clear error for what is not a dump."""
import numpy as np
import pytest

from helpers import make_sim
from jkrdem.io.dump_read import DumpReadError, read_dump, read_dumps


def _bed(tmp_path, extra=""):
    sim = make_sim("model hertz tangential history")
    for k in range(4):
        sim.command(f"create_atoms 1 single {k * 3e-3} 0 0 units box")
    sim.command("set type 1 diameter 0.002 density 2500")
    sim.command(f"dump d all custom 5 {tmp_path}/d.txt id type radius x y z vx")
    if extra:
        sim.command(extra)
    sim.command("velocity all set 0.1 0 0")
    sim.command("run 10")
    return sim


def test_last_snapshot_columns_step_and_box(tmp_path):
    sim = _bed(tmp_path)
    snap = read_dump(tmp_path / "d.txt")
    assert snap.timestep == 10 and len(snap) == 4
    assert np.allclose(np.sort(snap["x"]), np.sort(sim.state.x[:4, 0]), rtol=0, atol=1e-12)
    assert sorted(snap["id"]) == [1, 2, 3, 4]
    assert np.allclose(snap["vx"], 0.1) and np.allclose(snap["radius"], 1e-3)
    assert snap.box.shape == (3, 2) and "z" in snap and "fx" not in snap


def test_every_snapshot_in_order_and_by_index(tmp_path):
    _bed(tmp_path)
    steps = [s.timestep for s in read_dumps(tmp_path / "d.txt")]
    assert steps == [0, 5, 10]
    assert read_dump(tmp_path / "d.txt", 0).timestep == 0
    with pytest.raises(DumpReadError, match="holds 3"):
        read_dump(tmp_path / "d.txt", 7)


def test_units_and_time_items_between_snapshots_are_not_rows(tmp_path):
    _bed(tmp_path, "dump_modify d units yes time yes")
    assert [len(s) for s in read_dumps(tmp_path / "d.txt")] == [4, 4, 4]


def test_not_a_dump_and_a_file_cut_short(tmp_path):
    (tmp_path / "x.txt").write_text("hello\n")
    with pytest.raises(DumpReadError, match="not a LAMMPS text dump"):
        read_dump(tmp_path / "x.txt")
    _bed(tmp_path)
    text = (tmp_path / "d.txt").read_text().splitlines()
    (tmp_path / "cut.txt").write_text("\n".join(text[:-2]) + "\n")
    with pytest.raises(DumpReadError, match="announces 4 rows and holds 2"):
        read_dump(tmp_path / "cut.txt")
