"""``fix ID group style args...`` and ``unfix``. Each fix style is one translator
``fix_<style>(runner, fix_id, group, args)`` registered in FIX_STYLES."""
from __future__ import annotations

from ..contact.model import parse_model
from ..core.errors import InputError, unknown
from ..core.materials import canonical_name
from ..integrate.fixes import Gravity, MoveLinear, NVESphere
from ..walls.primitive import CYLINDERS, PLANES, CylinderWall, PlaneWall
from .args import choice, expect, integer, number
from .averages import AVERAGE_FIX_STYLES
from .constraints import CONSTRAINT_FIX_STYLES
from .insert import INSERT_FIX_STYLES
from .mesh import MESH_FIX_STYLES, wall_gran_mesh
from .monitors import MONITOR_FIX_STYLES

PROPERTY_KINDS = {"peratomtype": "peratomtype", "atomtype": "peratomtype",
                  "peratomtypepair": "peratomtypepair", "atomtypepair": "peratomtypepair",
                  "scalar": "scalar"}
_PRIMITIVES = list(PLANES) + list(CYLINDERS)


def fix_property_global(runner, fix_id, group, args):
    usage = "fix ID group property/global NAME peratomtype|peratomtypepair|scalar values..."
    if len(args) < 3:
        expect(args, 3, usage)
    name, kind, values = args[0], args[1], args[2:]
    _refuse_second_definition(runner, fix_id, name)
    kind = PROPERTY_KINDS.get(kind) or choice(kind, ("peratomtype", "peratomtypepair", "scalar"),
                                              "property/global style")
    if kind == "peratomtypepair":
        n = integer(values[0], "the number of atom types N of peratomtypepair")
        if n < 1 or len(values) - 1 != n * n:
            raise InputError(f"peratomtypepair {values[0]} needs N*N = {n * n} values after N, "
                             f"got {len(values) - 1}", token=values[0])
        values = [n] + [number(v, f"a value of {name}") for v in values[1:]]
    else:
        values = [number(v, f"a value of {name}") for v in values]
    runner.sim.set_property(name, kind, values)
    runner.property_fixes[fix_id] = _canonical_or_same(name)


def _canonical_or_same(name: str) -> str:
    try:
        return canonical_name(name)
    except InputError:
        return name          # set_property refuses it with its own "did you mean"


def _refuse_second_definition(runner, fix_id: str, name: str) -> None:
    """As LIGGGHTS: a property is registered by one fix; a second fix (another ID) for the
    same property, or for an alias of it, is an error rather than "the last one wins"."""
    canonical = _canonical_or_same(name)
    for other_id, other in runner.property_fixes.items():
        if other == canonical and other_id != fix_id:
            also = "" if name == canonical else f" (the name '{name}' is another name of it)"
            raise InputError(f"fix {other_id} already sets the material property "
                             f"'{canonical}'{also}; a property is set by one fix: change that "
                             f"fix (same ID '{other_id}' replaces it) or 'unfix {other_id}' first",
                             token=name)


def fix_nve_sphere(runner, fix_id, group, args):
    expect(args, 0, "fix ID group nve/sphere")
    runner.sim.add_fix(NVESphere(fix_id, group))


def fix_move(runner, fix_id, group, args):
    usage = "fix ID group move linear vx vy vz (NULL keeps a component free)"
    expect(args, (1, None), usage)
    if args[0] != "linear":
        if args[0] in ("wiggle", "rotate", "variable"):
            raise InputError(f"fix move style '{args[0]}' is not available yet", token=args[0],
                             allowed=["linear"], suggestion="")
        raise unknown("fix move style", args[0], ("linear",))
    expect(args, 4, usage)
    v = [None if t == "NULL" else number(t, f"the v{c} of fix move") for t, c in zip(args[1:], "xyz")]
    runner.sim.add_fix(MoveLinear(fix_id, v, group))


def fix_gravity(runner, fix_id, group, args):
    usage = "fix ID group gravity g vector x y z"
    if len(args) >= 2:
        if args[1] in ("spherical", "chute"):
            raise InputError(f"gravity style '{args[1]}' is not available yet in this version",
                             token=args[1], allowed=["vector"], suggestion="")
        choice(args[1], ("vector",), "gravity style")
    expect(args, 5, usage)
    g = number(args[0], "the gravity magnitude g")
    d = [number(a, f"the {c} component of the gravity direction") for a, c in zip(args[2:], "xyz")]
    if not any(d):
        raise InputError(f"the gravity direction {' '.join(args[2:])} is the zero vector",
                         token=args[-1])
    # only the direction counts: scaled to 1 first, so that components such as 1e300 do not
    # overflow the norm (which would make gravity silently zero)
    big = max(abs(c) for c in d)
    d = [c / big for c in d]
    runner.sim.add_fix(Gravity(fix_id, g, d, group))


def fix_wall_gran(runner, fix_id, group, args):
    usage = "fix ID group wall/gran model ... primitive type T xplane|yplane|zplane P"
    if not args or args[0] != "model":
        got = f"'{args[0]}'" if args else "nothing"
        raise InputError(f"fix wall/gran needs 'model <normal> ...' first, got {got} (LIGGGHTS 3 "
                         f"syntax: {usage})", token=args[0] if args else "wall/gran")
    if "mesh" in args and "primitive" not in args:
        at = args.index("mesh")
        wall_gran_mesh(runner, fix_id, group, parse_model(args[:at]), args[at + 1:])
        return
    if "primitive" not in args:
        raise InputError("fix wall/gran needs 'primitive type T xplane|yplane|zplane P' or "
                         "'mesh n_meshes N meshes ID...' after the model", token=args[-1])
    at = args.index("primitive")
    model = parse_model(args[:at])
    rest = args[at + 1:]
    if not rest or rest[0] != "type":
        raise InputError("primitive wall needs 'type T' (the wall's material type) right after "
                         f"'primitive' ({usage})", token=rest[0] if rest else "primitive")
    if len(rest) < 4:
        expect(rest, 4, "primitive type T xplane|yplane|zplane P")
    t = integer(rest[1], "the wall's material type T")
    shape = choice(rest[2], _PRIMITIVES, "primitive wall")
    nargs = 1 if shape in PLANES else 3
    values = rest[3:3 + nargs]
    if len(values) < nargs:
        expect(rest, 3 + nargs, f"primitive type T {shape} " + ("P" if nargs == 1 else "R c1 c2"))
    what = ("position",) if nargs == 1 else ("radius", "first axis coordinate",
                                             "second axis coordinate")
    values = [number(v, f"the {shape} {w}") for v, w in zip(values, what)]
    if len(rest) > 3 + nargs:
        extra = rest[3 + nargs]
        raise InputError(f"unknown keyword '{extra}' after the primitive wall (none are "
                         "supported yet)", token=extra)
    if shape in PLANES:
        wall = PlaneWall(fix_id, model, shape, values[0], t, group)
    else:
        wall = CylinderWall(fix_id, model, shape, values[0], values[1], values[2], t, group)
    runner.sim.add_fix(wall)


def fix_balance(runner, fix_id, group, args):
    """``fix ID group balance Nfreq thresh shift dims Niter stopthresh [weight neigh|time
    factor]`` (domain/balance.py)."""
    expect(args, (6, None), "fix ID group balance Nfreq thresh shift dims Niter stopthresh")
    every = integer(args[0], "fix balance Nfreq")
    thresh = number(args[1], "fix balance thresh")
    style = choice(args[2], ("shift", "rcb"), "fix balance style")
    if style == "rcb":
        raise InputError("fix balance rcb is not available in jkrdem: the subdomains are bricks "
                         "of a Px x Py x Pz grid; use shift", token="rcb")
    from .setup import balance_dims, balance_weight
    dims = balance_dims(args[3], "fix balance shift")
    integer(args[4], "fix balance Niter")
    number(args[5], "fix balance stopthresh")
    weight = balance_weight(args[6:], "fix balance")
    from ..domain.balance import FixBalance
    runner.sim.add_fix(FixBalance(fix_id, every, thresh, dims, group, weight))


FIX_STYLES = {
    "balance": fix_balance,
    "property/global": fix_property_global,
    "nve/sphere": fix_nve_sphere,
    "gravity": fix_gravity,
    "wall/gran": fix_wall_gran,
    "move": fix_move,
}
FIX_STYLES.update(INSERT_FIX_STYLES)
FIX_STYLES.update(MESH_FIX_STYLES)
FIX_STYLES.update(MONITOR_FIX_STYLES)
FIX_STYLES.update(AVERAGE_FIX_STYLES)
FIX_STYLES.update(CONSTRAINT_FIX_STYLES)


def cmd_fix(runner, args):
    if len(args) < 3:
        expect(args, 3, "fix ID group style args...")
    fix_id, group, style = args[:3]
    if style not in FIX_STYLES:
        raise unknown("fix style", style, FIX_STYLES)
    runner.sim.group_bit(group)
    runner.property_fixes.pop(fix_id, None)
    FIX_STYLES[style](runner, fix_id, group, args[3:])


def cmd_unfix(runner, args):
    expect(args, 1, "unfix ID")
    fix_id = args[0]
    sim = runner.sim
    if fix_id in runner.property_fixes:
        name = runner.property_fixes.pop(fix_id)
        runner.sim.log(f"note: unfix {fix_id}: material property '{name}' stays defined "
                       "(jkrdem keeps material properties once set)")
        return
    if fix_id not in sim.fixes:
        raise unknown("fix ID", fix_id, list(sim.fixes) + list(runner.property_fixes))
    sim.unfix(fix_id)
