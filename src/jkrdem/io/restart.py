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
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from ..core.errors import InputError

FORMAT = "jkrdem-restart"
FORMAT_VERSION = 1
# the sort schedule and the adapted cell sizes decide the order of the next list's entries, so
# a continued run sums its forces in the same order (bit-identical); files written before they
# existed read with the defaults
_NEIGHBOR_ARRAYS = ("start", "j", "image", "hist", "shifts", "x_ref", "_saved_ids",
                    "_cell_factor")
_NEIGHBOR_SCALARS = ("skin", "reach", "every", "delay", "check", "builds", "_steps_since_build",
                     "sort_every", "_steps_since_sort")


def write_restart(sim, path: str | Path) -> None:
    import h5py
    from .. import __version__
    if sim.box is None:
        raise InputError("write_restart needs a box and particles", command="write_restart")
    path = Path(path)
    if path.parent and not path.parent.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    resume = sim._resume[0] if sim._resume is not None else ""
    with h5py.File(tmp, "w") as h:
        a = h.attrs
        a["format"], a["format_version"], a["jkrdem_version"] = FORMAT, FORMAT_VERSION, __version__
        a["step"], a["time"], a["dt"] = sim.step, sim.time, sim.dt
        a["units"], a["ntypes"] = sim.units.name, sim.ntypes
        a["soft_particles"] = sim.materials.soft_particles
        m = sim.materials
        a["coarse_graining"] = json.dumps([sim.coarse_graining, m.coarse_graining,
                                           m.adhesion_cg_power, m.cg_model_check])
        a["pair_model"] = sim.pair.model.describe() if sim.pair is not None else ""
        a["groups"] = json.dumps(sim.groups)
        a["resume_fingerprint"] = resume
        box = h.create_group("box")
        for name in ("lo", "hi", "initial_lo", "initial_hi"):
            box[name] = getattr(sim.box, name)
        box.attrs["boundary"] = "".join(sim.box.boundary)
        parts = h.create_group("particles")
        parts.attrs["next_id"] = sim.state._next_id
        parts.attrs["fields"] = json.dumps(sim.state.field_names())
        for k, name in enumerate(sim.state.field_names()):
            parts.create_dataset(f"f{k}", data=sim.state.field(name))
        mat = h.create_group("materials")
        for name, values in sim.materials._values.items():
            mat[name] = values
        nl = h.create_group("neighbor")
        for name in _NEIGHBOR_ARRAYS:
            nl.create_dataset(name.lstrip("_"), data=getattr(sim.neighbor, name, np.zeros(0)))
        for name in _NEIGHBOR_SCALARS:
            nl.attrs[name.lstrip("_")] = getattr(sim.neighbor, name)
        spec = sim.neighbor.collections
        nl.attrs["collections"] = json.dumps([sim.neighbor.style, spec.mode, list(spec.bounds),
                                              [list(t) for t in spec.type_sets]])
        fixes = h.create_group("fixes")
        for fix_id, fix in sim.fixes.items():
            _write_fix_state(fixes, fix_id, type(fix).__name__, fix.state_dict())
    os.replace(tmp, path)
    sim.log(f"restart written to {path} at step {sim.step}")


def read_restart(sim, path: str | Path) -> None:
    import h5py
    from ..core.materials import PROPERTIES
    from ..neighbor import NeighborList
    path = Path(path)
    if not path.exists():
        raise InputError(f"restart file '{path}' not found", token=str(path), command="read_restart")
    if sim.box is not None:
        raise InputError("read_restart creates the box: it must come before create_box and any "
                         "particles", command="read_restart")
    try:
        h = h5py.File(path, "r")
    except OSError:
        raise InputError(f"'{path}' is not a jkrdem restart file (not HDF5)", token=str(path),
                         command="read_restart") from None
    with h:
        a = h.attrs
        if a.get("format") != FORMAT or int(a.get("format_version", -1)) != FORMAT_VERSION:
            raise InputError(
                f"'{path}' was written by an incompatible version (format {a.get('format')!r} "
                f"version {a.get('format_version')}, jkrdem {a.get('jkrdem_version')}); this "
                f"jkrdem reads {FORMAT} version {FORMAT_VERSION}", token=str(path),
                command="read_restart")
        sim.set_units(str(a["units"]))
        box = h["box"]
        sim.create_box(box["lo"][()], box["hi"][()], int(a["ntypes"]),
                       boundary=tuple(str(box.attrs["boundary"])))
        sim.box.initial_lo[:] = box["initial_lo"][()]
        sim.box.initial_hi[:] = box["initial_hi"][()]
        sim.materials.soft_particles = bool(a["soft_particles"])
        if "coarse_graining" in a:     # the skin stored below is scaled already
            m = sim.materials
            (sim.coarse_graining, m.coarse_graining, m.adhesion_cg_power,
             m.cg_model_check) = json.loads(a["coarse_graining"])
        for name in h["materials"]:
            values = h["materials"][name][()]
            sim.materials._values[name] = values      # validated when written
            if PROPERTIES.get(name) is None:
                raise InputError(f"restart file has unknown property '{name}'", token=name)
        _read_particles(sim, h["particles"])
        sim.groups = json.loads(a["groups"])
        if a["pair_model"]:
            sim.set_pair_model(str(a["pair_model"]))
        nl = NeighborList(float(h["neighbor"].attrs["skin"]))
        for name in _NEIGHBOR_ARRAYS:
            if name.lstrip("_") in h["neighbor"]:
                setattr(nl, name, h["neighbor"][name.lstrip("_")][()])
        for name in _NEIGHBOR_SCALARS:
            if name.lstrip("_") in h["neighbor"].attrs:
                value = h["neighbor"].attrs[name.lstrip("_")]
                setattr(nl, name, value.item() if hasattr(value, "item") else value)
        if "collections" in h["neighbor"].attrs:
            from ..neighbor.collections import CollectionSpec
            style, mode, bounds, sets = json.loads(h["neighbor"].attrs["collections"])
            nl.style = style
            nl.collections = CollectionSpec(mode, tuple(bounds), tuple(map(tuple, sets)))
        nl._layout_built = sim.state.layout_version
        sim.neighbor = nl
        sim.step, sim.time, sim.dt = int(a["step"]), float(a["time"]), float(a["dt"])
        saved = h["fixes"].items() if "fixes" in h else ()
        sim._restart_fix_state = {k.replace("|", "/"): _read_fix_state(g) for k, g in saved}
        fingerprint = str(a["resume_fingerprint"])
        sim._resume = (fingerprint, sim._particle_snapshot()) if fingerprint else None
    sim.log(f"restart read from {path}: {sim.state.n} particles at step {sim.step}")


def _read_particles(sim, group) -> None:
    s = sim.state
    names = json.loads(group.attrs["fields"])
    data = {name: group[f"f{k}"][()] for k, name in enumerate(names)}
    n = data["id"].shape[0]
    s.reserve(n)
    s.add(data["x"], data["radius"], data["density"], type=data["type"], ids=data["id"])
    for name, values in data.items():
        if not s.has_field(name):
            s.add_field(name, values.shape[1:], values.dtype)
        s.field(name)[...] = values
    s._next_id = int(group.attrs["next_id"])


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


def _read_fix_state(g) -> tuple[str, dict]:
    state = json.loads(g.attrs["plain"])
    for key in g:
        state[key] = g[key][()]
    return str(g.attrs["style"]), state
