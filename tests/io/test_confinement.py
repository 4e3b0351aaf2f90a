"""Where a script run by ``jkrdem run`` may write (io/confine.py): each write path is refused
outside the working folder and the script's folder, allowed with ``--allow-write``, never
follows a symlink out, never replaces a folder or a FIFO, never overwrites the running script
or a file it includes; the Python API is not confined."""
from __future__ import annotations

import os
import re

import numpy as np
import pytest

import jkrdem
from jkrdem import cli
from jkrdem.io.confine import WritePolicy
from jkrdem.io.stl import write_stl
from jkrdem.script import ScriptRunner

BASE = """\
units si
atom_style granular
boundary f f f
read_data two.data
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-7
fix integr all nve/sphere
fix m all mesh/surface file tri.stl type 1
compute c all pair/gran/local pos id force
"""
BASE_LINES = BASE.count("\n")
DATA = """two spheres

2 atoms
1 atom types

-0.01 0.01 xlo xhi
-0.01 0.01 ylo yhi
-0.01 0.01 zlo zhi

Atoms # sphere

1 1 0.002 2500 -0.001005 0 0
2 1 0.002 2500 0.001005 0 0
"""

# write path: (script lines, the name given in the script, the file it writes)
WRITERS = {
    "dump custom": ("dump d all custom 1 {f} id x y z\nrun 1", "d.txt", "d.txt"),
    "dump custom *": ("dump d all custom 1 {f} id x y z\nrun 1", "d_*.txt", "d_0.txt"),
    "dump local": ("dump d all local 1 {f} c_c[1]\nrun 1", "loc.txt", "loc.txt"),
    "dump custom/vtk": ("dump d all custom/vtk 1 {f} id x y z\nrun 1", "v_*.vtu", "v_0.vtu"),
    "dump local/gran/vtk": ("dump d all local/gran/vtk 1 {f} c\nrun 1", "c_*.vtp", "c_0.vtp"),
    "dump mesh/stl": ("dump d all mesh/stl 1 {f} m\nrun 1", "s_*.stl", "s_0.stl"),
    "dump mesh/vtk": ("dump d all mesh/vtk 1 {f} m\nrun 1", "m_*.vtk", "m_0.vtk"),
    "write_dump": ("write_dump all custom {f} id x", "w.txt", "w.txt"),
    "log": ("log {f}", "l.txt", "l.txt"),
    "print file": ('print "x" file {f}', "p.txt", "p.txt"),
    "print append": ('print "x" append {f}', "p.txt", "p.txt"),
    "write_restart": ("write_restart {f}", "r.restart", "r.restart"),
    "fix print file": ('fix p all print 1 "x" file {f}\nrun 1', "fp.txt", "fp.txt"),
    "fix print append": ('fix p all print 1 "x" append {f}\nrun 1', "fa.txt", "fa.txt"),
    # the variable comes after the fix line, which names the file
    "fix ave/time file": ("fix a all ave/time 1 1 1 v_k file {f}\nvariable k equal step\nrun 1",
                          "at.txt", "at.txt"),
}
NAMES = sorted(WRITERS)


def write_stl_here(folder):
    """The one-triangle mesh BASE reads."""
    write_stl(folder / "tri.stl", np.array([[[-0.005, -0.005, -0.008], [0.005, -0.005, -0.008],
                                             [0.0, 0.005, -0.008]]]))


@pytest.fixture
def place(tmp_path, monkeypatch):
    """``work/`` (the working and script folder, with the mesh) and ``outside/``."""
    work, outside = tmp_path / "work", tmp_path / "outside"
    work.mkdir()
    outside.mkdir()
    write_stl_here(work)
    (work / "two.data").write_text(DATA)
    monkeypatch.chdir(work)
    return work, outside


def script(writer: str, target: str) -> str:
    return BASE + WRITERS[writer][0].format(f=target) + "\n"


def run_cli(capsys, name="in.x", *options):
    status = cli.main(["run", name, "--quiet", "--log", "none", *options])
    return status, capsys.readouterr().err.strip().splitlines()


def assert_refused(status, err, target, *words):
    assert status == 2 and len(err) == 1, err
    line = err[0]
    assert re.match(r"^[^:]+:\d+: ", line), line            # file:line of the command
    assert f"'{target}'" in line
    for word in words:
        assert word in line, line


@pytest.mark.parametrize("writer", NAMES)
def test_refused_outside_and_allowed_with_allow_write(writer, place, capsys):
    work, outside = place
    target = str(outside / WRITERS[writer][1])
    (work / "in.x").write_text(script(writer, target))
    status, err = run_cli(capsys)
    assert_refused(status, err, target, "--allow-write DIR", "outside the folders")
    assert f"in.x:{BASE_LINES + 1}:" in err[0]          # the line that names the file
    assert list(outside.iterdir()) == []
    status, err = run_cli(capsys, "in.x", "--allow-write", str(outside))
    assert status == 0, err
    assert (outside / WRITERS[writer][2]).is_file()


@pytest.mark.parametrize("writer", NAMES)
def test_symlink_out_of_an_allowed_folder_is_refused(writer, place, capsys):
    work, outside = place
    (work / "link").symlink_to(outside, target_is_directory=True)
    target = "link/" + WRITERS[writer][1]
    (work / "in.x").write_text(script(writer, target))
    status, err = run_cli(capsys)
    assert_refused(status, err, target, "through a symlink", "--allow-write DIR")
    assert list(outside.iterdir()) == []


@pytest.mark.parametrize("kind", ["folder", "fifo"])
@pytest.mark.parametrize("writer", NAMES)
def test_what_is_not_a_regular_file_is_never_replaced(writer, kind, place, capsys):
    work, _ = place
    produced = work / WRITERS[writer][2]
    if kind == "folder":
        produced.mkdir()
    else:
        os.mkfifo(produced)
    (work / "in.x").write_text(script(writer, WRITERS[writer][1]))
    status, err = run_cli(capsys)
    assert_refused(status, err, WRITERS[writer][2], "not a regular file")
    assert produced.is_dir() if kind == "folder" else produced.is_fifo()


@pytest.mark.parametrize("writer", NAMES)
def test_the_running_script_and_an_included_file_are_never_overwritten(writer, place, capsys):
    work, _ = place
    produced = WRITERS[writer][2]
    text = script(writer, WRITERS[writer][1])
    (work / produced).write_text(text)                 # the script is the file it would write
    status, err = run_cli(capsys, produced)
    assert status == 2 and len(err) == 1 and "is the running script" in err[0], err
    assert (work / produced).read_text() == text
    included = WRITERS[writer][0].format(f=WRITERS[writer][1]) + "\n"
    (work / produced).write_text(included)
    (work / "in.x").write_text(BASE + f"include {produced}\n")
    status, err = run_cli(capsys)
    assert status == 2 and len(err) == 1 and "a file the script reads" in err[0], err
    assert (work / produced).read_text() == included


@pytest.mark.parametrize("writer", NAMES)
def test_the_python_api_is_not_confined(writer, place):
    work, outside = place
    sim = jkrdem.Simulation(quiet=True)
    try:
        ScriptRunner(sim).run_text(script(writer, str(outside / WRITERS[writer][1])))
    finally:
        cli._close(sim)
    assert (outside / WRITERS[writer][2]).is_file()


def test_a_policy_the_api_sets_confines_it(place):
    work, outside = place
    sim = jkrdem.Simulation(quiet=True)
    sim.write_policy = WritePolicy([work])
    with pytest.raises(jkrdem.InputError, match="outside the folders"):
        ScriptRunner(sim).run_text(script("dump custom", str(outside / "d.txt")))
    assert list(outside.iterdir()) == []


def test_policy_paths(tmp_path):
    policy = WritePolicy([tmp_path / "a"], protected_files=[tmp_path / "a" / "in.x"])
    (tmp_path / "a").mkdir()
    assert policy.check(tmp_path / "a" / "new" / "deeper.txt").name == "deeper.txt"
    for bad, why in ((tmp_path / "a" / ".." / "b.txt", "outside"),
                     (tmp_path / "ab" / "x", "outside"),         # a prefix is not a parent
                     (tmp_path / "a" / "in.x", "never overwritten"),
                     (str(tmp_path / "a" / "x\0y"), "NUL")):
        with pytest.raises(jkrdem.InputError, match=why):
            policy.check(bad)
    assert WritePolicy().check("/anywhere/at/all.txt").name == "all.txt"


def test_allow_write_needs_an_existing_folder(tmp_path, capsys):
    assert cli.main(["run", "in.x", "--allow-write", str(tmp_path / "nope")]) == 2
    assert "--allow-write" in capsys.readouterr().err
    opts = cli.parse_args(["run", "in.x", "--allow-write", str(tmp_path),
                           f"--allow-write={tmp_path}"])
    assert opts.allow_write == [str(tmp_path)] * 2
