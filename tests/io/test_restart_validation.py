"""A restart is read only when it is intact and makes sense: a checksum over every byte, then
every group, dataset and attribute checked (shapes, dtypes, index ranges, finite values) before
anything uses it; each problem is one InputError naming the file and the field. Writing a
restart never leaves a half-written file under its name. One test per kind of damage; the
seeded fuzzing is in test_restart_fuzz.py."""
from __future__ import annotations

import errno
import json
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

import jkrdem
from jkrdem.io import restart

CLI = ["--quiet", "--threads", "1", "--log", "none"]
SETUP = """
units si
atom_style granular
boundary p p f
region box block 0 0.008 0 0.008 0 0.02 units box
create_box 1 box
lattice sc 0.002 origin 0.5 0.5 0.5
region lat block 0 0.008 0 0.008 0 0.006 units box
create_atoms 1 region lat
set type 1 diameter 0.002 density 2500
displace_atoms all random 0.00003 0.00003 0.00003 4242 units box
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 0.05
pair_style gran model jkr/general tangential history
pair_coeff * *
neighbor 0.0002 bin
timestep 1e-5
"""
FIXES = """
fix floor all wall/gran model jkr/general tangential history primitive type 1 zplane 0.0
fix integrate all nve/sphere
fix g all gravity 9.81 vector 0 0 -1
"""
N = 48                    # particles of the bed (4 x 4 x 3)


def _script(sim, text):
    for line in text.strip().splitlines():
        sim.command(line)


def _bed() -> jkrdem.Simulation:
    sim = jkrdem.Simulation(quiet=True)
    sim.threads = 1
    _script(sim, SETUP + FIXES)
    sim.run(20)
    return sim


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """(checksummed restart, the same content without checksum as older jkrdem wrote it)."""
    tmp = tmp_path_factory.mktemp("restarts")
    sim = _bed()
    assert sim.state.n == N and sim.neighbor.n_pairs > 20
    sealed = tmp / "bed.h5"
    sim.command(f"write_restart {sealed}")
    plain = tmp / "plain.h5"
    with h5py.File(sealed, "r") as a, h5py.File(plain, "w") as b:
        for key, value in a.attrs.items():
            b.attrs[key] = value
        for key in a:
            a.copy(a[key], b, name=key)
    return sealed, plain


def _variant(files, tmp_path, edit, seal=False) -> Path:
    """A copy of the restart without checksum changed by ``edit(h5py.File)``; ``seal``: given a
    valid checksum afterwards, so that only the validation can refuse it."""
    path = tmp_path / "restart.h5"
    shutil.copy(files[1], path)
    with h5py.File(path, "r+") as h:
        edit(h)
    if seal:
        restart.seal_restart(path)
    return path


def _refused(path) -> str:
    with pytest.raises(jkrdem.InputError) as info:
        jkrdem.Simulation(quiet=True).command(f"read_restart {path}")
    text = str(info.value)
    assert text.startswith(f"read_restart: {path}: ") or text.startswith(
        f"read_restart: '{path}' "), text
    assert "\n" not in text
    return text


def _field(h, name) -> str:
    return f"particles/f{json.loads(h['particles'].attrs['fields']).index(name)}"


def _set(name, index, value):
    def edit(h):
        d = h[name]
        data = d[()]
        data[index] = value
        d[...] = data
    return edit


# -- the kinds of damage -------------------------------------------------------------------
def test_neighbour_index_beyond_the_particles(files, tmp_path):
    text = _refused(_variant(files, tmp_path, _set("neighbor/j", 3, 10 ** 9)))
    assert f"neighbor/j holds index 1000000000, allowed 0..{N - 1} (file corrupted?)" in text


def test_neighbour_offsets_out_of_order_or_range(files, tmp_path):
    def decreasing(h):
        start = h["neighbor/start"][()]
        start[10] = start[11] + 1
        h["neighbor/start"][...] = start
    assert "neighbor/start decreases at row 10" in _refused(_variant(files, tmp_path, decreasing))
    text = _refused(_variant(files, tmp_path, _set("neighbor/start", 0, 1)))
    assert "neighbor/start holds first offset 1, allowed 0..0" in text
    text = _refused(_variant(files, tmp_path, _set("neighbor/start", 20, 10 ** 9)))
    assert "neighbor/start holds offset 1000000000" in text

    def longer_j(h):
        j = h["neighbor/j"][()]
        del h["neighbor/j"]
        h["neighbor/j"] = np.append(j, j[:1])
    assert "but neighbor/j holds" in _refused(_variant(files, tmp_path, longer_j))


def test_nan_and_negative_radius(files, tmp_path):
    def radius(value):
        return lambda h: _set(_field(h, "radius"), 5, value)(h)
    for value, shown in ((np.nan, "nan"), (-1e-3, "-0.001"), (0.0, "0.0")):
        text = _refused(_variant(files, tmp_path, radius(value)))
        assert "(radius) of particle id " in text and f"is {shown}; it must be a finite " \
            "number > 0" in text, text


def test_type_beyond_ntypes_and_bad_ids(files, tmp_path):
    text = _refused(_variant(files, tmp_path, lambda h: _set(_field(h, "type"), 7, 2)(h)))
    assert "(type) holds type 2 (particle id " in text and "allowed 1..1" in text
    text = _refused(_variant(files, tmp_path, lambda h: _set(_field(h, "id"), 7, 0)(h)))
    assert "(id) holds id 0" in text

    def twice(h):
        ids = h[_field(h, "id")][()]
        ids[7] = ids[8]
        h[_field(h, "id")][...] = ids
    assert "twice" in _refused(_variant(files, tmp_path, twice))


def test_image_code_out_of_range(files, tmp_path):
    text = _refused(_variant(files, tmp_path, _set("neighbor/image", 0, 27)))
    assert "neighbor/image holds image code 27, allowed 0..26" in text


def test_positions_velocities_and_mass_must_make_sense(files, tmp_path):
    for name, value, expect in (("x", np.inf, "(x) of particle id"),
                                ("x", 1e300, "more than a box length outside the box"),
                                ("v", np.nan, "(v) of particle id"),
                                ("v", 1e30, "more than a box length in one time step"),
                                ("f", 1e300, "more than a box length in one time step"),
                                ("mass", 1.0, "but its radius and density give"),
                                ("density", 1e4, "but its radius and density give")):
        text = _refused(_variant(files, tmp_path,
                                 lambda h, n=name, v=value: _set(_field(h, n), 3, v)(h)))
        assert expect in text, (name, value, text)

    def same_place(h):
        x = h[_field(h, "x")][()]
        x[4] = x[9]
        h[_field(h, "x")][...] = x
    assert "at the same point" in _refused(_variant(files, tmp_path, same_place))


def test_wrong_shapes_and_dtypes(files, tmp_path):
    def replace(name_of, value_of):
        def edit(h):
            name = name_of(h)
            value = value_of(h[name][()])
            del h[name]
            h[name] = value
        return edit
    cases = [
        (lambda h: _field(h, "x"), lambda x: x[:-1], f"has {N - 1} rows for {N} particles"),
        (lambda h: _field(h, "v"), lambda v: v[:, :2], "expected (n, 3)"),
        (lambda h: "neighbor/hist", lambda a: a[:-1], "neighbor/hist has shape"),
        (lambda h: "neighbor/hist", lambda a: a[:, :2], "neighbor/hist has shape"),
        (lambda h: "box/lo", lambda a: a[:2], "box/lo has shape (2,), expected (3,)"),
        (lambda h: "neighbor/j", lambda a: a.astype(np.float64), "expected integers"),
        (lambda h: _field(h, "radius"), lambda a: np.full(a.shape, b"abc"), "expected "
         "floating-point numbers"),
        (lambda h: "materials/youngsModulus", lambda a: np.concatenate([a, a]),
         "for 1 atom type(s)"),
    ]
    for name_of, value_of, expect in cases:
        text = _refused(_variant(files, tmp_path, replace(name_of, value_of)))
        assert expect in text, (expect, text)


def test_missing_datasets_groups_and_attributes(files, tmp_path):
    for name, expect in (("neighbor/j", "neighbor/j is missing"),
                         ("box", "box is missing"),
                         ("particles/f8", "particles/f8 (radius) is missing")):
        def drop(h, n=name):
            del h[n]
        assert expect in _refused(_variant(files, tmp_path, drop))

    def no_skin(h):
        del h["neighbor"].attrs["skin"]
    assert "neighbor attribute 'skin' is missing" in _refused(_variant(files, tmp_path, no_skin))


def test_bad_json_and_bad_attributes(files, tmp_path):
    def cut_fields(h):
        h["particles"].attrs["fields"] = h["particles"].attrs["fields"][:20]
    text = _refused(_variant(files, tmp_path, cut_fields))
    assert "particles attribute 'fields' is not valid JSON" in text
    for key, value, expect in (("groups", '{"all": 3}', "attribute 'groups' is"),
                               ("coarse_graining", "[1, 1, 1]", "attribute 'coarse_graining'"),
                               ("units", "furlongs", "attribute 'units' is 'furlongs'"),
                               ("dt", -1e-5, "attribute 'dt' is -1e-05, it must be > 0"),
                               ("ntypes", 0, "attribute 'ntypes' is 0, allowed 1..")):
        def edit(h, k=key, v=value):
            h.attrs[k] = v
        assert expect in _refused(_variant(files, tmp_path, edit)), key

    def bad_every(h):
        h["neighbor"].attrs["every"] = 0
    assert "neighbor attribute 'every' is 0" in _refused(_variant(files, tmp_path, bad_every))

    def bad_fix(h):
        h["fixes/floor"].attrs["plain"] = "{"
    assert "fixes/floor attribute 'plain' is not valid JSON" in _refused(
        _variant(files, tmp_path, bad_fix))


def test_a_valid_checksum_does_not_replace_the_checks(files, tmp_path):
    path = _variant(files, tmp_path, _set("neighbor/j", 3, 10 ** 9), seal=True)
    assert path.read_bytes().startswith(b"jkrdem-restart\nsha256 ")
    assert "neighbor/j holds index 1000000000" in _refused(path)


def test_truncated_file(files, tmp_path):
    data = files[0].read_bytes()
    for size in (len(data) - 1, len(data) // 2, 600, 100):
        path = tmp_path / "cut.h5"
        path.write_bytes(data[:size])
        text = _refused(path)
        assert "truncated" in text and str(path) in text, text
    path.write_bytes(b"")
    assert "not a jkrdem restart file" in _refused(path)


def test_not_an_hdf5_file(tmp_path):
    path = tmp_path / "junk.h5"
    path.write_text("units si\nrun 10\n")
    assert "not a jkrdem restart file (not HDF5)" in _refused(path)
    path.write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(range(256)) * 4)      # the signature alone
    assert "not a jkrdem restart file (not HDF5)" in _refused(path)


def test_checksum_mismatch(files, tmp_path):
    data = bytearray(files[0].read_bytes())
    for where in (700, len(data) // 2, len(data) - 1):
        flipped = data.copy()
        flipped[where] ^= 0x10
        path = tmp_path / "flipped.h5"
        path.write_bytes(bytes(flipped))
        text = _refused(path)
        assert f"{path}: corrupted or truncated: its content does not match the checksum" \
            in text, text
    flipped = data.copy()
    flipped[30] ^= 0x01                       # inside the header itself
    path.write_bytes(bytes(flipped))
    assert "corrupted" in _refused(path)


def test_the_hdf5_library_crashing_or_hanging_on_a_file_is_an_error(files, monkeypatch):
    """A file without checksum is parsed in a child process: a crash of the HDF5 library there
    (seen on byte-flipped files) or a hang becomes an error line, not the end of jkrdem."""
    monkeypatch.setattr(restart, "_CHILD", "import os, signal\nos.kill(os.getpid(), "
                        "signal.SIGSEGV)\n")
    text = _refused(files[1])
    assert "the HDF5 library crashed reading it (SIGSEGV): the file is corrupted" in text
    monkeypatch.setattr(restart, "_CHILD", "import time\ntime.sleep(60)\n")
    monkeypatch.setattr(restart, "CHILD_SECONDS", 1.0)
    assert "reading it did not end within 1 s (file corrupted?)" in _refused(files[1])


# -- what still reads, and continues bit for bit -------------------------------------------
def _continue(path, steps=30):
    sim = jkrdem.Simulation(quiet=True)
    sim.threads = 1
    sim.command(f"read_restart {path}")
    _script(sim, FIXES)
    sim.run(steps)
    return {name: sim.state.by_id(name) for name in sim.state.field_names()}


def test_a_restart_without_checksum_still_reads_and_continues_the_same(files):
    assert files[1].read_bytes()[:8] == b"\x89HDF\r\n\x1a\n"
    sealed, plain = _continue(files[0]), _continue(files[1])
    for name, values in sealed.items():
        assert np.array_equal(plain[name], values), name


def test_a_list_older_than_the_particles_is_carried_over_by_ids(tmp_path):
    """write_restart after an insertion: the stored list has fewer rows than there are
    particles; it is rebuilt at the next run with its history, as the run that went on does."""
    a = _bed()
    a.command("create_atoms 1 single 0.004 0.004 0.015 units box")
    a.command(f"set atom {N + 1} diameter 0.002 density 2500")
    path = tmp_path / "after-insert.h5"
    a.command(f"write_restart {path}")
    a.run(30)
    b = _continue(path)
    for name in a.state.field_names():
        assert np.array_equal(a.state.by_id(name), b[name]), name


def test_a_restart_of_an_empty_box_reads(tmp_path):
    sim = jkrdem.Simulation(quiet=True)
    _script(sim, "units si\nregion box block 0 1 0 1 0 1 units box\ncreate_box 2 box")
    sim.command(f"write_restart {tmp_path / 'empty.h5'}")
    back = jkrdem.Simulation(quiet=True)
    back.command(f"read_restart {tmp_path / 'empty.h5'}")
    assert back.state.n == 0 and back.ntypes == 2


# -- writing ---------------------------------------------------------------------------------
def test_disk_full_while_writing_publishes_nothing(files, tmp_path, monkeypatch):
    target = tmp_path / "bed.h5"
    shutil.copy(files[0], target)
    before = target.read_bytes()
    real = os.write
    written = []

    def full(fd, data):
        if written:                              # the first chunk goes through, then ENOSPC
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        written.append(len(data))
        return real(fd, data[:1000])
    sim = _bed()
    monkeypatch.setattr(restart.os, "write", full)
    with pytest.raises(jkrdem.InputError) as info:
        sim.command(f"write_restart {target}")
    monkeypatch.undo()
    assert str(info.value) == (f"write_restart: cannot write restart file '{target}': No space "
                               "left on device; nothing was published (a previous 'bed.h5' is "
                               "left as it was)")
    assert target.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bed.h5"]      # no temporary left


def test_unwritable_paths(tmp_path):
    sim = _bed()
    (tmp_path / "file").write_text("x")
    (tmp_path / "folder.h5").mkdir()
    # through command(), the script front end's write check refuses them at the line (a file
    # where a folder must be, a folder where the file must be); restart.py itself says that
    # nothing was published
    for name, why in (("file/sub/r.h5", "Not a directory"), ("folder.h5", "not a regular file")):
        with pytest.raises(jkrdem.InputError, match=why):
            sim.command(f"write_restart {tmp_path / name}")
        with pytest.raises(jkrdem.InputError, match="nothing was published"):
            restart.write_restart(sim, tmp_path / name)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "folder.h5"]
    assert not any((tmp_path / "folder.h5").iterdir())


def test_file_size_limit_through_the_command_line(files, tmp_path):
    """A real write error (RLIMIT_FSIZE: EFBIG, as a full disk gives ENOSPC) in a jkrdem
    process: one error line, exit status 2, the old restart intact, no temporary file."""
    shutil.copy(files[0], tmp_path / "bed.h5")
    before = (tmp_path / "bed.h5").read_bytes()
    (tmp_path / "in.write").write_text(SETUP + "write_restart bed.h5\n")
    limit = 16 * 1024
    assert len(before) > 2 * limit

    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    out = subprocess.run([sys.executable, "-m", "jkrdem", "run", "in.write", *CLI],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300,
                         preexec_fn=small_files)
    assert out.returncode == 2, out.stderr
    assert out.stderr.splitlines() == [
        "in.write:21: write_restart: cannot write restart file 'bed.h5': File too large; "
        "nothing was published (a previous 'bed.h5' is left as it was)"], out.stderr
    assert (tmp_path / "bed.h5").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bed.h5", "in.write"]


# -- through the command line, where these used to crash -------------------------------------
@pytest.mark.parametrize("damage", ["j", "start", "radius"])
def test_crafted_restarts_end_in_one_error_line(files, tmp_path, damage):
    """The three restarts that crashed jkrdem with SIGSEGV/SIGFPE after "restart read"."""
    def edit(h):
        if damage == "j":
            _set("neighbor/j", 0, 10 ** 9)(h)
        elif damage == "start":
            _set("neighbor/start", 5, -7)(h)
        else:
            _set(_field(h, "radius"), 2, np.nan)(h)
    _variant(files, tmp_path, edit, seal=True)
    (tmp_path / "in.read").write_text("read_restart restart.h5\n" + FIXES + "run 10\n")
    out = subprocess.run([sys.executable, "-m", "jkrdem", "run", "in.read", *CLI],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert out.returncode == 2, out.stderr
    lines = out.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        "in.read:1: read_restart: restart.h5: "), out.stderr
    assert {"j": "neighbor/j holds index", "start": "neighbor/start holds",
            "radius": "(radius) of particle id"}[damage] in lines[0]
