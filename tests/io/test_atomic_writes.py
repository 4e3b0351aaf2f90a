"""Every output file appears under its final name only once it is complete (jkrdem.io.atomic)."""
import os
from pathlib import Path

import pytest

import jkrdem
from helpers import make_sim
from jkrdem.io import atomic
from jkrdem.io.atomic import AtomicAppender, atomic_open, atomic_write


def test_atomic_write_replaces_in_one_step_and_creates_directories(tmp_path, monkeypatch):
    target = tmp_path / "a" / "b" / "file.txt"
    seen = []
    real = os.replace

    def spy(src, dst):
        if not Path(dst).resolve().is_relative_to(tmp_path.resolve()):
            return real(src, dst)
        # at the moment of the rename the temp file is complete and the final name is absent
        seen.append((Path(src).read_text(), Path(dst).exists(), Path(src).parent))
        real(src, dst)

    monkeypatch.setattr(atomic.os, "replace", spy)
    atomic_write(target, "hello\n")
    assert target.read_text() == "hello\n"
    assert seen == [("hello\n", False, target.parent)]
    atomic_write(target, "second\n")
    assert seen[-1] == ("second\n", True, target.parent) and target.read_text() == "second\n"
    assert sorted(p.name for p in target.parent.iterdir()) == ["file.txt"]     # no temp left
    assert oct(target.stat().st_mode & 0o777) == oct(0o666 & ~atomic._umask())


def test_failed_write_keeps_the_old_file_and_leaves_no_temp(tmp_path):
    target = tmp_path / "f.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_open(target) as f:
            f.write("half")
            raise RuntimeError("boom")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]


def test_appender_publishes_whole_batches(tmp_path):
    target = tmp_path / "d.txt"
    target.write_text("from before\n")
    app = AtomicAppender(target)                 # keep_existing False: replaces the old file
    app.write(b"one\n")
    assert target.read_text() == "from before\n"          # not visible before publish
    app.publish()
    assert target.read_text() == "one\n"
    app.write(b"two\n")
    assert target.read_text() == "one\n"
    app.publish()
    assert target.read_text() == "one\ntwo\n"
    app.write(b"three\n")
    app.discard()
    assert target.read_text() == "one\ntwo\n"
    assert [p.name for p in tmp_path.iterdir()] == ["d.txt"]


def _sim():
    sim = make_sim("model hertz tangential history", gamma=None, boundary=("p", "p", "f"))
    sim.add_particles([[0.0, 0.0, 0.0], [0.01, 0.0, 0.0]], radius=1e-3, density=2500.0,
                      v=[[0.1, 0, 0], [0, 0.1, 0]])
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-6
    return sim


def test_every_output_file_goes_through_os_replace(tmp_path, monkeypatch):
    """Each dump file, and the .pvd, is renamed from a temp file in its own directory, and at
    that moment the final name does not show the new content yet."""
    monkeypatch.chdir(tmp_path)
    renames = []
    real = os.replace

    def spy(src, dst):
        src, dst = Path(src), Path(dst)
        if not dst.resolve().is_relative_to(tmp_path.resolve()):
            return real(src, dst)              # numba's kernel cache, say
        assert src.parent.resolve() == dst.parent.resolve()
        assert src.name.startswith("." + dst.name + ".")
        assert src.stat().st_size > 0
        renames.append((dst.as_posix(), dst.exists()))
        real(src, dst)

    monkeypatch.setattr(atomic.os, "replace", spy)
    sim = _sim()
    sim.command("compute c all pair/gran/local pos id force")
    for line in ("dump t all custom 5 post/t_*.txt id x y z",
                 "dump s all custom 5 post/single.txt id x y z",
                 "dump p all custom/vtk 5 post/p_*.vtp id type x y z vx vy vz radius",
                 "dump u all custom/vtk 5 post/u_*.vtu id x y z",
                 "dump k all custom/vtk 5 post/k_*.vtk id x y z",
                 "dump c all local/gran/vtk 5 post/c_*.vtp c"):
        sim.command(line)
    sim.run(10)
    names = [n for n, _ in renames]
    for step in (0, 5, 10):
        for pattern in ("post/t_{}.txt", "post/p_{}.vtp", "post/u_{}.vtu", "post/k_{}.vtk",
                        "post/c_{}.vtp"):
            assert names.count(pattern.format(step)) == 1, pattern.format(step)
    for pvd in ("post/p.pvd", "post/u.pvd", "post/c.pvd"):
        assert names.count(pvd) == 3            # rewritten after each snapshot
    assert "post/k.pvd" not in names            # legacy .vtk: no .pvd (XML files only)
    assert names.count("post/single.txt") == 1  # published once, at the end of the run
    assert not [p for p in Path("post").iterdir() if p.name.startswith(".")]   # no temp left
    # nothing of that (nor its directory) was written outside os.replace
    written = {p.as_posix() for p in Path("post").iterdir()}
    assert written == set(names)


def test_check_mode_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sim = _sim()
    sim.check_mode = True
    sim.command("dump t all custom 1 post/t_*.txt id x y z")
    sim.command("dump v all custom/vtk 1 post/v_*.vtu id x y z")
    sim.command("write_dump all custom post/once.txt id x")
    sim.run(3)
    assert not Path("post").exists()
