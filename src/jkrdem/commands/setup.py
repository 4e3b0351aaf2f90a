"""Box, units, neighbour and run commands, and the ones accepted only for compatibility."""
from __future__ import annotations

from ..core.errors import InputError, unknown
from ..core.region import Block, Cylinder, Motion, Sphere, moving
from .args import choice, expect, integer, keyword_pairs, number, options, yes_no

ATOM_STYLES = ("granular", "sphere")
_UNBOUNDED = ("INF", "-INF", "EDGE")


def cmd_units(runner, args):
    expect(args, 1, "units si|cgs")
    sim = runner.sim
    cg = sim.coarse_graining
    sim.set_units(args[0])
    if cg.active:
        # set_units starts new materials and a new list with the unit system's default skin:
        # a coarsegraining given before 'units' applies to those again
        sim.set_coarse_graining(cg.factor, cg.model_check, cg.adhesion_scaling)


def cmd_coarsegraining(runner, args):
    """``coarsegraining l [model_check error|warn|off] [adhesion_scaling linear|quadratic]``
    (docs/spec.md §8), anywhere before the run (LIGGGHTS puts it before create_box)."""
    usage = "coarsegraining l [model_check error|warn|off] [adhesion_scaling linear|quadratic]"
    expect(args, (1, 5), usage)
    factor = number(args[0], "the coarse-graining factor l (a number > 0)")
    opts = dict(keyword_pairs(args[1:], ("model_check", "adhesion_scaling"),
                              "coarsegraining keyword"))
    runner.sim.set_coarse_graining(factor, opts.get("model_check", "error"),
                                   opts.get("adhesion_scaling", "linear"))


def cmd_atom_style(runner, args):
    expect(args, (1, None), "atom_style granular|sphere")
    choice(args[0], ATOM_STYLES, "atom style")
    if len(args) > 1:
        raise InputError(f"atom_style {args[0]} takes no further arguments, got '{args[1]}'",
                         token=args[1])


def cmd_atom_modify(runner, args):
    expect(args, (2, None), "atom_modify map array | sort Nfreq binsize")
    i = 0
    while i < len(args):
        key = choice(args[i], ("map", "sort"), "atom_modify keyword")
        if key == "map":
            expect(args[i + 1:i + 2], 1, "atom_modify map array|hash|yes")
            choice(args[i + 1], ("array", "hash", "yes"), "atom_modify map style")
            runner.note("atom_modify map", "note: 'atom_modify map' has no effect in jkrdem "
                        "(particles are always found by id)")
            i += 2
        else:
            expect(args[i + 1:i + 3], 2, "atom_modify sort Nfreq binsize")
            every = integer(args[i + 1], "the sort interval Nfreq")
            if every < 0:
                raise InputError(f"atom_modify sort Nfreq must be >= 0, got {every}",
                                 token=args[i + 1])
            number(args[i + 2], "the sort bin size")
            runner.sim.neighbor.sort_every = every
            runner.note("atom_modify sort", "note: atom_modify sort: particles are sorted by "
                        "the finest neighbour grid at the next list build after every Nfreq "
                        "steps (0: never); the bin size is not used")
            i += 3


def cmd_newton(runner, args):
    expect(args, (1, 2), "newton on|off [on|off]")
    for a in args:
        choice(a, ("on", "off"), "newton setting")
    runner.note("newton", "note: 'newton' has no effect in jkrdem (single process: every contact "
                "is computed once and acts on both particles)")


def _communication(runner, name, args, allowed):
    i = 0
    while i < len(args):
        key = choice(args[i], allowed, f"{name} keyword")
        if key in ("single", "multi"):
            i += 1
            continue
        if i + 1 >= len(args):
            raise InputError(f"keyword '{key}' needs a value", token=key)
        value = args[i + 1]
        if key == "vel":
            yes_no(value, f"{name} vel")
        elif key == "mode":
            choice(value, ("single", "multi"), f"{name} mode")
        else:
            number(value, f"the {name} cutoff")
        i += 2
    runner.note(name, f"note: '{name}' has no effect in jkrdem (single process; ghost velocities "
                "are always available)")


def cmd_communicate(runner, args):
    expect(args, (1, None), "communicate single|multi [vel yes|no] [cutoff X]")
    choice(args[0], ("single", "multi"), "communicate style")
    _communication(runner, "communicate", args[1:], ("vel", "cutoff"))


def cmd_comm_modify(runner, args):
    _communication(runner, "comm_modify", args, ("mode", "vel", "cutoff"))


def cmd_processors(runner, args):
    expect(args, (3, None), "processors Px Py Pz [keyword ...]")
    for a in args[:3]:
        if a != "*" and not (a.isdigit() and int(a) > 0):
            raise InputError(f"bad processor count '{a}': expected * or a positive integer",
                             token=a)
    if args[3:]:
        choice(args[3], ("grid", "map", "part", "file", "numa_nodes"), "processors keyword")
    sim = runner.sim
    sim.processors = tuple(None if a == "*" else int(a) for a in args[:3])
    if args[3:]:
        runner.note("processors " + args[3], f"note: processors keyword '{args[3]}' has no "
                    "effect in jkrdem (the grid is always the Px x Py x Pz bricks)")
    if sim.comm is None:
        runner.note("processors", "note: 'processors' has no effect on one process (it sets "
                    "the grid of subdomains of an mpiexec -n N run)")
    else:
        from ..domain.grid import choose_shape
        box = sim.box
        choose_shape(sim.comm.Get_size(), box.length if box is not None else (1, 1, 1),
                     sim.processors)        # a count that does not divide the ranks fails here


def cmd_balance(runner, args):
    """``balance thresh shift dims Niter stopthresh [weight neigh factor]`` or ``balance
    thresh x|y|z uniform``: the cuts between subdomains along ``dims`` move to where each slab
    holds the same number of particles, or the same weight (exact quantiles: the particles are
    all known between runs, so one pass does what LAMMPS' iterations approach); ``uniform``
    puts them back."""
    expect(args, (3, None), "balance thresh shift dims Niter stopthresh [weight neigh factor] "
                            "| balance thresh x|y|z uniform")
    thresh = number(args[0], "balance threshold")
    if thresh < 1.0:
        raise InputError(f"balance threshold must be >= 1.0, got {args[0]}", token=args[0])
    style = choice(args[1], ("shift", "x", "y", "z", "rcb"), "balance style")
    if style == "rcb":
        raise InputError("balance rcb is not available in jkrdem: the subdomains are bricks "
                         "of a Px x Py x Pz grid; use balance thresh shift xyz 10 1.1",
                         token="rcb")
    if style == "shift":
        expect(args, (5, None), "balance thresh shift dims Niter stopthresh")
        dims = balance_dims(args[2], "balance shift")
        integer(args[3], "balance Niter")
        number(args[4], "balance stopthresh")
        weight = balance_weight(args[5:], "balance", ("neigh",))
        runner.sim.balance(dims, thresh, weight=weight)
    else:
        expect(args, 3, f"balance thresh {style} uniform")
        if args[2] != "uniform":
            raise InputError(f"balance {style}: only 'uniform' is supported (or use shift)",
                             token=args[2])
        runner.sim.balance(style, thresh, uniform=True)


def balance_weight(args, what: str, styles=("neigh", "time")):
    """The keywords after ``balance``/``fix balance ... shift dims Niter stopthresh``: at most
    one ``weight style factor`` (domain/balance.py)."""
    if not args:
        return None
    if args[0] != "weight":
        raise unknown(f"{what} keyword", args[0], ("weight",))
    expect(args, 3, f"{what} ... weight {'|'.join(styles)} factor")
    from ..domain.balance import check_weight
    weight = (args[1], number(args[2], f"the {what} weight factor"))
    check_weight(weight, what, styles, factor_token=args[2])
    return weight


def balance_dims(dims: str, what: str) -> str:
    """The ``dims`` of ``balance``/``fix balance ... shift dims``: distinct letters of xyz."""
    if not dims or any(c not in "xyz" for c in dims) or len(set(dims)) != len(dims):
        raise InputError(f"{what}: dims must be letters of xyz, got '{dims}'", token=dims)
    return dims


def cmd_neigh_modify(runner, args):
    allowed = ("delay", "every", "check", "once", "one", "page", "binsize",
               "contact_distance_factor", "collection/interval", "collection/type")
    settings = {}
    i = 0
    while i < len(args):
        key = choice(args[i], allowed, "neigh_modify keyword")
        if key.startswith("collection/"):
            i = _collections(runner, key, args, i + 1)
            continue
        if i + 1 >= len(args):
            raise InputError(f"keyword '{key}' needs a value", token=key)
        value = args[i + 1]
        i += 2
        if key in ("check", "once"):
            settings[key] = yes_no(value, f"neigh_modify {key}")
        elif key in ("delay", "every", "one", "page"):
            n = integer(value, f"neigh_modify {key} N (an integer)")
            if n < (0 if key == "delay" else 1):
                raise InputError(f"neigh_modify {key} must be >= {int(key != 'delay')}, got {n}",
                                 token=value)
            settings[key] = n
        else:
            settings[key] = number(value, f"neigh_modify {key} value")
    runner.sim.set_neighbor_schedule(every=settings.get("every"), delay=settings.get("delay"),
                                     check=settings.get("check"))
    ignored = sorted(set(settings) - {"every", "delay", "check"})
    if ignored:
        runner.note("neigh_modify " + " ".join(ignored),
                    f"note: neigh_modify {', '.join(ignored)} has no effect in jkrdem (one process, "
                    "lists sized automatically)")


def _collections(runner, key, args, i):
    """``collection/interval N d1 ... dN`` or ``collection/type N types1 ... typesN`` (each a
    comma list of types or ranges, 1*3); as LAMMPS, only with ``neighbor SKIN multi``."""
    from ..neighbor.collections import CollectionSpec
    usage = f"neigh_modify {key} N " + ("d1 ... dN" if key.endswith("interval") else
                                         "types1 ... typesN")
    expect(args[i:i + 1], 1, usage)
    n = integer(args[i], f"the number of collections of {key}")
    if n < 1:
        raise InputError(f"{key} needs N >= 1 collections, got {n}", token=args[i])
    values = args[i + 1:i + 1 + n]
    if len(values) != n:
        raise InputError(f"{key} {n} needs {n} values after N, got {len(values)}",
                         token=args[i])
    if runner.sim.neighbor.style != "multi":
        raise InputError(f"neigh_modify {key} needs 'neighbor SKIN multi' first (as LAMMPS)",
                         token=key)
    if key.endswith("interval"):
        runner.sim.set_neighbor_collections(
            interval=[number(v, "a collection/interval bound (a diameter)") for v in values])
    else:
        sets = []
        for tok in values:
            types = []
            for part in tok.split(","):
                lo, hi = _type_range(runner, part)
                types.extend(range(lo, hi + 1))
            sets.append(types)
        runner.sim.set_neighbor_collections(types=sets)
    return i + 1 + n


def _type_range(runner, tok):
    ntypes = max(runner.sim.ntypes, 1)
    if "*" in tok:
        a, b = tok.split("*", 1)
        lo = integer(a, "an atom type") if a else 1
        hi = integer(b, "an atom type") if b else ntypes
    else:
        lo = hi = integer(tok, "an atom type")
    if lo < 1 or hi < lo:
        raise InputError(f"bad atom type range '{tok}'", token=tok)
    return lo, hi


def cmd_boundary(runner, args):
    expect(args, 3, "boundary x y z, each p, f, m or s")
    runner.sim.set_boundary(args)


def _coord(tok: str, what: str) -> float:
    if tok in _UNBOUNDED:
        raise InputError(f"region bound '{tok}' is not supported yet in jkrdem; give {what} as a "
                         "number", token=tok)
    return number(tok, what)


def cmd_region(runner, args):
    """``region ID block|sphere|cylinder args ... [units box] [move v_x v_y v_z]
    [rotate v_theta Px Py Pz Rx Ry Rz]`` (LAMMPS): ``move`` displaces the region by three
    equal-style variables (``NULL`` for none, distance units), ``rotate`` turns it by an
    equal-style variable (radians) about the axis through P along R, rotation first, both
    evaluated each step the region is used."""
    expect(args, (2, None), "region ID block|sphere|cylinder args ... [units box] "
           "[move v_x v_y v_z] [rotate v_theta Px Py Pz Rx Ry Rz]")
    rid, style, rest = args[0], args[1], args[2:]
    if rid in runner.sim.regions:
        raise InputError(f"region ID '{rid}' is used already", token=rid)
    if style == "block":
        usage = "region ID block xlo xhi ylo yhi zlo zhi [units box]"
        _enough(rest, 6, usage)
        v = [_coord(t, f"{n} of the block") for t, n in
             zip(rest, ("xlo", "xhi", "ylo", "yhi", "zlo", "zhi"))]
        region, opts = Block(v[0::2], v[1::2]), rest[6:]
    elif style == "sphere":
        _enough(rest, 4, "region ID sphere x y z radius [units box]")
        v = [_coord(t, f"the sphere {n}") for t, n in zip(rest, ("x", "y", "z", "radius"))]
        region, opts = Sphere(v[:3], v[3]), rest[4:]
    elif style == "cylinder":
        _enough(rest, 6, "region ID cylinder x|y|z c1 c2 radius lo hi [units box]")
        axis = choice(rest[0], ("x", "y", "z"), "cylinder axis")
        v = [_coord(t, f"the cylinder {n}") for t, n in
             zip(rest[1:6], ("c1", "c2", "radius", "lo", "hi"))]
        region, opts = Cylinder(axis, *v), rest[6:]
    else:
        raise unknown("region style", style, ("block", "cylinder", "sphere"))
    plain, motion = _region_motion(opts)
    options(runner, "region", plain, ("units",))
    if motion is not None:
        region = moving(region, motion, runner.sim, rid)
        if runner.sim.variables is not None:
            # defined ones are checked now (file:line); the rest when the region is first used
            region.check_variables(defined_only=True)
    runner.sim.regions[rid] = region


_REGION_KEYS = ("units", "move", "rotate")


def _variable_word(tok: str, what: str, null: bool) -> str | None:
    if null and tok == "NULL":
        return None
    if not tok.startswith("v_") or len(tok) == 2:
        raise InputError(f"region {what} needs an equal-style variable v_name"
                         f"{' or NULL' if null else ''}, got '{tok}'", token=tok)
    return tok[2:]


def _region_motion(opts):
    """The ``move``/``rotate`` keywords out of the trailing options: (other words, Motion)."""
    plain, move, rotate = [], None, None
    i = 0
    while i < len(opts):
        key = opts[i]
        if key == "open":
            raise InputError("region keyword 'open' is not supported in jkrdem (regions are "
                             "solid; open faces matter only to wall/region, which jkrdem has "
                             "not)", token=key, allowed=list(_REGION_KEYS), suggestion="")
        choice(key, _REGION_KEYS, "region keyword")
        if key == "move":
            usage = "move v_x v_y v_z (each v_name or NULL)"
            expect(opts[i + 1:i + 4], (3, None), usage)
            move = tuple(_variable_word(t, "move", True) for t in opts[i + 1:i + 4])
            if all(m is None for m in move):
                raise InputError("region move NULL NULL NULL moves nothing: give at least one "
                                 "v_name", token=opts[i + 3])
            i += 4
        elif key == "rotate":
            usage = "rotate v_theta Px Py Pz Rx Ry Rz"
            expect(opts[i + 1:i + 8], (7, None), usage)
            angle = _variable_word(opts[i + 1], "rotate", False)
            point = [number(t, "a coordinate of the rotation point P") for t in opts[i + 2:i + 5]]
            axis = [number(t, "a component of the rotation axis R") for t in opts[i + 5:i + 8]]
            if not any(axis):
                raise InputError("region rotate: the axis R must be a nonzero vector, got "
                                 f"{' '.join(opts[i + 5:i + 8])}", token=opts[i + 7])
            rotate = (angle, point, axis)
            i += 8
        else:
            plain += opts[i:i + 2]
            i += 2
    if move is None and rotate is None:
        return plain, None
    angle, point, axis = rotate if rotate is not None else (None, (0, 0, 0), (0, 0, 1))
    return plain, Motion(move or (None, None, None), angle, tuple(point), tuple(axis))


def _enough(rest, n, usage):
    if len(rest) < n:
        expect(rest, n, usage)


def cmd_create_box(runner, args):
    expect(args, 2, "create_box N regionID")
    n = integer(args[0], "the number of atom types N")
    regions = runner.sim.regions
    if args[1] not in regions:
        raise unknown("region ID", args[1], regions)
    lo, hi = regions[args[1]].bounds()
    runner.sim.create_box(lo, hi, n)


def cmd_neighbor(runner, args):
    expect(args, 2, "neighbor skin bin|multi|nsq")
    skin = number(args[0], "the neighbour skin distance")
    style = choice(args[1], ("bin", "multi", "nsq"), "neighbor style")
    if style == "nsq":
        runner.note("neighbor nsq", "note: 'neighbor ... nsq' builds the list with cell grids "
                    "as 'bin' does (same pairs, O(N))")
    cg = runner.sim.coarse_graining.factor
    if cg != 1.0 and skin >= 0:
        # coarse-graining scales the skin (docs/spec.md §8), whether it came before or after this
        # line
        runner.sim.log(f"neighbor: skin {skin:g} x coarsegraining {cg:g} = {skin * cg:g}")
    runner.sim.set_neighbor(skin * cg, style)


def cmd_soft_particles(runner, args):
    expect(args, 1, "soft_particles yes|no")
    runner.sim.set_soft_particles(yes_no(args[0], "soft_particles setting"))


def cmd_timestep(runner, args):
    expect(args, 1, "timestep dt")
    dt = number(args[0], "the time step (a positive number)")
    if dt <= 0:
        raise InputError(f"time step must be positive, got '{args[0]}'", token=args[0])
    runner.sim.dt = dt


def cmd_run(runner, args):
    expect(args, (1, 2), "run N [upto]")
    n = integer(args[0], "the number of steps N")
    sim = runner.sim
    if len(args) == 2:
        choice(args[1], ("upto",), "run keyword")
        if n < sim.step:
            raise InputError(f"run {n} upto: the simulation is at step {sim.step} already",
                             token=args[0])
        n -= sim.step
    elif n < 0:
        raise InputError(f"run needs a number of steps >= 0, got '{args[0]}'", token=args[0])
    sim.run(n)
