"""Insertion fix styles (``particletemplate/sphere``, ``particledistribution/discrete``,
``insert/pack``, ``insert/stream``, ``insert/rate/region``); merged into FIX_STYLES.

Keywords follow LIGGGHTS (any order after the leading seed); an unknown or repeated keyword,
a missing value, a missing template/distribution/region/mesh ID or conflicting targets is an
InputError naming the token. Referenced IDs are checked here, so the error points at the fix
line rather than at the later ``run``.
"""
from __future__ import annotations

import math

from ..core.errors import InputError, unknown
from ..insert import (InsertPack, InsertRateRegion, InsertStream, ParticleDistributionDiscrete,
                      ParticleTemplateSphere, Pdf)
from ..insert.pdf import STYLES as PDF_STYLES
from ..insert.stream import mesh_fixes
from .args import INT64_MAX, check_particle_count, choice, expect, integer, number, yes_no

_REFUSED = {   # LIGGGHTS keywords jkrdem does not implement: said plainly, not "unknown"
    "region_variable": "a region variable is not available yet",
    "set_property": "set_property is not available yet (no fix property/atom)",
    "compress_tags": "compress_tags is not available (ids are never compressed)",
}


def _primes_ok(n: int) -> bool:
    if n < 10000:
        return False
    if n % 2 == 0:
        return False
    f = 3
    while f * f <= n:
        if n % f == 0:
            return False
        f += 2
    return True


def _seed(runner, tok: str) -> int:
    """A positive integer; LIGGGHTS reads seeds with atoi, so tutorials' '1.' is accepted."""
    try:
        value = float(tok)
    except ValueError:
        raise InputError(f"bad seed '{tok}': expected a positive integer", token=tok) from None
    if not (math.isfinite(value) and value == int(value) and 0 < value <= INT64_MAX):
        raise InputError(f"bad seed '{tok}': expected a positive integer of at most "
                         f"{INT64_MAX}", token=tok)
    seed = int(value)
    if not _primes_ok(seed) and "insert-seed" not in runner.notes:
        runner.notes.add("insert-seed")
        runner.sim.warn(f"seed {tok} is not a prime above 10000 as LIGGGHTS asks; accepted "
                        "(jkrdem's PCG64 random streams take any positive seed)")
    return seed


def _keywords(args: list[str], spec: dict, what: str, refused=None) -> dict[str, list[str]]:
    """``key values...`` in any order; ``spec[key]`` is the value count or a function of the
    tokens after the key giving it. ``refused``: LIGGGHTS keywords this style does not take,
    with the reason."""
    given: dict[str, list[str]] = {}
    refused = {**_REFUSED, **(refused or {})}
    i = 0
    while i < len(args):
        key = args[i]
        if key in refused:
            raise InputError(f"'{key}': {refused[key]}", token=key, allowed=sorted(spec),
                             suggestion="")
        if key not in spec:
            raise unknown(f"{what} keyword", key, spec)
        if key in given:
            raise InputError(f"keyword '{key}' is given twice", token=key)
        count = spec[key] if isinstance(spec[key], int) else spec[key](args[i + 1:])
        values = args[i + 1:i + 1 + count]
        if len(values) < count:
            raise InputError(f"keyword '{key}' needs {count} value{'s' * (count != 1)}, got "
                             f"{len(values)}", token=key)
        given[key] = values
        i += 1 + count
    return given


def _pdf_count(rest: list[str], radius: bool) -> int:
    style = rest[0] if rest else ""
    if style not in PDF_STYLES:
        raise unknown("radius style" if radius else "density style", style or "nothing",
                      PDF_STYLES)
    if style == "constant":
        return 2
    has_word = radius and len(rest) > 1 and rest[1] in ("number", "mass")
    return 3 + has_word


def _pdf(values: list[str], what: str) -> Pdf:
    style, rest = values[0], values[1:]
    mass = False
    if rest and rest[0] in ("number", "mass"):
        mass, rest = rest[0] == "mass", rest[1:]
    nums = [number(t, f"a {what} {style} parameter") for t in rest]
    return Pdf(style, *nums, mass_based=mass)


def fix_particletemplate_sphere(runner, fix_id, group, args):
    usage = ("fix ID group particletemplate/sphere seed atom_type T density constant rho "
             "radius constant r | uniform number|mass a b | gaussian [number] mu sigma | "
             "lognormal [number] mu sigma [volume_limit V]")
    expect(args, (1, None), usage)
    seed = _seed(runner, args[0])
    spec = {"atom_type": 1, "density": lambda r: _pdf_count(r, False),
            "radius": lambda r: _pdf_count(r, True), "volume_limit": 1, "relative": 1}
    kw = _keywords(args[1:], spec, "particletemplate/sphere",
                   {"region": "a template region is not available yet"})
    for need in ("radius", "density"):
        if need not in kw:
            raise InputError(f"particletemplate/sphere needs '{need}' (as LIGGGHTS; {usage})",
                             token=args[-1])
    if "relative" in kw and yes_no(kw["relative"][0], "relative"):
        raise InputError("'relative yes' (radii relative to a reference) is not available",
                         token=kw["relative"][0], allowed=["no"], suggestion="")
    limit = kw.get("volume_limit")
    t = integer(kw["atom_type"][0], "the atom type T") if "atom_type" in kw else 1
    if runner.sim.box is not None and not 1 <= t <= runner.sim.ntypes:
        raise InputError(f"atom_type {t} is not one of the box's types 1..{runner.sim.ntypes}",
                         token=kw["atom_type"][0])
    template = ParticleTemplateSphere(
        fix_id, seed, _pdf(kw["radius"], "radius"), _pdf(kw["density"], "density"), t, group,
        None if limit is None else number(limit[0], "volume_limit"))
    _check_mass_range(template, kw)
    runner.sim.add_fix(template)


def _check_mass_range(template, kw) -> None:
    """The lightest and heaviest particles must have a mass that is a positive float: a radius
    of 1e300 (or 1e-300) passes every sign check, then overflows (or underflows to a zero
    mass) in the expectations the distributions are weighted by."""
    r, rho = template.radius, template.density
    try:
        lightest = 4.0 / 3.0 * math.pi * r.lo ** 3 * rho.lo
        heaviest = 4.0 / 3.0 * math.pi * r.hi ** 3 * rho.hi
        expect_ = template.mass_expect
    except OverflowError:
        lightest = heaviest = expect_ = math.inf
    if not all(0.0 < m < math.inf for m in (lightest, heaviest, expect_)):
        words = " ".join(["radius", *kw["radius"], "density", *kw["density"]])
        raise InputError(f"'{words}' gives particle masses outside the floating-point range "
                         f"(lightest {lightest:.3g}, heaviest {heaviest:.3g})",
                         token=kw["radius"][-1])


def _templates(sim) -> list[str]:
    return [k for k, f in sim.fixes.items() if isinstance(f, ParticleTemplateSphere)]


def _distribution(runner, fix_id, group, args, mass_based=True):
    style = "particledistribution/discrete"
    usage = f"fix ID group {style} seed N template1 weight1 ... templateN weightN"
    expect(args, (4, None), usage)
    seed = _seed(runner, args[0])
    n = integer(args[1], "the number of templates N")
    if n < 1 or len(args) != 2 + 2 * n:
        raise InputError(f"N = {args[1]} needs {max(n, 1)} template/weight pair"
                         f"{'s' * (n != 1)}, got {len(args) - 2} value{'s' * (len(args) != 3)} "
                         f"({usage})", token=args[1])
    ids, weights = args[2::2], [number(w, "a template weight") for w in args[3::2]]
    sim = runner.sim
    for tid in ids:
        if tid not in sim.fixes or not isinstance(sim.fixes[tid], ParticleTemplateSphere):
            if tid in sim.fixes:
                raise InputError(f"fix '{tid}' is not a particletemplate/sphere", token=tid,
                                 allowed=_templates(sim))
            raise unknown("particle template ID", tid, _templates(sim))
    total = sum(weights)
    if total > 0 and abs(total - 1.0) > 1e-5:
        sim.warn(f"{fix_id}: {style} weights sum to {total:g}, not 1; normalised (as LIGGGHTS)")
    dist = ParticleDistributionDiscrete(fix_id, seed, ids, weights, group, mass_based)
    dist.bind(sim)
    sim.add_fix(dist)


def fix_particledistribution_discrete(runner, fix_id, group, args):
    _distribution(runner, fix_id, group, args, True)


def fix_particledistribution_numberbased(runner, fix_id, group, args):
    _distribution(runner, fix_id, group, args, False)


# -- insertion fixes ------------------------------------------------------------------------
def _vel_count(rest):
    style = rest[0] if rest else "nothing"
    if style == "constant":
        return 4
    if style in ("uniform", "gaussian"):
        return 7
    raise unknown("vel style", style, ("constant", "uniform", "gaussian"))


def _orientation_count(rest):
    style = rest[0] if rest else "nothing"
    choice(style, ("random", "template", "constant"), "orientation style")
    return 5 if style == "constant" else 1


COMMON = {"distributiontemplate": 1, "maxattempt": 1, "insert_every": 1, "every": 1,
          "overlapcheck": 1, "all_in": 1, "vel": _vel_count, "omega": 4, "verbose": 1,
          "start": 1, "random_distribute": 1, "orientation": _orientation_count}
RATE = {"nparticles": 1, "mass": 1, "particlerate": 1, "massrate": 1}


def _common(runner, style, args, extra, refused=None):
    usage = f"fix ID group {style} seed S distributiontemplate D ..."
    if not args or args[0] != "seed":
        got = f"'{args[0]}'" if args else "nothing"
        raise InputError(f"{style} needs 'seed S' first, got {got} ({usage})",
                         token=args[0] if args else None)
    expect(args, (2, None), usage)
    seed = _seed(runner, args[1])
    kw = _keywords(args[2:], {**COMMON, **extra}, style, refused)
    sim = runner.sim
    if "distributiontemplate" not in kw:
        raise InputError(f"{style} needs 'distributiontemplate D' (a particledistribution/"
                         "discrete ID)", token=style)
    did = kw["distributiontemplate"][0]
    if not isinstance(sim.fixes.get(did), ParticleDistributionDiscrete):
        names = [k for k, f in sim.fixes.items() if isinstance(f, ParticleDistributionDiscrete)]
        raise unknown("distributiontemplate", did, names)
    if "insert_every" in kw and "every" in kw:
        raise InputError("'every' is LIGGGHTS' alias of 'insert_every': give one", token="every")
    opts = {}
    every = kw.get("insert_every", kw.get("every"))
    if every is not None:
        opts["insert_every"] = 0 if every[0] == "once" else integer(every[0], "insert_every n")
    if "maxattempt" in kw:
        opts["maxattempt"] = integer(kw["maxattempt"][0], "maxattempt n")
    for key in ("overlapcheck", "all_in", "verbose"):
        if key in kw:
            opts[key] = yes_no(kw[key][0], key)
    if "vel" in kw:
        v = kw["vel"]
        nums = [number(t, "a vel component") for t in v[1:]]
        opts["vel"] = (v[0], nums[:3], nums[3:] or (0.0, 0.0, 0.0))
    if "omega" in kw:
        w = kw["omega"]
        choice(w[0], ("constant",), "omega style")
        opts["omega"] = [number(t, "an omega component") for t in w[1:]]
    if "start" in kw:
        opts["start"] = integer(kw["start"][0], "the start step")
    if "random_distribute" in kw:
        mode = choice(kw["random_distribute"][0], ("exact", "uncorrelated"), "random_distribute")
        if mode == "uncorrelated":
            runner.note("insert-uncorrelated", "note: random_distribute uncorrelated: jkrdem "
                        "always inserts the exact count (one process), as 'exact'")
    if "orientation" in kw:
        runner.note("insert-orientation", "note: insertion 'orientation' has no effect on spheres")
    return seed, did, opts, kw


def _rate_opts(style, kw):
    opts = {}
    for a, b in (("nparticles", "mass"), ("particlerate", "massrate")):
        if a in kw and b in kw:
            raise InputError(f"conflicting targets: '{a}' and '{b}' (give one)", token=b,
                             allowed=[a, b], suggestion="")
    for key in RATE:
        if key in kw:
            tok = kw[key][0]
            opts[key] = math.inf if tok == "INF" and key in ("nparticles", "mass") else number(
                tok, f"{key} value")
    return opts


def _region_id(sim, kw, style):
    if "region" not in kw:
        raise InputError(f"{style} needs 'region R'", token=style)
    rid = kw["region"][0]
    if rid not in sim.regions:
        raise unknown("region ID", rid, sim.regions)
    return rid


def fix_insert_pack(runner, fix_id, group, args):
    style = "insert/pack"
    targets = {"particles_in_region": 1, "volumefraction_region": 1, "mass_in_region": 1,
               "mass": 1}
    why = "insert/pack fills a region to a target (as LIGGGHTS): use particles_in_region, " \
          "volumefraction_region or mass_in_region"
    seed, did, opts, kw = _common(runner, style, args, {"region": 1, "ntry_mc": 1, **targets},
                                  dict.fromkeys(("nparticles", "particlerate", "massrate"), why))
    given = [k for k in kw if k in targets]
    if len(given) > 1:
        raise InputError(f"conflicting targets: '{given[0]}' and '{given[1]}' (give exactly one "
                         "of particles_in_region, volumefraction_region, mass_in_region)",
                         token=given[1], allowed=list(targets)[:3], suggestion="")
    if not given:
        raise InputError("insert/pack needs a target: particles_in_region N, "
                         "volumefraction_region phi or mass_in_region M", token=style,
                         allowed=list(targets)[:3], suggestion="")
    if "mass" in kw:
        runner.note("insert-pack-mass", "note: insert/pack 'mass' is read as LIGGGHTS' "
                    "'mass_in_region'")
        kw["mass_in_region"] = kw.pop("mass")
    key = given[0] if given[0] != "mass" else "mass_in_region"
    tok = kw[key][0]
    value = integer(tok, key) if key == "particles_in_region" else number(tok, key)
    if "ntry_mc" in kw:
        opts["ntry_mc"] = integer(kw["ntry_mc"][0], "ntry_mc")
    _check_pack_count(runner.sim, did, _region_id(runner.sim, kw, style), key, value, tok)
    runner.sim.add_fix(InsertPack(fix_id, seed, did, _region_id(runner.sim, kw, style), group,
                                  **{key: value}, **opts))


def _check_pack_count(sim, did, rid, key, value, tok) -> None:
    """How many particles the target asks for, at most (the region's bounding box in the box
    stands for its volume), refused here if the memory cannot hold them."""
    import numpy as np
    dist = sim.fixes[did]
    if key == "particles_in_region":
        n = float(value)
    elif key == "mass_in_region":
        n = value / dist.mass_expect
    else:
        lo, hi = sim.regions[rid].bounds()
        if sim.box is not None:
            lo, hi = np.maximum(lo, sim.box.lo), np.minimum(hi, sim.box.hi)
        with np.errstate(over="ignore", invalid="ignore"):
            volume = float(np.prod(np.maximum(hi - lo, 0.0)))
        n = value * volume / dist.volume_expect
    check_particle_count(n, f"insert/pack {key} {tok} in region {rid}", tok)


def fix_insert_rate_region(runner, fix_id, group, args):
    style = "insert/rate/region"
    seed, did, opts, kw = _common(runner, style, args, {"region": 1, "ntry_mc": 1, **RATE})
    opts.update(_rate_opts(style, kw))
    if "ntry_mc" in kw:
        opts["ntry_mc"] = integer(kw["ntry_mc"][0], "ntry_mc")
    runner.sim.add_fix(InsertRateRegion(fix_id, seed, did, _region_id(runner.sim, kw, style),
                                        group, **opts))


def fix_insert_stream(runner, fix_id, group, args):
    style = "insert/stream"
    extra = {"insertion_face": 1, "extrude_length": 1, "duration": 1, "parallel": 1,
             "ntry_mc": 1, **RATE}
    seed, did, opts, kw = _common(runner, style, args, extra)
    opts.update(_rate_opts(style, kw))
    sim = runner.sim
    if "insertion_face" not in kw:
        raise InputError("insert/stream needs 'insertion_face MESH' (a fix mesh/surface ID)",
                         token=style, allowed=mesh_fixes(sim))
    face = kw["insertion_face"][0]
    if face not in mesh_fixes(sim):
        if face in sim.fixes:
            raise InputError(f"insertion_face '{face}' is not a mesh fix (fix mesh/surface)",
                             token=face, allowed=mesh_fixes(sim))
        raise unknown("insertion_face mesh ID", face, mesh_fixes(sim))
    if "extrude_length" in kw:
        opts["extrude_length"] = number(kw["extrude_length"][0], "extrude_length L")
    if "duration" in kw:
        opts["duration"] = integer(kw["duration"][0], "duration (steps)")
    if "parallel" in kw:
        yes_no(kw["parallel"][0], "parallel")
    if "ntry_mc" in kw and integer(kw["ntry_mc"][0], "ntry_mc") < 1000:
        raise InputError("ntry_mc must be >= 1000 (as LIGGGHTS)", token=kw["ntry_mc"][0])
    sim.add_fix(InsertStream(fix_id, seed, did, face, group, **opts))


INSERT_FIX_STYLES: dict = {
    "particletemplate/sphere": fix_particletemplate_sphere,
    "particledistribution/discrete": fix_particledistribution_discrete,
    "particledistribution/discrete/massbased": fix_particledistribution_discrete,
    "particledistribution/discrete/numberbased": fix_particledistribution_numberbased,
    "insert/pack": fix_insert_pack,
    "insert/stream": fix_insert_stream,
    "insert/rate/region": fix_insert_rate_region,
}
