"""``fix freeze``, ``fix viscous`` and ``fix wall/reflect``; merged into FIX_STYLES."""
from __future__ import annotations

from ..core.errors import InputError, unknown
from ..integrate.constraints import FACES, Freeze, Viscous, WallReflect
from .args import expect, integer, number, options


def fix_freeze(runner, fix_id, group, args):
    expect(args, 0, "fix ID group freeze")
    sim = runner.sim
    others = [k for k, f in sim.fixes.items() if isinstance(f, Freeze) and k != fix_id]
    if others:
        raise InputError(f"fix freeze {others[0]} exists already; there can be one freeze fix "
                         "(LIGGGHTS/LAMMPS): give its group to that one", token=fix_id)
    sim.add_fix(Freeze(fix_id, group))
    runner.note("freeze-order", "note: fix freeze zeroes the force and torque of its group "
                "after every other force, whatever the order of the fixes (LAMMPS applies them "
                "in the order defined); contacts with frozen particles keep the usual "
                "effective mass (LIGGGHTS's pair styles treat a frozen particle as infinitely "
                "heavy)")


def fix_viscous(runner, fix_id, group, args):
    usage = "fix ID group viscous gamma [scale type ratio ...]"
    expect(args, (1, None), usage)
    gamma = number(args[0], "the damping coefficient gamma (force/velocity)")
    scale = {}
    rest = args[1:]
    while rest:
        if rest[0] != "scale":
            raise unknown("fix viscous keyword", rest[0], ("scale",))
        if len(rest) < 3:
            expect(rest, 3, "scale type ratio")
        t = integer(rest[1], "the atom type of scale")
        if t < 1:
            raise InputError(f"fix viscous: scale type must be >= 1, got {t}", token=rest[1])
        scale[t] = number(rest[2], "the ratio of scale")
        rest = rest[3:]
    runner.sim.add_fix(Viscous(fix_id, gamma, scale, group))


def fix_wall_reflect(runner, fix_id, group, args):
    usage = "fix ID group wall/reflect xlo|xhi|ylo|yhi|zlo|zhi EDGE|coord|v_name ... [units box]"
    expect(args, (2, None), usage)
    walls, units, seen = [], [], set()
    for i in range(0, len(args), 2):
        key = args[i]
        if key not in FACES and key != "units":
            raise unknown("fix wall/reflect face or keyword", key, FACES + ("units",))
        if i + 1 >= len(args):
            raise InputError(f"'{key}' needs a value ({usage})", token=key)
        value = args[i + 1]
        if key == "units":
            units = [key, value]
            continue
        if key in seen:
            raise InputError(f"wall {key} is given twice", token=key)
        seen.add(key)
        if value == "EDGE":
            walls.append((key, "edge", None))
        elif value.startswith("v_"):
            walls.append((key, "variable", value[2:]))
        else:
            walls.append((key, "coord", number(value, f"the {key} wall position, EDGE or "
                                                      "v_name")))
    if not walls:
        raise InputError(f"fix wall/reflect needs at least one wall ({usage})", token=args[0])
    if any(kind != "edge" for _, kind, _ in walls) or units:
        options(runner, "fix wall/reflect", units, ("units",))
    runner.sim.add_fix(WallReflect(fix_id, walls, group))


CONSTRAINT_FIX_STYLES: dict = {
    "freeze": fix_freeze,
    "viscous": fix_viscous,
    "wall/reflect": fix_wall_reflect,
}
