"""Particle commands: create_atoms, group, set, velocity, delete_atoms."""
from __future__ import annotations

import numpy as np

from numba import njit

from ..core.errors import InputError, unknown
from .args import choice, expect, integer, keyword_pairs, number, options, yes_no
from .defaults import DEFAULT_DENSITY, DEFAULT_DIAMETER
from .lattice import create_on_lattice

SET_KEYWORDS = ("diameter", "density", "x", "y", "z", "vx", "vy", "vz",
                "omegax", "omegay", "omegaz", "type")


def cmd_create_atoms(runner, args):
    usage = "create_atoms T single x y z [units box]"
    if len(args) >= 2 and args[1] != "single":
        if args[1] in ("box", "region"):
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



# -- velocity ----------------------------------------------------------------------------
# k_B in J/K (si) and erg/K (cgs), exact since the 2019 SI (core/units.py holds none)
BOLTZMANN = {"si": 1.380649e-23, "cgs": 1.380649e-16}
VELOCITY_STYLES = ("create", "ramp", "scale", "set", "zero")
VELOCITY_KEYWORDS = ("bias", "dist", "loop", "mom", "rigid", "rot", "sum", "temp", "units")
# LAMMPS reads every keyword for every style; these are the ones each style acts on
_ACTS_ON = {"create": ("dist", "sum", "mom", "rot", "loop"), "scale": (), "zero": (),
            "set": ("sum", "units"), "ramp": ("sum", "units")}
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


def _velocity_options(runner, style: str, opts: list[str]) -> dict[str, str]:
    given = dict(keyword_pairs(opts, VELOCITY_KEYWORDS, "velocity keyword"))
    for key in ("temp", "bias", "rigid"):
        if key in given:
            raise InputError(f"velocity keyword '{key}' is not available: jkrdem has no "
                             "temperature computes and no rigid bodies", token=key)
    for key, allowed in (("dist", ("uniform", "gaussian")), ("loop", ("all", "local", "geom")),
                         ("units", ("box", "lattice"))):
        if key in given:
            choice(given[key], allowed, f"velocity {key}")
    for key in ("sum", "mom", "rot"):
        if key in given:
            yes_no(given[key], f"velocity {key} setting")
    if style in ("set", "ramp"):
        options(runner, "velocity", ["units", given["units"]] if "units" in given else [],
                ("units",))
    unused = sorted(k for k in given if k not in _ACTS_ON[style])
    if unused:
        runner.note(f"velocity-{style}-unused", f"note: velocity {style} does not use "
                    f"{', '.join(unused)} (LAMMPS reads them for other styles)")
    return given


def _flag(given: dict, key: str, default: str) -> bool:
    return given.get(key, default) == "yes"


def _temperature(sim, rows: np.ndarray) -> float:
    """LAMMPS ``compute temp`` of the rows: Σ m v² / (dof k_B), dof = 3N - 3 (its default
    extra degrees of freedom, whether or not the momentum is zero)."""
    dof = 3 * rows.size - 3
    if dof <= 0:
        return 0.0
    s = sim.state
    return float((s.mass[rows] * (s.v[rows] ** 2).sum(axis=1)).sum()
                 / (dof * BOLTZMANN[sim.units.name]))


def _need_two(rows: np.ndarray, style: str) -> None:
    if rows.size < 2:
        raise InputError(f"velocity {style} needs at least 2 particles in the group (a "
                         f"temperature has 3N-3 degrees of freedom), the group has {rows.size}")


def _scale_to(sim, rows: np.ndarray, t: float, style: str) -> None:
    _need_two(rows, style)
    now = _temperature(sim, rows)
    if now == 0.0:
        raise InputError(f"velocity {style}: the group's temperature is 0, there is nothing to "
                         "scale")
    sim.state.v[rows] *= np.sqrt(t / now)


def _zero_momentum(sim, rows: np.ndarray) -> None:
    m = sim.state.mass[rows]
    if m.size:
        v = sim.state.v
        v[rows] -= (m[:, None] * v[rows]).sum(axis=0) / m.sum()


def _zero_rotation(sim, rows: np.ndarray) -> None:
    """Remove the group's rigid rotation ω × (x - x_cm), ω = I⁻¹ L, about its centre of mass
    (unwrapped positions, as LAMMPS); spins are left alone. A least-squares ω: a group on one
    line has no moment of inertia about it (nor angular momentum)."""
    s = sim.state
    if rows.size < 2:
        return
    m = s.mass[rows]
    r = s.x[rows].copy()
    if sim.box is not None:
        p = sim.box.periodic
        r[:, p] += s.image[rows][:, p] * sim.box.length[p]
    r -= (m[:, None] * r).sum(axis=0) / m.sum()
    angmom = (m[:, None] * np.cross(r, s.v[rows])).sum(axis=0)
    inertia = np.eye(3) * (m * (r * r).sum(axis=1)).sum() - np.einsum("i,ij,ik->jk", m, r, r)
    omega = np.linalg.lstsq(inertia, angmom, rcond=None)[0]
    s.v[rows] -= np.cross(omega, r)


def _mix(z: np.ndarray) -> np.ndarray:
    """SplitMix64's finaliser (wrapping uint64 arithmetic)."""
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def _position_uniforms(x: np.ndarray, seed: int, count: int) -> np.ndarray:
    """``count`` uniforms in [0, 1) per row, a hash of the seed and the position's bits alone:
    the same place and seed give the same numbers whatever the other particles."""
    bits = np.ascontiguousarray(x + 0.0, dtype=np.float64).view(np.uint64)   # -0.0 → 0.0
    with np.errstate(over="ignore"):
        h = np.full(x.shape[0], _mix(np.array([seed], dtype=np.uint64))[0])
        for d in range(3):
            h = _mix(h ^ bits[:, d])
        out = [_mix(h + np.uint64(k + 1) * _GOLDEN) for k in range(count)]
    return np.stack([(o >> np.uint64(11)).astype(np.float64) * 2.0 ** -53 for o in out], axis=1)


def _random_velocities(sim, rows: np.ndarray, seed: int, dist: str, loop: str) -> np.ndarray:
    """Uniform in [-1/2, 1/2) or standard normal per component, over √m (equipartition), as
    LAMMPS. ``loop all``: numpy's PCG64 stream for the seed, dealt out in id order over every
    particle (a particle's numbers do not depend on the group or the row order); ``geom``: a
    hash of the seed and the particle's position."""
    s = sim.state
    if loop == "geom":
        u = _position_uniforms(s.x[rows], seed, 6 if dist == "gaussian" else 3)
        if dist == "gaussian":      # Box-Muller
            raw = np.sqrt(-2.0 * np.log1p(-u[:, :3])) * np.cos(2.0 * np.pi * u[:, 3:])
        else:
            raw = u - 0.5
    else:
        rng = np.random.Generator(np.random.PCG64(seed))
        draws = rng.standard_normal((s.n, 3)) if dist == "gaussian" else rng.random((s.n, 3)) - 0.5
        rank = np.empty(s.n, dtype=np.int64)
        rank[np.argsort(s.id, kind="stable")] = np.arange(s.n)
        raw = draws[rank[rows]]
    return raw / np.sqrt(s.mass[rows])[:, None]


def _velocity_create(runner, rows, args):
    sim = runner.sim
    if len(args) < 2:
        expect(args, 2, "velocity GROUP create T seed [dist uniform|gaussian] [sum yes|no] "
               "[mom yes|no] [rot yes|no] [loop all|local|geom]")
    t = number(args[0], "the temperature T")
    seed = integer(args[1], "the random seed (a positive integer)")
    if t < 0:
        raise InputError(f"velocity create needs a temperature >= 0, got {args[0]}", token=args[0])
    if seed <= 0:
        raise InputError(f"velocity create needs a positive seed, got {args[1]}", token=args[1])
    given = _velocity_options(runner, "create", args[2:])
    loop = given.get("loop", "all")
    if loop == "local":
        runner.note("velocity-loop-local", "note: velocity create loop local: jkrdem runs as "
                    "one process, so it is loop all")
    _need_two(rows, "create")
    v = sim.state.v
    before = v[rows].copy()
    v[rows] = _random_velocities(sim, rows, seed, given.get("dist", "uniform"), loop)
    if _flag(given, "mom", "yes"):
        _zero_momentum(sim, rows)
    if _flag(given, "rot", "no"):
        _zero_rotation(sim, rows)
    _scale_to(sim, rows, t, "create")
    if _flag(given, "sum", "no"):
        v[rows] += before


def _velocity_ramp(runner, rows, args):
    sim = runner.sim
    if len(args) < 6:
        expect(args, 6, "velocity GROUP ramp vx|vy|vz vlo vhi x|y|z clo chi [sum yes|no] "
               "[units box]")
    comp = "xyz".index(choice(args[0], ("vx", "vy", "vz"), "velocity ramp component")[1])
    vlo, vhi = (number(a, f"the velocity at {w}") for a, w in zip(args[1:3], ("clo", "chi")))
    dim = "xyz".index(choice(args[3], ("x", "y", "z"), "velocity ramp coordinate"))
    clo, chi = (number(a, f"the coordinate {w}") for a, w in zip(args[4:6], ("clo", "chi")))
    if clo == chi:
        raise InputError(f"velocity ramp needs clo != chi, got {args[4]} and {args[5]}",
                         token=args[5])
    given = _velocity_options(runner, "ramp", args[6:])
    frac = np.clip((sim.state.x[rows, dim] - clo) / (chi - clo), 0.0, 1.0)
    ramp = vlo + frac * (vhi - vlo)
    if _flag(given, "sum", "no"):
        sim.state.v[rows, comp] += ramp
    else:
        sim.state.v[rows, comp] = ramp


def cmd_velocity(runner, args):
    """``velocity GROUP style args [keyword value ...]`` (LAMMPS): ``create T seed``,
    ``scale T``, ``set vx vy vz``, ``ramp vdim vlo vhi dim clo chi``, ``zero linear|angular``.
    T in K with k_B of the unit system; keywords dist, sum, mom, rot, loop, units as LAMMPS
    (defaults uniform, no, yes, no, all, lattice read as box)."""
    expect(args, (2, None), "velocity GROUP create|scale|set|ramp|zero args [keyword value ...]")
    sim = runner.sim
    rows = sim.group_rows(args[0])
    style, rest = args[1], args[2:]
    if style == "set":
        if len(args) < 5:
            expect(args, 5, "velocity GROUP set vx vy vz [sum yes|no] [units box]")
        given = _velocity_options(runner, "set", args[5:])
        v = [None if tok == "NULL" else number(tok, f"the v{c} component (or NULL)")
             for c, tok in zip("xyz", args[2:5])]
        sim.set_velocity(rows, v, add=_flag(given, "sum", "no"))
    elif style == "zero":
        expect(rest, (1, None), "velocity GROUP zero linear|angular")
        mode = choice(rest[0], ("linear", "angular"), "velocity zero mode")
        _velocity_options(runner, "zero", rest[1:])
        (_zero_momentum if mode == "linear" else _zero_rotation)(sim, rows)
    elif style == "create":
        _velocity_create(runner, rows, rest)
    elif style == "scale":
        expect(rest, (1, None), "velocity GROUP scale T")
        t = number(rest[0], "the temperature T")
        if t < 0:
            raise InputError(f"velocity scale needs a temperature >= 0, got {rest[0]}",
                             token=rest[0])
        _velocity_options(runner, "scale", rest[1:])
        _scale_to(sim, rows, t, "scale")
    elif style == "ramp":
        _velocity_ramp(runner, rows, rest)
    else:
        raise unknown("velocity style", style, VELOCITY_STYLES)


# -- delete_atoms ------------------------------------------------------------------------
DELETE_STYLES = ("group", "overlap", "region")


@njit(cache=True)
def _shifted(c, o, n, periodic):
    """Cell c + o along one axis; -1 beyond a non-periodic edge."""
    c += o
    if periodic:
        return c % n
    return c if 0 <= c < n else -1


@njit(cache=True)
def _overlap_victims(x, order, in1, in2, cut, lo, size, ncell, length, periodic):
    """LAMMPS's rule, serially: particles i in id order (``order``); i goes when it is in
    group 1 and some j != i of group 2, not deleted already, lies closer than ``cut``.
    A grid of cells at least ``cut`` wide; minimum image along periodic axes."""
    n = x.shape[0]
    cxyz = np.empty((n, 3), dtype=np.int64)
    cell = np.empty(n, dtype=np.int64)
    for i in range(n):
        for d in range(3):
            c = int(np.floor((x[i, d] - lo[d]) / size[d]))
            if periodic[d]:
                c %= ncell[d]
            cxyz[i, d] = min(max(c, 0), ncell[d] - 1)
        cell[i] = (cxyz[i, 0] * ncell[1] + cxyz[i, 1]) * ncell[2] + cxyz[i, 2]
    start = np.zeros(ncell[0] * ncell[1] * ncell[2] + 1, dtype=np.int64)
    for i in range(n):
        start[cell[i] + 1] += 1
    for c in range(start.shape[0] - 1):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    members = np.empty(n, dtype=np.int64)
    for i in range(n):
        members[fill[cell[i]]] = i
        fill[cell[i]] += 1
    gone = np.zeros(n, dtype=np.bool_)
    cut2 = cut * cut
    for k in range(n):
        i = order[k]
        if not in1[i]:
            continue
        for ox in range(-1, 2):
            a = _shifted(cxyz[i, 0], ox, ncell[0], periodic[0])
            for oy in range(-1, 2):
                b = _shifted(cxyz[i, 1], oy, ncell[1], periodic[1])
                for oz in range(-1, 2):
                    c = _shifted(cxyz[i, 2], oz, ncell[2], periodic[2])
                    if gone[i] or a < 0 or b < 0 or c < 0:
                        continue
                    cc = (a * ncell[1] + b) * ncell[2] + c
                    for m in range(start[cc], start[cc + 1]):
                        j = members[m]
                        if j == i or not in2[j] or gone[j]:
                            continue
                        r2 = 0.0
                        for d in range(3):
                            dd = x[i, d] - x[j, d]
                            if periodic[d]:
                                dd -= length[d] * np.round(dd / length[d])
                            r2 += dd * dd
                        if r2 < cut2:
                            gone[i] = True
                            break
    return gone


def _overlap_rows(sim, cutoff: float, group1: str, group2: str) -> np.ndarray:
    s = sim.state
    in1 = (s.mask & sim.group_bit(group1)) != 0
    in2 = (s.mask & sim.group_bit(group2)) != 0
    if s.n < 2:
        return np.zeros(0, dtype=np.int64)
    box = sim.box
    periodic = box.periodic.copy()
    lo = np.where(periodic, box.lo, s.x.min(axis=0))
    span = np.where(periodic, box.length, s.x.max(axis=0) - lo)
    ncell = np.maximum(1, np.floor(span / cutoff)).astype(np.int64)
    while ncell.prod() > 4 * s.n + 64:          # a sparse grid: fewer, wider cells
        k = int(np.argmax(ncell))
        ncell[k] = max(1, ncell[k] // 2)
    size = np.where(span > 0, span / ncell, 1.0)
    gone = _overlap_victims(s.x, np.argsort(s.id, kind="stable"), in1, in2, cutoff, lo, size,
                            ncell, box.length.copy(), periodic)
    return np.flatnonzero(gone)


def cmd_delete_atoms(runner, args):
    """``delete_atoms group G | region R | overlap CUTOFF G1 G2 [compress yes|no] [bond
    yes|no] [mol yes|no]`` (LAMMPS/LIGGGHTS). overlap: of each pair of centres closer than
    CUTOFF (distance units), one in G1 and the other in G2, the one in G1 goes; with a
    particle in both groups, particles are taken in id order and one goes only if its
    partner has not gone already (LAMMPS's serial result: of an isolated pair, the lower id).
    compress yes (default): ids become 1..N."""
    usage = ("delete_atoms group G | region R | overlap CUTOFF G1 G2 [compress yes|no] "
             "[bond yes|no] [mol yes|no]")
    expect(args, (2, None), usage)
    sim = runner.sim
    style = args[0]
    if style == "porosity":
        raise InputError("delete_atoms style 'porosity' is not available yet", token=style,
                         allowed=list(DELETE_STYLES), suggestion="")
    choice(style, DELETE_STYLES, "delete_atoms style")
    if sim.box is None:
        raise InputError("delete_atoms needs the box (create_box or read_data first)",
                         token=style)
    if style == "group":
        rows, rest = sim.group_rows(args[1]), args[2:]
    elif style == "region":
        rows, rest = np.flatnonzero(_region(sim, args[1]).contains(sim.state.x)), args[2:]
    else:
        if len(args) < 4:
            expect(args, 4, "delete_atoms overlap CUTOFF G1 G2")
        cutoff = number(args[1], "the overlap cutoff (a distance)")
        if not cutoff > 0:
            raise InputError(f"delete_atoms overlap needs a cutoff > 0, got {args[1]}",
                             token=args[1])
        rows, rest = _overlap_rows(sim, cutoff, args[2], args[3]), args[4:]
    given = dict(keyword_pairs(rest, ("bond", "compress", "mol"), "delete_atoms keyword"))
    flags = {k: yes_no(v, f"delete_atoms {k} setting") for k, v in given.items()}
    if "bond" in flags:
        runner.note("delete_atoms-bond", "note: delete_atoms bond: the contacts and bonds of a "
                    "deleted particle always go with it (a bond needs both particles)")
    if flags.get("mol"):
        runner.note("delete_atoms-mol", "note: delete_atoms mol yes: jkrdem particles have no "
                    "molecule, so no more particles are deleted")
    count = sim.delete_particles(rows, flags.get("compress", True))
    sim.log(f"Deleted {count} atoms, new total = {sim.state.n}")
