"""Output commands: ``thermo``, ``thermo_style``, ``thermo_modify``, ``compute``, ``uncompute``,
``dump``, ``dump_modify``, ``undump``, ``write_dump``.

Dump styles are translators in DUMP_STYLES: ``dump_<style>(runner, id, group, every, file,
args)`` returning the output object; other modules may register more styles there
(``mesh/stl``, ``mesh/vtk``).
"""
from __future__ import annotations

from ..compute import create_compute, remove_compute
from ..compute.base import parse_reference
from ..core.errors import InputError, unknown
from ..io import mesh_dump
from ..io.dump_text import CustomDump, LocalDump
from ..io.thermo import (STYLES, THERMO_ID, Thermo, check_keyword, ensure_thermo,
                         thermo_keywords)
from ..io.vtk import ContactVTKDump, ParticleVTKDump
from .args import choice, expect, integer, yes_no

THERMO_MODIFY_KEYS = ("norm", "lost", "lost/bond", "flush", "format", "line")
_LOST = ("ignore", "warn", "error")


# -- thermo -----------------------------------------------------------------------------------
def cmd_thermo(runner, args):
    expect(args, 1, "thermo N")
    if args[0].startswith("v_"):
        raise InputError("thermo with a variable interval (v_name) is not available; give N",
                         token=args[0])
    n = integer(args[0], "the thermo interval N (0 = first and last step of each run)")
    if n < 0:
        raise InputError(f"thermo needs N >= 0, got {n}", token=args[0])
    ensure_thermo(runner.sim).set_every(n)


def cmd_thermo_style(runner, args):
    """``thermo_style custom kw ...`` or ``thermo_style one`` (jkrdem: step atoms ke). As in
    LAMMPS, this resets the ``thermo_modify`` settings; the interval of ``thermo N`` stays."""
    expect(args, (1, None), "thermo_style custom keyword ... | one")
    style = choice(args[0], ("custom",) + tuple(STYLES), "thermo style")
    if style == "custom":
        if len(args) < 2:
            raise InputError("thermo_style custom needs at least one keyword",
                             allowed=thermo_keywords())
        keywords = args[1:]
    else:
        expect(args, 1, f"thermo_style {style}")
        keywords = STYLES[style]
    sim = runner.sim
    old = sim.outputs.get(THERMO_ID)
    every = old.n if isinstance(old, Thermo) else 0
    thermo = Thermo(every, keywords)
    # references to computes that exist are checked now, the others at the start of the run
    # (as LAMMPS: a compute may be defined after thermo_style)
    for word in thermo.keywords:
        ref = parse_reference(word)
        if ref is not None and ref.kind == "c" and ref.name in sim.computes:
            check_keyword(sim, word)
    sim.add_output(THERMO_ID, thermo)


def cmd_thermo_modify(runner, args):
    usage = ("thermo_modify norm yes|no lost ignore|warn|error flush yes|no "
             "format line|int|float|N string")
    expect(args, (2, None), usage)
    thermo = ensure_thermo(runner.sim)
    i = 0
    while i < len(args):
        key = choice(args[i], THERMO_MODIFY_KEYS, "thermo_modify keyword")
        if i + 1 >= len(args):
            raise InputError(f"thermo_modify {key} needs a value", token=key)
        value = args[i + 1]
        if key == "norm":
            thermo.norm = yes_no(value, "thermo_modify norm")
        elif key in ("lost", "lost/bond"):
            # accepted for compatibility: a particle leaving a fixed boundary stops the run in
            # jkrdem whatever this says, and there are no bonds to lose
            thermo.lost = choice(value, _LOST, f"thermo_modify {key} setting")
        elif key == "flush":
            thermo.flush = yes_no(value, "thermo_modify flush")
        elif key == "line":
            choice(value, ("one",), "thermo_modify line style")
        elif key == "format":
            if value == "none":
                thermo.set_format("none", None)
                i += 2
                continue
            if i + 2 >= len(args):
                raise InputError(f"thermo_modify format {value} needs a format string",
                                 token=value)
            thermo.set_format(value, args[i + 2])
            i += 3
            continue
        i += 2


# -- compute ------------------------------------------------------------------------------------
def cmd_compute(runner, args):
    expect(args, (3, None), "compute ID group style args ...")
    cid, group, style = args[0], args[1], args[2]
    runner.sim.group_bit(group)
    create_compute(runner.sim, cid, group, style, args[3:])


def cmd_uncompute(runner, args):
    expect(args, 1, "uncompute ID")
    remove_compute(runner.sim, args[0])


# -- dump ---------------------------------------------------------------------------------------
def dump_custom(runner, did, group, every, file, args):
    return CustomDump(did, group, every, file, args)


def dump_atom(runner, did, group, every, file, args):
    if args:
        raise InputError("dump atom takes no columns (it writes id type xs ys zs); use dump "
                         "custom for others", token=args[0])
    return CustomDump(did, group, every, file, ["id", "type", "xs", "ys", "zs"])


def dump_local(runner, did, group, every, file, args):
    return LocalDump(did, group, every, file, args)


def dump_custom_vtk(runner, did, group, every, file, args):
    return ParticleVTKDump(did, group, every, file, args)


def dump_local_gran_vtk(runner, did, group, every, file, args):
    expect(args, 1, "dump ID group local/gran/vtk N file*.vtp computeID")
    return ContactVTKDump(did, group, every, file, args[0])


def dump_mesh_stl(runner, did, group, every, file, args):
    return mesh_dump.stl_dump(runner.sim, did, group, every, file, args)


def dump_mesh_vtk(runner, did, group, every, file, args):
    return mesh_dump.vtk_dump(runner.sim, did, group, every, file, args)


DUMP_STYLES = {
    "custom": dump_custom,
    "atom": dump_atom,
    "local": dump_local,
    "custom/vtk": dump_custom_vtk,
    "vtk": dump_custom_vtk,               # LAMMPS' name of the same thing
    "local/gran/vtk": dump_local_gran_vtk,
    "mesh/stl": dump_mesh_stl,
    "mesh/vtk": dump_mesh_vtk,
}


def make_dump(runner, args, *, command="dump"):
    expect(args, (5, None), f"{command} ID group style N file args ...")
    did, group, style = args[0], args[1], args[2]
    if did == THERMO_ID:
        raise InputError(f"dump ID '{did}' is reserved for the thermo output", token=did)
    runner.sim.group_bit(group)
    if style not in DUMP_STYLES:
        raise unknown("dump style", style, DUMP_STYLES)
    every = integer(args[3], "the dump interval N")
    if every < 1:
        raise InputError(f"the dump interval N must be >= 1, got {every}", token=args[3])
    return DUMP_STYLES[style](runner, did, group, every, args[4], args[5:])


def cmd_dump(runner, args):
    """``dump ID group style N file args...``. As LAMMPS, an existing ID is an error (undump
    it first); the directories of the file name are created at the first snapshot."""
    sim = runner.sim
    if args and args[0] in sim.outputs and args[0] != THERMO_ID:
        raise InputError(f"dump ID '{args[0]}' is in use already (undump it first)",
                         token=args[0])
    dump = make_dump(runner, args)
    sim.add_output(dump.id, dump)


def _get_dump(sim, did):
    out = sim.outputs.get(did)
    if did == THERMO_ID or out is None or not hasattr(out, "MODIFY_KEYS"):
        dumps = [k for k, v in sim.outputs.items() if k != THERMO_ID and hasattr(v, "MODIFY_KEYS")]
        raise unknown("dump ID", did, dumps)
    return out


def modify_dump(dump, args):
    i = 0
    while i < len(args):
        key = args[i]
        if key not in dump.MODIFY_KEYS:
            raise unknown(f"dump_modify keyword for a {dump.style} dump", key, dump.MODIFY_KEYS)
        if i + 1 >= len(args):
            raise InputError(f"dump_modify {key} needs a value", token=key)
        value = args[i + 1]
        if key == "format":
            if value == "none":
                dump.set_format("none")
                i += 2
            elif value in ("line", "int", "float") or value.isdigit():
                if i + 2 >= len(args):
                    raise InputError(f"dump_modify format {value} needs a format string",
                                     token=value)
                dump.set_format(value, args[i + 2])
                i += 3
            else:                           # old syntax: format "%d %d %g ..." (whole line)
                dump.set_format("line", value)
                i += 2
            continue
        dump.modify(key, value)
        i += 2


def cmd_dump_modify(runner, args):
    expect(args, (3, None), "dump_modify ID keyword value ...")
    modify_dump(_get_dump(runner.sim, args[0]), args[1:])


def cmd_undump(runner, args):
    expect(args, 1, "undump ID")
    _get_dump(runner.sim, args[0])
    runner.sim.remove_output(args[0])


def cmd_write_dump(runner, args):
    """``write_dump group style file args... [modify keyword value ...]``: one snapshot now."""
    expect(args, (3, None), "write_dump group style file args ... [modify keyword value ...]")
    rest = args[3:]
    mods = []
    if "modify" in rest:
        k = rest.index("modify")
        rest, mods = rest[:k], rest[k + 1:]
    file = args[2]
    vtk = args[1] in ("custom/vtk", "vtk", "local/gran/vtk") and "*" not in file
    if vtk:      # one snapshot: the VTK dumps' '*' is not needed, nor a series
        stem, dot, suffix = file.rpartition(".")
        file = f"{stem}*.{suffix}" if dot else file
    dump = make_dump(runner, ["WRITE_DUMP", args[0], args[1], "1", file] + rest,
                     command="write_dump")
    if vtk:
        dump.filename, dump.multifile, dump.write_series = args[2], False, False
    modify_dump(dump, mods)
    sim = runner.sim
    dump.check(sim)
    if sim.check_mode or not sim.writes_output:
        return
    dump.write(sim)
    dump.close()


COMMANDS = {
    "thermo": cmd_thermo,
    "thermo_style": cmd_thermo_style,
    "thermo_modify": cmd_thermo_modify,
    "compute": cmd_compute,
    "uncompute": cmd_uncompute,
    "dump": cmd_dump,
    "dump_modify": cmd_dump_modify,
    "undump": cmd_undump,
    "write_dump": cmd_write_dump,
}

__all__ = ["COMMANDS", "DUMP_STYLES", "make_dump", "modify_dump"]
