"""LAMMPS text dumps read back by an independent little parser."""
from pathlib import Path

import numpy as np
import pytest

import jkrdem
from helpers import make_sim
from jkrdem import InputError
from jkrdem.io.dump_text import CustomDump
from jkrdem.io.outputs import Output


def parse_dump(text: str) -> list[dict]:
    """LAMMPS dump text → snapshots {step, n, box, flags, columns, rows (2-D float array)}.
    Strict: the items come in the documented order and the counts must match."""
    lines = text.splitlines()
    snaps, i = [], 0
    while i < len(lines):
        extra = {}
        while lines[i] in ("ITEM: UNITS", "ITEM: TIME"):
            extra[lines[i][6:]] = lines[i + 1]
            i += 2
        assert lines[i] == "ITEM: TIMESTEP", lines[i]
        step = int(lines[i + 1])
        kind = lines[i + 2]
        assert kind in ("ITEM: NUMBER OF ATOMS", "ITEM: NUMBER OF ENTRIES")
        n = int(lines[i + 3])
        head = lines[i + 4].split()
        assert head[:3] == ["ITEM:", "BOX", "BOUNDS"]
        box = np.array([[float(v) for v in lines[i + 5 + d].split()] for d in range(3)])
        item = lines[i + 8].split()
        assert item[:2] == ["ITEM:", "ATOMS" if "ATOMS" in kind else "ENTRIES"]
        cols = item[2:]
        rows = [lines[i + 9 + k].split() for k in range(n)]
        assert all(len(r) == len(cols) for r in rows)
        snaps.append({"step": step, "n": n, "flags": head[3:], "box": box, "columns": cols,
                      "raw": rows, "rows": np.array(rows, dtype=float).reshape(n, len(cols)),
                      **extra})
        i += 9 + n
    return snaps


def four_spheres(boundary=("p", "p", "f")):
    sim = make_sim("model hertz tangential history", gamma=None, boundary=boundary)
    rng = np.random.default_rng(3)
    x = [[-0.03, 0.0, 0.0], [-0.01, 0.01, 0.0], [0.01, -0.01, 0.01], [0.03, 0.0, -0.01]]
    sim.add_particles(x, radius=[1e-3, 1.5e-3, 2e-3, 1.2e-3], density=2500.0,
                      v=rng.normal(0, 0.2, (4, 3)), omega=rng.normal(0, 50, (4, 3)),
                      type=1)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", 9.81))
    sim.dt = 1e-5
    return sim


COLUMNS = ("id type type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz "
           "radius diameter mass density").split()


def expected_columns(sim):
    x, v, f, w, t = (sim.extract(k) for k in ("x", "v", "f", "omega", "torque"))
    r, m, rho = sim.extract("radius"), sim.extract("mass"), sim.extract("density")
    img = sim.extract("image")
    ty = sim.extract("type")
    return np.column_stack([sim.extract("id"), ty, ty, x, img, v, f, w, t, r, 2 * r, m, rho])


def test_custom_dump_per_snapshot_files_match_extract(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sim = four_spheres()
    sim.command("dump d all custom 5 post/dump_*.txt " + " ".join(COLUMNS))
    expected = {0: None}
    sim.run(0)
    expected[0] = expected_columns(sim)
    for _ in range(4):
        sim.state.permute(np.array([2, 0, 3, 1]))      # rows move: output stays in id order
        sim.run(5)
        expected[sim.step] = expected_columns(sim)
    files = sorted(Path("post").iterdir())
    assert [p.name for p in files] == sorted(f"dump_{s}.txt" for s in (0, 5, 10, 15, 20))
    for step, want in expected.items():
        (snap,) = parse_dump(Path(f"post/dump_{step}.txt").read_text())
        assert snap["step"] == step and snap["n"] == 4
        assert snap["columns"] == COLUMNS                    # duplicated 'type' kept
        assert snap["flags"] == ["pp", "pp", "ff"]
        assert np.array_equal(snap["box"], np.column_stack([sim.box.lo, sim.box.hi]))
        assert np.array_equal(snap["rows"], want), step      # %.17g: exact
        assert [r[0] for r in snap["raw"]] == ["1", "2", "3", "4"]   # integers as integers
    assert not np.array_equal(expected[0][:, 3:6], expected[20][:, 3:6])   # they did move


def test_single_file_holds_every_snapshot_of_every_run(tmp_path):
    sim = four_spheres(boundary=("m", "m", "m"))
    path = tmp_path / "all.dump"
    sim.add_output("d", CustomDump("d", "all", 4, path, ["id", "x", "y", "z", "vx"]))
    sim.run(10)              # snapshots 0, 4, 8
    first = parse_dump(path.read_text())
    assert [s["step"] for s in first] == [0, 4, 8]
    assert first[0]["flags"] == ["mm", "mm", "mm"]
    sim.run(6)               # 12, 16
    snaps = parse_dump(path.read_text())
    assert [s["step"] for s in snaps] == [0, 4, 8, 12, 16]
    assert np.array_equal(snaps[-1]["rows"][:, 1:4], sim.extract("x"))
    assert np.array_equal(snaps[-1]["rows"][:, 4], sim.extract("v")[:, 0])


def test_single_file_changes_only_between_runs(tmp_path):
    """During a run the file shows the snapshots of the finished runs, whole, never the run's
    own ones: an output registered after the dump reads the file at every step."""
    sim = four_spheres()
    path = tmp_path / "all.dump"
    sim.add_output("d", CustomDump("d", "all", 2, path, ["id", "x"]))

    class Watch(Output):
        every = 1
        seen = []

        def write(self, sim):
            self.seen.append(len(parse_dump(path.read_text())) if path.exists() else None)

    sim.add_output("w", Watch())
    sim.run(5)
    assert Watch.seen == [None] * 5
    sim.run(5)
    assert Watch.seen[5:] == [3] * 5                  # steps 0, 2, 4 from the first run
    assert [s["step"] for s in parse_dump(path.read_text())] == [0, 2, 4, 6, 8, 10]


def test_dump_modify_sort_first_every_pad_format_time_units(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sim = four_spheres()
    sim.run(3)                                        # the dump comes at step 3
    sim.command("dump d all custom 10 out/d_*.txt id x radius")
    sim.command("dump_modify d first yes pad 5 format float %.3e time yes units yes every 4")
    sim.run(5)                                        # first: 3; every 4: 4, 8
    names = sorted(p.name for p in Path("out").iterdir())
    assert names == ["d_00003.txt", "d_00004.txt", "d_00008.txt"]
    (snap,) = parse_dump(Path("out/d_00008.txt").read_text())
    assert snap["UNITS"] == "si" and float(snap["TIME"]) == pytest.approx(8 * sim.dt)
    assert snap["raw"][0][1] == "%.3e" % sim.extract("x")[0, 0]
    sim.command("dump_modify d format line '%d %.2f %g'")
    sim.run(4)
    (snap,) = parse_dump(Path("out/d_00012.txt").read_text())
    assert snap["raw"][1] == ["2", "%.2f" % sim.extract("x")[1, 0], "%g" % 1.5e-3]


def test_group_dump_and_unsorted(tmp_path):
    sim = four_spheres()
    sim.define_group("two", sim.state.index_of([2, 4]))
    sim.state.permute(np.array([3, 2, 1, 0]))
    d = CustomDump("d", "two", 1, tmp_path / "g_*.txt", ["id", "mass"])
    sim.add_output("d", d)
    sim.run(0)
    (snap,) = parse_dump((tmp_path / "g_0.txt").read_text())
    assert snap["rows"][:, 0].tolist() == [2, 4]
    d.modify("sort", "off")
    sim.run(1)
    (snap,) = parse_dump((tmp_path / "g_1.txt").read_text())
    rows = sim.group_rows("two")
    assert snap["rows"][:, 0].tolist() == sim.state.id[rows].tolist()     # memory order
    assert sorted(snap["rows"][:, 0].tolist()) == [2, 4]


def test_per_atom_compute_and_atom_variable_columns(tmp_path):
    sim = four_spheres()
    sim.command("compute pa all property/atom radius vz")
    sim.command("dump d all custom 1 " + str(tmp_path / "c_*.txt") + " id c_pa[1] c_pa[2]")
    sim.state.permute(np.array([1, 3, 0, 2]))
    sim.run(0)
    (snap,) = parse_dump((tmp_path / "c_0.txt").read_text())
    assert np.array_equal(snap["rows"][:, 1], sim.extract("radius"))
    assert np.array_equal(snap["rows"][:, 2], sim.extract("v")[:, 2])


def test_bad_dump_commands_are_clear_errors(tmp_path):
    sim = four_spheres()
    with pytest.raises(InputError, match="unknown dump custom column 'vel'") as e:
        sim.command("dump d all custom 1 f.txt id vel")
    assert "vx" in e.value.allowed
    with pytest.raises(InputError, match="unknown dump style 'cfg'"):
        sim.command("dump d all cfg 1 f.txt id")
    with pytest.raises(InputError, match="unknown group"):
        sim.command("dump d nobody custom 1 f.txt id")
    with pytest.raises(InputError, match="interval N must be >= 1"):
        sim.command("dump d all custom 0 f.txt id")
    sim.command("dump d all custom 1 " + str(tmp_path / "f.txt") + " id")
    with pytest.raises(InputError, match="in use already"):
        sim.command("dump d all custom 1 g.txt id")
    with pytest.raises(InputError, match="unknown dump_modify keyword for a custom dump 'thresh'"):
        sim.command("dump_modify d thresh x > 0")
    with pytest.raises(InputError, match="unknown dump_modify sort setting"):
        sim.command("dump_modify d sort x")
    with pytest.raises(InputError, match="unknown dump ID 'e'"):
        sim.command("dump_modify e every 2")
    with pytest.raises(InputError, match="bad dump float format"):
        sim.command("dump_modify d format float abc")
    sim.command("dump x all custom 1 " + str(tmp_path / "x.txt") + " id c_nothing")
    with pytest.raises(InputError, match="compute 'nothing', which is not defined"):
        sim.run(0)
    sim.command("undump x")
    sim.command("undump d")
    assert not sim.outputs or set(sim.outputs) <= {"thermo"}
    with pytest.raises(InputError, match="unknown dump ID"):
        sim.command("undump d")


def test_write_dump_writes_one_snapshot_now(tmp_path):
    sim = four_spheres()
    sim.run(2)
    sim.command(f"write_dump all custom {tmp_path}/now.txt id vx modify format float %.5g")
    (snap,) = parse_dump((tmp_path / "now.txt").read_text())
    assert snap["step"] == 2 and snap["raw"][3][1] == "%.5g" % sim.extract("v")[3, 0]
    assert "WRITE_DUMP" not in sim.outputs
