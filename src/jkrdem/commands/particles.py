"""Particle commands: create_atoms, group, set, velocity."""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from .args import choice, expect, integer, keyword_pairs, number, options

# LAMMPS atom_style sphere defaults, so that a later ``set ... diameter/density`` makes sense
DEFAULT_DIAMETER = 1.0
DEFAULT_DENSITY = 1.0
SET_KEYWORDS = ("diameter", "density", "x", "y", "z", "vx", "vy", "vz",
                "omegax", "omegay", "omegaz", "type")


def cmd_create_atoms(runner, args):
    usage = "create_atoms T single x y z [units box]"
    if len(args) >= 2 and args[1] != "single":
        if args[1] in ("box", "region"):
            from .lattice import create_on_lattice
            return create_on_lattice(runner, args)
        if args[1] in ("random", "mesh"):
            raise InputError(f"create_atoms style '{args[1]}' is not available yet",
                             token=args[1], allowed=["single", "box", "region"], suggestion="")
        raise unknown("create_atoms style", args[1], ("single", "box", "region"))
    if len(args) < 5:
        expect(args, 5, usage)
    sim = runner.sim
    t = integer(args[0], "the atom type T")
    x = np.array([number(a, f"the {c} coordinate") for a, c in zip(args[2:5], "xyz")])
    options(runner, "create_atoms", args[5:], ("units",))
    if sim.box is not None:
        outside = ((x < sim.box.lo) | (x > sim.box.hi)) & ~sim.box.shrink_wrapped
        if outside.any():
            ax = int(np.flatnonzero(outside)[0])
            raise InputError(f"point {'xyz'[ax]} = {x[ax]:g} is outside the box "
                             f"({sim.box.lo[ax]:g} to {sim.box.hi[ax]:g})", token=args[2 + ax])
    sim.add_particles(x[None, :], 0.5 * DEFAULT_DIAMETER, DEFAULT_DENSITY, type=t)
    runner.note("create_atoms-defaults", "note: create_atoms gives the LAMMPS defaults diameter "
                f"{DEFAULT_DIAMETER:g} and density {DEFAULT_DENSITY:g}; change them with 'set'")


def _int_range(tok: str, what: str, sep: str) -> tuple[int, int]:
    """``n``, ``a<sep>b``; with sep '*' also ``*``, ``a*`` and ``*b`` (LAMMPS ranges)."""
    if sep not in tok:
        n = integer(tok, what)
        return n, n
    a, b = tok.split(sep, 1)
    lo = integer(a, what) if a or sep == ":" else -np.inf
    hi = integer(b, what) if b or sep == ":" else np.inf
    if lo > hi:
        raise InputError(f"bad range '{tok}': {lo} is above {hi}", token=tok)
    return lo, hi


def _rows_of_ids(sim, tokens: list[str], sep: str) -> np.ndarray:
    """Rows of particle ids; a single id must exist, a range selects the ids it covers."""
    ids = sim.state.id
    keep = np.zeros(ids.shape, dtype=bool)
    for tok in tokens:
        lo, hi = _int_range(tok, "a particle id or range", sep)
        hit = (ids >= lo) & (ids <= hi)
        if lo == hi and not hit.any():
            raise InputError(f"no particle has id {tok}", token=tok)
        keep |= hit
    return np.flatnonzero(keep)


def _rows_of_types(sim, tokens: list[str], sep: str) -> np.ndarray:
    keep = np.zeros(sim.state.n, dtype=bool)
    for tok in tokens:
        lo, hi = _int_range(tok, "an atom type or range", sep)
        if lo == hi and not 1 <= lo <= sim.ntypes:
            raise InputError(f"atom type {tok} is not one of 1..{sim.ntypes}", token=tok)
        keep |= (sim.state.type >= lo) & (sim.state.type <= hi)
    return np.flatnonzero(keep)


def _region(sim, rid: str):
    if rid not in sim.regions:
        raise unknown("region ID", rid, sim.regions)
    return sim.regions[rid]


def cmd_group(runner, args):
    usage = "group ID type T ... | id I ... | region regionID"
    expect(args, (3, None), usage)
    name, style, rest = args[0], args[1], args[2:]
    sim = runner.sim
    if style == "type":
        rows = _rows_of_types(sim, rest, ":")
    elif style == "id":
        rows = _rows_of_ids(sim, rest, ":")
    elif style == "region":
        expect(rest, 1, "group ID region regionID")
        rows = np.flatnonzero(_region(sim, rest[0]).contains(sim.state.x))
    else:
        raise unknown("group style", style, ("id", "region", "type"))
    sim.define_group(name, rows)


def _selection(sim, style: str, tok: str) -> np.ndarray:
    if style == "atom":
        return _rows_of_ids(sim, [tok], "*")
    if style == "type":
        return _rows_of_types(sim, [tok], "*")
    if style == "group":
        return sim.group_rows(tok)
    if style == "region":
        return np.flatnonzero(_region(sim, tok).contains(sim.state.x))
    raise unknown("set style", style, ("atom", "group", "region", "type"))


def cmd_set(runner, args):
    usage = "set atom ID | type T | group G | region R  keyword value ..."
    expect(args, (4, None), usage)
    sim = runner.sim
    rows = _selection(sim, args[0], args[1])
    pairs = keyword_pairs(args[2:], SET_KEYWORDS, "set keyword")
    values = [(k, integer(v, "an atom type") if k == "type" else number(v, f"a value for {k}"))
              for k, v in pairs]
    for key, value in values:
        sim.set_attribute(rows, key, value)


def cmd_velocity(runner, args):
    expect(args, (2, None), "velocity GROUP set vx vy vz [units box] | velocity GROUP zero "
           "linear")
    sim = runner.sim
    rows = sim.group_rows(args[0])
    style = args[1]
    if style == "set":
        if len(args) < 5:
            expect(args, 5, "velocity GROUP set vx vy vz [sum yes|no] [units box]")
        given = options(runner, "velocity", args[5:], ("sum", "units"))
        add = choice(given.get("sum", "no"), ("yes", "no"), "velocity sum") == "yes"
        v = [None if tok == "NULL" else number(tok, f"the v{c} component (or NULL)")
             for c, tok in zip("xyz", args[2:5])]
        sim.set_velocity(rows, v, add=add)
    elif style == "zero":
        expect(args[2:], 1, "velocity GROUP zero linear")
        if args[2] == "angular":
            raise InputError("velocity zero angular is not available yet in this version",
                             token="angular")
        choice(args[2], ("linear", "angular"), "velocity zero mode")
        m = sim.state.mass[rows]
        if m.size:
            v = sim.state.v
            v[rows] -= (m[:, None] * v[rows]).sum(axis=0) / m.sum()
    elif style in ("create", "scale", "ramp"):
        raise InputError(f"velocity style '{style}' is not available yet in this version",
                         token=style, allowed=["set", "zero"], suggestion="")
    else:
        raise unknown("velocity style", style, ("set", "zero"))


def cmd_delete_atoms(runner, args):
    raise InputError("delete_atoms is not available yet in this version", token="delete_atoms")
