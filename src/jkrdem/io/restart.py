"""Restart files (``write_restart`` / ``read_restart``) in HDF5.

A restart holds everything needed to continue bit for bit: every per-particle array in its
current row order (positions, velocities, spins, forces, torques, images and the per-atom fix
state such as primitive-wall contact history), the neighbour list with the per-contact history
(tangential springs, JKR contact flags, contact radii), box, units, material properties, pair
model, groups, time step and counters, and the fingerprint of what the stored forces were
computed with. As in LAMMPS, fixes are declared again by the script after ``read_restart``;
a fix declared with the same ID and parameters finds its state, and when everything matches,
the next run goes on from the stored forces instead of recomputing them, so
``run 2N`` equals ``run N; write_restart; read_restart; run N`` exactly (same thread count).
Fix state beyond parameters (``Fix.state_dict``: a moved mesh, random streams, insertion
counters) is stored per fix ID in the ``fixes`` group and handed back by ``Simulation.add_fix``
to the fix of the same ID and style when the script declares it again.

Nothing in a restart is trusted: the file carries a SHA-256 of all its bytes (``_verify``), its
content is read into plain values and every field is validated (``restart_check.py``) before
the simulation is built from it, and a file without checksum (older jkrdem) is parsed in a
child process. ``write_restart`` builds the file in memory and publishes it with one rename.
"""
from __future__ import annotations

import hashlib
import io
import json
import os
import re
import secrets
from pathlib import Path

import numpy as np

from ..core.coarse_graining import ADHESION_POWERS, CoarseGraining
from ..core.errors import InputError
from . import restart_check

FORMAT = "jkrdem-restart"
FORMAT_VERSION = 1
# The checksum sits in the HDF5 user block, the bytes before the HDF5 data that the library
# leaves to the application, and covers every byte after it: damage anywhere (HDF5 metadata
# included, where an attribute holding a digest of the datasets could not see it) and
# truncation are found before the HDF5 library parses anything. Files written before it
# existed start with the HDF5 signature and are read without one.
HEADER_SIZE = 512
_MAGIC = b"jkrdem-restart\n"
_HEADER = re.compile(rb"jkrdem-restart\nsha256 ([0-9a-f]{64})\nsize ([0-9]{1,20})\n\0*")
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
CHILD_SECONDS = 30.0     # plus 1 s per 10 MB: a damaged file can send the HDF5 library into a loop
# the sort schedule and the adapted cell sizes decide the order of the next list's entries, so
# a continued run sums its forces in the same order (bit-identical); files written before they
# existed read with the defaults
_NEIGHBOR_ARRAYS = ("start", "j", "image", "hist", "shifts", "x_ref", "_saved_ids",
                    "_cell_factor")
_NEIGHBOR_SCALARS = ("skin", "reach", "every", "delay", "check", "builds", "_steps_since_build",
                     "sort_every", "_steps_since_sort")


def write_restart(sim, path: str | Path) -> None:
    """Write the restart in memory, then publish it under ``path`` in one rename: a full disk
    or an unwritable folder leaves the previous file of that name as it was."""
    import h5py
    if sim.box is None:
        raise InputError("write_restart needs a box and particles", command="write_restart")
    path = Path(path)
    buffer = io.BytesIO()
    # HDF5 writes into memory only: an I/O error inside the library would surface at close,
    # from a destructor, after the file object is half torn down
    with h5py.File(buffer, "w", userblock_size=HEADER_SIZE) as h:
        _fill(sim, h)
    _publish(path, _sealed(buffer.getbuffer()))
    sim.log(f"restart written to {path} at step {sim.step}")


def seal_restart(path: str | Path) -> None:
    """Give a restart changed with h5py (or written before restarts had a checksum) a checksum
    of its content as it is now; the content is copied into a new file of the same name."""
    import h5py
    path = Path(path)
    buffer = io.BytesIO()
    try:
        with h5py.File(path, "r") as src, \
                h5py.File(buffer, "w", userblock_size=HEADER_SIZE) as dst:
            for key, value in src.attrs.items():
                dst.attrs[key] = value
            for key in src:
                src.copy(src[key], dst, name=key)
    except OSError as exc:
        raise InputError(f"cannot read restart file '{path}': {exc}", token=str(path)) from None
    _publish(path, _sealed(buffer.getbuffer()))


def _header_text(digest: str, size: int) -> bytes:
    return (_MAGIC + f"sha256 {digest}\nsize {size}\n".encode()).ljust(HEADER_SIZE, b"\0")


def _header(payload, size: int) -> bytes:
    return _header_text(hashlib.sha256(payload).hexdigest(), size)


def _sealed(image: memoryview) -> tuple:
    payload = image[HEADER_SIZE:]
    return _header(payload, len(image)), payload


def _publish(path: Path, chunks) -> None:
    tmp = None
    try:
        if path.parent and not path.parent.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = _new_temp(path)
        try:
            for chunk in chunks:
                view = memoryview(chunk)
                while view.nbytes:
                    view = view[os.write(fd, view[:1 << 26]):]
            os.fsync(fd)        # a late write error (NFS, quota) shows here, not after rename
        finally:
            os.close(fd)
        os.replace(tmp, path)
        tmp = None
    except (OSError, ValueError) as exc:
        why = exc.strerror if getattr(exc, "strerror", None) else str(exc)
        raise InputError(f"cannot write restart file '{path}': {why}; nothing was published "
                         f"(a previous '{path.name}' is left as it was)", token=str(path),
                         command="write_restart") from None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def _new_temp(path: Path) -> tuple[int, str]:
    """A new file beside ``path`` (named as io/atomic.py names its temporary files), created
    with the mode an ordinary open would give it."""
    while True:
        tmp = str(path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp"))
        try:
            return os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL
                           | getattr(os, "O_BINARY", 0), 0o666), tmp
        except FileExistsError:
            continue


def _fill(sim, h) -> None:
    from .. import __version__
    s = sim.state
    a = h.attrs
    a["format"], a["format_version"], a["jkrdem_version"] = FORMAT, FORMAT_VERSION, __version__
    a["step"], a["time"], a["dt"] = sim.step, sim.time, sim.dt
    a["units"], a["ntypes"] = sim.units.name, sim.ntypes
    a["soft_particles"] = sim.materials.soft_particles
    cg = sim.coarse_graining
    # ℓ twice: the layout of the files written when Simulation and Materials each held it
    a["coarse_graining"] = json.dumps([cg.factor, cg.factor, cg.adhesion_power,
                                       cg.model_check])
    a["pair_model"] = sim.pair.model.describe() if sim.pair is not None else ""
    a["groups"] = json.dumps(sim.groups)
    a["resume_fingerprint"] = sim.resume_fingerprint()
    box = h.create_group("box")
    for name in ("lo", "hi", "initial_lo", "initial_hi"):
        box[name] = getattr(sim.box, name)
    box.attrs["boundary"] = "".join(sim.box.boundary)
    parts = h.create_group("particles")
    parts.attrs["next_id"] = s._next_id
    parts.attrs["fields"] = json.dumps(s.field_names())
    for k, name in enumerate(s.field_names()):
        parts.create_dataset(f"f{k}", data=s.field(name))
    mat = h.create_group("materials")
    for name, values in sim.materials._values.items():
        mat[name] = values
    nl = h.create_group("neighbor")
    for name in _NEIGHBOR_ARRAYS:
        if hasattr(sim.neighbor, name):        # _saved_ids only from the first build on
            nl.create_dataset(name.lstrip("_"), data=getattr(sim.neighbor, name))
    for name in _NEIGHBOR_SCALARS:
        nl.attrs[name.lstrip("_")] = getattr(sim.neighbor, name)
    # whether the list's rows are still the particle rows (not after an insertion)
    nl.attrs["layout_current"] = sim.neighbor._layout_built == s.layout_version
    spec = sim.neighbor.collections
    nl.attrs["collections"] = json.dumps([sim.neighbor.style, spec.mode, list(spec.bounds),
                                          [list(t) for t in spec.type_sets]])
    fixes = h.create_group("fixes")
    for fix_id, fix in sim.fixes.items():
        _write_fix_state(fixes, fix_id, type(fix).__name__, fix.state_dict())


def read_restart(sim, path: str | Path) -> None:
    path = Path(path)
    if not path.exists():
        raise InputError(f"restart file '{path}' not found", token=str(path), command="read_restart")
    if sim.box is not None:
        raise InputError("read_restart creates the box: it must come before create_box and any "
                         "particles", command="read_restart")
    root = _load(path)
    _check_format(root, path)
    restored = restart_check.check(root, str(path))
    _apply(sim, restored)
    sim.log(f"restart read from {path}: {sim.state.n} particles at step {sim.step}")


def _error(path: Path, text: str) -> InputError:
    return InputError(f"{path}: {text}", token=str(path), command="read_restart")


def _load(path: Path) -> restart_check.Group:
    """Everything the file holds, as plain values. A file with a checksum is verified first
    and then read here; one without (written before checksums) is read in a child process,
    since the HDF5 library can crash on a damaged file and nothing tells one beforehand."""
    import h5py
    try:
        with open(path, "rb") as f:
            sealed = _verify(f, path)
            size = os.fstat(f.fileno()).st_size
        if not sealed:
            return _load_in_child(path, size)
        with h5py.File(path, "r") as h:
            return restart_check.read_tree(h, size)
    except restart_check.Unreadable as exc:
        member, text = exc.args
        raise _error(path, f"{member} cannot be read ({text}) (file corrupted?)") from None
    except OSError as exc:
        raise _error(path, f"cannot be read: {exc.strerror or exc}") from None


_CHILD = """import importlib.util, sys
spec = importlib.util.spec_from_file_location("jkrdem_restart_check", sys.argv[1])
module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(module)
module.child_read(sys.argv[2], int(sys.argv[3]))
"""


def _load_in_child(path: Path, size: int) -> restart_check.Group:
    import pickle
    import signal
    import subprocess
    import sys
    limit = CHILD_SECONDS + size / 10e6
    try:
        proc = subprocess.run([sys.executable, "-c", _CHILD, restart_check.__file__, str(path),
                               str(size)], capture_output=True, timeout=limit,
                              stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        raise _error(path, f"reading it did not end within {limit:.0f} s (file corrupted?)"
                     ) from None
    if proc.returncode < 0:
        try:
            name = signal.Signals(-proc.returncode).name
        except ValueError:
            name = f"signal {-proc.returncode}"
        raise _error(path, f"the HDF5 library crashed reading it ({name}): the file is "
                     "corrupted") from None
    try:
        kind, value = pickle.loads(proc.stdout)
    except Exception:
        text = " ".join(proc.stderr.decode(errors="replace").split())[-300:]
        raise _error(path, f"reading it failed ({text or f'status {proc.returncode}'})"
                     ) from None
    if kind == "not hdf5":
        raise InputError(f"'{path}' is not a jkrdem restart file (not HDF5)", token=str(path),
                         command="read_restart")
    if kind == "unreadable":
        raise restart_check.Unreadable(*value)
    return restart_check.Group.from_dict(value)


def _verify(f, path: Path) -> bool:
    """Whether the file has a checksum (then verified: InputError if it does not match)."""
    head = f.read(HEADER_SIZE + len(_HDF5_SIGNATURE))
    size = os.fstat(f.fileno()).st_size
    if head.startswith(_HDF5_SIGNATURE):
        return False              # written before restarts had a checksum
    hdf5_after, head = head[HEADER_SIZE:] == _HDF5_SIGNATURE, head[:HEADER_SIZE]
    if hdf5_after and not head.startswith(_MAGIC):
        raise _error(path, "corrupted: its checksum header is damaged")
    if not head or head[:len(_MAGIC)] != _MAGIC[:len(head)]:
        raise InputError(f"'{path}' is not a jkrdem restart file (not HDF5)", token=str(path),
                         command="read_restart")
    if len(head) < HEADER_SIZE:
        raise _error(path, f"truncated or corrupted: the file ends after {size} bytes, inside "
                     "its header")
    m = _HEADER.fullmatch(head)
    if m is None:
        raise _error(path, "corrupted: its checksum header is damaged")
    digest, written = m.group(1).decode(), int(m.group(2))
    if head != _header_text(digest, written):
        raise _error(path, "corrupted: its checksum header is damaged")
    if size != written:
        raise _error(path, f"truncated or corrupted: it holds {size} bytes, {written} were "
                     "written")
    sha = hashlib.sha256()
    f.seek(HEADER_SIZE)
    while chunk := f.read(1 << 20):
        sha.update(chunk)
    if sha.hexdigest() != digest:
        raise _error(path, "corrupted or truncated: its content does not match the checksum "
                     f"written with it (sha256 {digest[:12]}..., now {sha.hexdigest()[:12]}...)")
    return True


def _check_format(root: restart_check.Group, path: Path) -> None:
    a = root.attrs
    fmt, version = a.get("format"), a.get("format_version")
    if (not isinstance(fmt, str) or fmt != FORMAT or not restart_check._is_int(version)
            or int(version) != FORMAT_VERSION):
        raise InputError(
            f"'{path}' was written by an incompatible version (format {fmt!r} "
            f"version {version}, jkrdem {a.get('jkrdem_version')}); this "
            f"jkrdem reads {FORMAT} version {FORMAT_VERSION}", token=str(path),
            command="read_restart")


def _apply(sim, r) -> None:
    """Build the simulation from validated content (restart_check.check)."""
    from ..neighbor import NeighborList
    sim.set_units(r.units)
    sim.create_box(r.box_lo, r.box_hi, r.ntypes, boundary=r.boundary)
    sim.box.initial_lo[:] = r.box_initial_lo
    sim.box.initial_hi[:] = r.box_initial_hi
    m = sim.materials
    m.soft_particles = r.soft_particles
    if r.coarse_graining is not None:     # the skin stored below is scaled already
        m.coarse_graining = _coarse_graining(sim, *r.coarse_graining)
    m._values.update(r.materials)
    s = sim.state
    d = r.particles
    s.reserve(r.n)
    if r.n:
        s.add(d["x"], d["radius"], d["density"], type=d["type"], ids=d["id"])
    for name in r.fields:
        if not s.has_field(name):
            s.add_field(name, d[name].shape[1:], d[name].dtype)
        s.field(name)[...] = d[name]
    s._next_id = r.next_id
    sim.groups = r.groups
    if r.pair_model is not None:
        sim.set_pair_model(r.pair_model)
    nl = NeighborList(r.nl_scalars["skin"])
    for name, value in r.nl_arrays.items():
        setattr(nl, name, value)
    for name in _NEIGHBOR_SCALARS:
        if name.lstrip("_") in r.nl_scalars:
            setattr(nl, name, r.nl_scalars[name.lstrip("_")])
    if r.nl_collections is not None:
        nl.style, nl.collections = r.nl_style, r.nl_collections
    # a list of other rows than the particles' (made before an insertion) is rebuilt first,
    # its history carried over by the ids saved with it
    current = r.nl_layout_current and r.nl_rows == r.n
    nl._layout_built = s.layout_version if current else s.layout_version - 1
    sim.neighbor = nl
    sim.step, sim.time, sim.dt = r.step, r.time, r.dt
    sim.keep_fix_states(r.fixes)
    sim.resume_from(r.fingerprint if current else "")


def _coarse_graining(sim, radii: float, adhesion: float, power: int,
                     check: str) -> CoarseGraining:
    """The stored setting. Its two factors can differ in a file of an older version, which kept
    ℓ for the radii and skin on Simulation and for adhesion on Materials (``set_units`` reset
    only the second): the adhesion one wins, as the stored forces were computed with it."""
    if radii != adhesion:
        sim.warn(f"restart: coarse-graining factor {radii:g} for inserted radii differs from "
                 f"{adhesion:g} for adhesion; both are {adhesion:g} from now on")
    scaling = next(name for name, p in ADHESION_POWERS.items() if p == power)
    return CoarseGraining(adhesion, check, scaling)


def _write_fix_state(parent, fix_id: str, style: str, state: dict) -> None:
    """Arrays as datasets, everything else as one JSON attribute (exact for floats: JSON
    writes the shortest round-trip repr)."""
    g = parent.create_group(fix_id.replace("/", "|"))
    g.attrs["style"] = style
    plain = {}
    for key, value in state.items():
        if isinstance(value, np.ndarray):
            g.create_dataset(key, data=value)
        else:
            plain[key] = value
    g.attrs["plain"] = json.dumps(plain)
