"""What a restart file holds, checked before anything uses it.

The numba kernels index their arrays without bounds checks, so a neighbour index, an offset
or a type out of range in a restart reads or writes outside an array (a segfault, or silently
wrong forces) steps after ``read_restart``, and a NaN radius ends in a division by zero deep in
a kernel. :func:`read_tree` reads the file into plain values (:class:`Group`; for a file
without checksum in a child process, which loads this module on its own); :func:`check`
judges them all and returns them in the dtypes the kernels are compiled for. A restart may come
from an older jkrdem (no checksum) or be edited by hand, so nothing is assumed that the checks
here do not establish. Every problem is one :class:`InputError` naming the file and the field.
"""
from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np

try:
    from ..core.errors import InputError, JkrdemError
except ImportError:     # loaded on its own by the child process reading an unchecked file
    InputError = JkrdemError = None

INT64_LIMIT = 2 ** 62        # counters and ids beyond this would overflow in sums and keys
INT32_MAX = 2 ** 31 - 1      # types, group masks and image counts are int32 arrays
# cells of the smallest particle's diameter in the box beyond which the neighbour grid's int64
# cell numbers can overflow before collections._grid_shapes coarsens the grid
MAX_GRID_CELLS = 1e15

CORE_FIELDS = {          # as core/state.py: name -> (trailing shape, dtype)
    "id": ((), np.int64), "type": ((), np.int32), "mask": ((), np.int32),
    "x": ((3,), np.float64), "v": ((3,), np.float64), "omega": ((3,), np.float64),
    "f": ((3,), np.float64), "torque": ((3,), np.float64), "radius": ((), np.float64),
    "density": ((), np.float64), "mass": ((), np.float64), "image": ((3,), np.int32),
}
NEIGHBOR_SCALARS = {     # name -> (kind, lowest allowed); absent ones keep the defaults
    "skin": ("float", 0.0), "reach": ("float", 0.0), "every": ("int", 1), "delay": ("int", 0),
    "check": ("bool", None), "builds": ("int", 0), "steps_since_build": ("int", 0),
    "sort_every": ("int", 0), "steps_since_sort": ("int", -1),
}
# Fixes take their stored state back when the script declares them again (``add_fix``), with
# no checks of their own: the keys each style's ``load_state`` reads, and what they must hold.
FIX_STATE_KEYS = {
    "ParticleTemplateSphere": ("rng",),
    "ParticleDistributionDiscrete": ("rng",),
    "InsertPack": ("rng", "next", "ninserted", "mass_inserted", "missed"),
    "InsertRateRegion": ("rng", "next", "ninserted", "mass_inserted", "missed", "carry",
                         "ntotal", "per"),
    "InsertStream": ("rng", "next", "ninserted", "mass_inserted", "missed", "carry", "ntotal",
                     "per", "stream", "release_until"),
    "MoveMesh": ("elapsed",),
    "MeshSurface": ("vertices", "triangle_force", "triangle_torque"),
}


class Group:
    """One HDF5 group as read: attributes, datasets (numpy values), subgroups, and ``other``
    (members that are neither, such as links: jkrdem never writes them)."""

    def __init__(self, path: str):
        self.path = path
        self.attrs: dict = {}
        self.data: dict = {}
        self.groups: dict[str, "Group"] = {}
        self.other: dict[str, str] = {}

    def where(self, key: str) -> str:
        return key if self.path in ("", "/") else f"{self.path}/{key}"

    def as_dict(self) -> dict:
        return {"path": self.path, "attrs": self.attrs, "data": self.data, "other": self.other,
                "groups": {k: g.as_dict() for k, g in self.groups.items()}}

    @classmethod
    def from_dict(cls, d: dict) -> "Group":
        g = cls(d["path"])
        g.attrs, g.data, g.other = d["attrs"], d["data"], d["other"]
        g.groups = {k: cls.from_dict(v) for k, v in d["groups"].items()}
        return g


class Unreadable(Exception):
    """A member of the file the HDF5 library could not read: (member, what happened)."""


def read_tree(h, limit: int, path: str = "", depth: int = 0) -> Group:
    """A group of an open h5py file as plain values, down to fixes/<id>. Links are not
    followed (jkrdem writes none, and an external one would read another file); a dataset
    larger than ``limit`` bytes (the file's size: no compression is written) is a damaged
    one, and reading it could claim all memory."""
    import h5py
    node = Group(path)
    member = path or "/"
    try:
        for key in h.attrs:
            member = f"{path or '/'} attribute '{key}'"
            node.attrs[key] = h.attrs[key]
        for key in h:
            member = f"{path}/{key}" if path else key
            if not isinstance(h.get(key, getlink=True), h5py.HardLink):
                node.other[key] = "link"
                continue
            obj = h[key]
            if isinstance(obj, h5py.Dataset):
                if (obj.size or 0) * obj.dtype.itemsize > limit:
                    raise Unreadable(member, f"claims {obj.shape} values of {obj.dtype}, more "
                                     "than the file holds")
                value = obj[()]
                node.data[key] = np.asarray(value) if isinstance(value, np.generic) else value
            elif isinstance(obj, h5py.Group) and depth < 2:
                node.groups[key] = read_tree(obj, limit, member, depth + 1)
            else:
                node.other[key] = type(obj).__name__
    except Unreadable:
        raise
    except Exception as exc:     # the HDF5 library meeting damage raises all kinds
        raise Unreadable(member, " ".join(f"{type(exc).__name__}: {exc}".split())) from None
    return node


def child_read(path: str, limit: int) -> None:
    """Entry of the child process ``restart.py`` reads an unchecked file in: the tree, or why
    not, pickled to stdout."""
    import pickle
    import sys
    import h5py
    try:
        with h5py.File(path, "r") as h:
            out = ("tree", read_tree(h, limit).as_dict())
    except Unreadable as exc:
        out = ("unreadable", exc.args)
    except OSError:
        out = ("not hdf5", None)
    sys.stdout.buffer.write(pickle.dumps(out))


def _is_int(value) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _is_number(value) -> bool:
    return _is_int(value) or isinstance(value, (float, np.floating))


class _Check:
    def __init__(self, name: str):
        self.name = name

    def fail(self, field: str, text: str) -> InputError:
        return InputError(f"{self.name}: {field} {text} (file corrupted?)", token=field,
                          command="read_restart")

    # -- structure -----------------------------------------------------------------------
    def group(self, parent: Group, key: str) -> Group:
        if key not in parent.groups:
            what = "is not a group" if key in parent.data or key in parent.other else "is missing"
            raise self.fail(parent.where(key), what)
        return parent.groups[key]

    def array(self, g: Group, key: str, kinds: str, ndim: int | None = None,
              shape: tuple | None = None, label: str | None = None) -> np.ndarray:
        label = label or g.where(key)
        if key not in g.data:
            raise self.fail(label, "is not a dataset" if key in g.groups or key in g.other
                            else "is missing")
        value = g.data[key]
        if not isinstance(value, np.ndarray) or value.dtype.kind not in kinds:
            what = ({"f": "floating-point numbers", "iu": "integers", "fiub": "numbers"}
                    .get(kinds, "numbers"))
            got = value.dtype if isinstance(value, np.ndarray) else type(value).__name__
            raise self.fail(label, f"holds {got}, expected {what}")
        if ndim is not None and value.ndim != ndim:
            raise self.fail(label, f"has shape {value.shape}, expected {ndim} dimension(s)")
        if shape is not None and value.shape != shape:
            raise self.fail(label, f"has shape {value.shape}, expected {shape}")
        return value

    def finite(self, value: np.ndarray, label: str, ids=None) -> None:
        bad = ~np.isfinite(value)
        if bad.any():
            self._bad(value, bad, label, ids, "must be a finite number")

    def positive(self, value: np.ndarray, label: str, ids=None) -> None:
        bad = ~(np.isfinite(value) & (value > 0))
        if bad.any():
            self._bad(value, bad, label, ids, "must be a finite number > 0")

    def _bad(self, value, bad, label, ids, rule) -> None:
        k = tuple(int(i) for i in np.argwhere(bad)[0])
        who = (f" of particle id {int(ids[k[0]])}" if ids is not None else
               f" at {k if len(k) > 1 else k[0]}" if k else "")
        raise self.fail(label, f"{who} is {float(value[k])!r}; it {rule}".strip())

    def within(self, value: np.ndarray, label: str, lo: int, hi: int, what: str,
               ids=None) -> None:
        """Integers in lo..hi (compared as Python ints, so no wrap-around can hide one)."""
        if value.size == 0:
            return
        low, high = int(value.min()), int(value.max())
        if lo <= low and high <= hi:
            return
        worst = low if low < lo else high
        who = ""
        if ids is not None:
            k = int(np.flatnonzero((value.reshape(value.shape[0], -1) == worst).any(axis=1))[0])
            who = f" (particle id {int(ids[k])})"
        raise self.fail(label, f"holds {what} {worst}{who}, allowed {lo}..{hi}")

    # -- attributes ----------------------------------------------------------------------
    def attr(self, g: Group, key: str):
        if key not in g.attrs:
            raise self.fail(self.label(g, key), "is missing")
        return g.attrs[key]

    def label(self, g: Group, key: str) -> str:
        return f"attribute '{key}'" if g.path in ("", "/") else f"{g.path} attribute '{key}'"

    def text(self, g: Group, key: str) -> str:
        value = self.attr(g, key)
        if isinstance(value, (bytes, np.bytes_)):
            try:
                value = value.decode("utf-8")
            except UnicodeDecodeError:
                raise self.fail(self.label(g, key), "is not UTF-8 text") from None
        if not isinstance(value, str):
            raise self.fail(self.label(g, key), f"is {value!r}, expected text")
        return value

    def json(self, g: Group, key: str, kind: type):
        text = self.text(g, key)
        try:
            value = json.loads(text)
        except (ValueError, RecursionError) as exc:
            raise self.fail(self.label(g, key), f"is not valid JSON ({exc})") from None
        if not isinstance(value, kind):
            raise self.fail(self.label(g, key), f"holds {type(value).__name__} "
                            f"{_short(text)}, expected a JSON {kind.__name__}")
        return value

    def integer(self, g: Group, key: str, lo: int, hi: int = INT64_LIMIT) -> int:
        value = self.attr(g, key)
        if not _is_int(value):
            raise self.fail(self.label(g, key), f"is {_short(value)}, expected an integer")
        if not lo <= int(value) <= hi:
            raise self.fail(self.label(g, key), f"is {int(value)}, allowed {lo}..{hi}")
        return int(value)

    def number(self, g: Group, key: str, lo: float | None = None, strict: bool = False) -> float:
        value = self.attr(g, key)
        if not _is_number(value) or not math.isfinite(float(value)):
            raise self.fail(self.label(g, key), f"is {_short(value)}, expected a finite number")
        value = float(value)
        if lo is not None and (value <= lo if strict else value < lo):
            raise self.fail(self.label(g, key), f"is {value!r}, it must be "
                            f"{'>' if strict else '>='} {lo:g}")
        return value

    def flag(self, g: Group, key: str) -> bool:
        value = self.attr(g, key)
        if isinstance(value, (bool, np.bool_)) or (_is_int(value) and int(value) in (0, 1)):
            return bool(value)
        raise self.fail(self.label(g, key), f"is {_short(value)}, expected true or false")


def _short(value) -> str:
    text = repr(value.item() if isinstance(value, np.generic) else value)
    return text if len(text) <= 60 else text[:57] + "..."


def check(root: Group, name: str) -> SimpleNamespace:
    """The restart's content, validated; raises InputError for the first problem found."""
    c = _Check(name)
    r = SimpleNamespace()
    _top(c, root, r)
    _box(c, c.group(root, "box"), r)
    _particles(c, c.group(root, "particles"), r)
    _materials(c, c.group(root, "materials"), r)
    _neighbor(c, c.group(root, "neighbor"), r)
    if "fixes" in root.data or "fixes" in root.other:
        raise c.fail("fixes", "is not a group")
    r.fixes = _fixes(c, root.groups["fixes"]) if "fixes" in root.groups else {}
    return r


def _top(c: _Check, g: Group, r) -> None:
    from ..contact.model import parse_model
    from ..core.units import UNIT_SYSTEMS
    r.units = c.text(g, "units")
    if r.units not in UNIT_SYSTEMS:
        raise c.fail(c.label(g, "units"), f"is {_short(r.units)}; allowed: "
                     + ", ".join(UNIT_SYSTEMS))
    r.ntypes = c.integer(g, "ntypes", 1, INT32_MAX)
    r.step = c.integer(g, "step", 0)
    r.time = c.number(g, "time")
    r.dt = c.number(g, "dt", 0.0, strict=True)
    r.soft_particles = c.flag(g, "soft_particles")
    r.coarse_graining = None
    if "coarse_graining" in g.attrs:
        cg = c.json(g, "coarse_graining", list)
        ok = (len(cg) == 4 and all(_is_number(v) and math.isfinite(v) and v > 0 for v in cg[:2])
              and cg[2] in (1, 2) and not isinstance(cg[2], bool)
              and cg[3] in ("error", "warn", "off"))
        if not ok:
            raise c.fail(c.label(g, "coarse_graining"), f"is {_short(cg)}, expected [factor > 0, "
                         "factor > 0, 1 or 2, error|warn|off]")
        r.coarse_graining = (float(cg[0]), float(cg[1]), int(cg[2]), cg[3])
    groups = c.json(g, "groups", dict)
    bits = list(groups.values())
    if (groups.get("all") != 1 or len(groups) > 32
            or any(not _is_int(b) or b <= 0 or b & (b - 1) or b >= 2 ** 32 for b in bits)
            or len(set(bits)) != len(bits)):
        raise c.fail(c.label(g, "groups"), f"is {_short(groups)}, expected up to 32 group "
                     "names with distinct bits, 'all' being 1")
    r.groups = groups
    r.pair_model = None
    text = c.text(g, "pair_model")
    if text:
        try:
            r.pair_model = parse_model(text)
        except JkrdemError as err:
            raise c.fail(c.label(g, "pair_model"), f"is {_short(text)}: {err}") from None
    r.fingerprint = c.text(g, "resume_fingerprint")


def _box(c: _Check, g: Group, r) -> None:
    from ..core.box import BOUNDARY_STYLES
    for key in ("lo", "hi", "initial_lo", "initial_hi"):
        value = c.array(g, key, "f", shape=(3,)).astype(np.float64)
        c.finite(value, g.where(key))
        setattr(r, f"box_{key}", value)
    for lo, hi in (("lo", "hi"), ("initial_lo", "initial_hi")):
        a, b = getattr(r, f"box_{lo}"), getattr(r, f"box_{hi}")
        if not np.all(np.isfinite(b - a) & (b > a)):
            raise c.fail(f"box/{hi}", f"{b.tolist()} does not exceed box/{lo} {a.tolist()}")
    boundary = c.text(g, "boundary")
    if len(boundary) != 3 or any(s not in BOUNDARY_STYLES for s in boundary):
        raise c.fail(c.label(g, "boundary"), f"is {_short(boundary)}, expected 3 of "
                     + "".join(BOUNDARY_STYLES))
    r.boundary = tuple(boundary)


def _particles(c: _Check, g: Group, r) -> None:
    names = c.json(g, "fields", list)
    if (any(not isinstance(n, str) for n in names) or len(set(names)) != len(names)):
        raise c.fail(c.label(g, "fields"), f"is {_short(names)}, expected distinct names")
    missing = [n for n in CORE_FIELDS if n not in names]
    if missing:
        raise c.fail(c.label(g, "fields"), f"lacks {', '.join(missing)}")
    labels = {n: f"particles/f{k} ({n})" for k, n in enumerate(names)}
    raw = {}
    for k, name in enumerate(names):
        spec = CORE_FIELDS.get(name)
        kinds = ("iu" if spec[1] in (np.int64, np.int32) else "f") if spec else "fiub"
        value = c.array(g, f"f{k}", kinds, label=labels[name])
        if value.ndim == 0 or (spec and value.shape[1:] != spec[0]):
            want = f"(n,{''.join(f' {d}' for d in spec[0])})" if spec else "(n, ...)"
            raise c.fail(labels[name], f"has shape {value.shape}, expected {want}")
        raw[name] = value
    n = raw["id"].shape[0]
    for name, value in raw.items():
        if value.shape[0] != n:
            raise c.fail(labels[name], f"has {value.shape[0]} rows for {n} particles "
                         "(particles/f0 holds the ids)")
    ids = raw["id"]
    c.within(ids, labels["id"], 1, INT64_LIMIT, "id")
    ids = ids.astype(np.int64)
    in_order = np.sort(ids)
    twice = np.flatnonzero(in_order[1:] == in_order[:-1])
    if twice.size:
        raise c.fail(labels["id"], f"holds id {int(in_order[twice[0]])} twice")
    c.within(raw["type"], labels["type"], 1, r.ntypes, "type", ids)
    for name in ("mask", "image"):
        c.within(raw[name], labels[name], -INT32_MAX - 1, INT32_MAX, "value", ids)
    data = {}
    for name, value in raw.items():
        spec = CORE_FIELDS.get(name)
        data[name] = value.astype(spec[1]) if spec else value.copy()
    for name in ("radius", "density", "mass"):
        c.positive(data[name], labels[name], ids)
    for name, value in data.items():
        if value.dtype.kind == "f":
            c.finite(value, labels[name], ids)
    # the mass is never set on its own (ParticleState.update_mass): a mass that does not follow
    # from radius and density means one of the three was damaged
    with np.errstate(over="ignore", invalid="ignore"):
        expected = data["density"] * (4.0 / 3.0) * np.pi * data["radius"] ** 3
        off = ~(np.abs(data["mass"] - expected) <= 1e-12 * expected)
    if off.any():
        k = int(np.flatnonzero(off)[0])
        raise c.fail(labels["mass"], f"of particle id {int(ids[k])} is {float(data['mass'][k])!r}"
                     f", but its radius and density give {float(expected[k])!r}")
    length = r.box_hi - r.box_lo
    big = data["radius"] > length.max()
    if big.any():
        k = int(np.flatnonzero(big)[0])
        raise c.fail(labels["radius"], f"of particle id {int(ids[k])} is "
                     f"{float(data['radius'][k])!r}, larger than the box")
    # exactly coincident particles have no contact normal (a division by zero in the kernels)
    x = data["x"]
    rows = np.lexsort(x.T[::-1])
    same = np.flatnonzero((x[rows[1:]] == x[rows[:-1]]).all(axis=1))
    if same.size:
        a, b = sorted((int(ids[rows[same[0]]]), int(ids[rows[same[0] + 1]])))
        raise c.fail(labels["x"], f"puts particles id {a} and id {b} at the same point")
    # a particle far outside the box would overflow the periodic wrap and the cell numbers;
    # one that moves more than a box length per step cannot be followed by the neighbour list
    v = data["v"]
    outside = (x < r.box_lo - length) | (x > r.box_hi + length)
    if outside.any():
        k, ax = np.argwhere(outside)[0]
        raise c.fail(labels["x"], f"of particle id {int(ids[k])} is {float(x[k, ax])!r} along "
                     f"{'xyz'[ax]}, more than a box length outside the box "
                     f"[{r.box_lo[ax]:g}, {r.box_hi[ax]:g}]")
    with np.errstate(over="ignore"):
        kick = np.abs(data["f"]) / data["mass"][:, None] * r.dt * r.dt
    for name, step in (("v", np.abs(v) * r.dt), ("f", kick)):
        fast = ~(step <= length)
        if fast.any():
            k, ax = np.argwhere(fast)[0]
            raise c.fail(labels[name], f"of particle id {int(ids[k])} is "
                         f"{float(data[name][k, ax])!r} along {'xyz'[ax]}: it would move the "
                         "particle more than a box length in one time step")
    if n:
        edge = 2.0 * float(data["radius"].min())
        cells = math.prod(float(k) + 1.0 for k in np.floor(length / edge))
        if not cells <= MAX_GRID_CELLS:
            raise c.fail("box/hi", f"spans {cells:.3g} cells of the smallest particle "
                         f"diameter {edge:g}: too many for the neighbour grid")
    r.next_id = c.integer(g, "next_id", int(ids.max()) + 1 if n else 1)
    r.fields = names
    r.particles = data
    r.n = n


def _materials(c: _Check, g: Group, r) -> None:
    from ..core.materials import PROPERTIES, Materials
    from ..core.units import get_units
    scratch = Materials(get_units(r.units), soft_particles=r.soft_particles)
    for name, value in g.data.items():
        label = f"materials/{name}"
        if name not in PROPERTIES:
            raise c.fail(label, "is no material property jkrdem knows")
        kind = PROPERTIES[name]
        value = c.array(g, name, "fiu", ndim={"peratomtypepair": 2}.get(kind, 1))
        if kind != "scalar" and value.shape[0] != r.ntypes:
            raise c.fail(label, f"has shape {value.shape} for {r.ntypes} atom type(s)")
        try:
            scratch.set(name, kind, value.astype(np.float64))
        except JkrdemError as err:
            raise c.fail(label, f"is refused: {err}") from None
    if g.groups or g.other:
        key = next(iter({**g.groups, **g.other}))
        raise c.fail(f"materials/{key}", "is not a dataset")
    r.materials = scratch._values


def _neighbor(c: _Check, g: Group, r) -> None:
    from ..contact import registry
    from ..contact.history import BASE_LEN, HIST_LEN
    from ..neighbor.collections import CollectionSpec
    # the widest row any registered sub-model declares (a new cohesion model may exceed bonds')
    HIST_LEN = max([HIST_LEN] + [d.row_length for d in registry.all_models()])  # noqa: N806
    r.nl_scalars = {}
    for key, (kind, lo) in NEIGHBOR_SCALARS.items():
        if key == "skin" or key in g.attrs:
            r.nl_scalars[key] = (c.number(g, key, lo) if kind == "float" else
                                 c.integer(g, key, lo) if kind == "int" else c.flag(g, key))
    r.nl_style, r.nl_collections = None, None
    if "collections" in g.attrs:
        spec = c.json(g, "collections", list)
        label = c.label(g, "collections")
        if (len(spec) != 4 or spec[0] not in ("bin", "multi")
                or spec[1] not in ("auto", "interval", "type")
                or not isinstance(spec[2], list) or not isinstance(spec[3], list)):
            raise c.fail(label, f"is {_short(spec)}, expected [bin|multi, auto|interval|type, "
                         "bounds, type sets]")
        style, mode, bounds, sets = spec
        try:
            if mode == "interval":
                if any(not _is_number(b) for b in bounds):
                    raise InputError("the bounds must be numbers")
                made = CollectionSpec.interval(bounds)
            elif mode == "type":
                if any(not isinstance(s, list) or not all(_is_int(t) and 1 <= t <= r.ntypes
                                                          for t in s) for s in sets):
                    raise InputError(f"the type sets must list types 1..{r.ntypes}")
                made = CollectionSpec.types(sets)
            elif bounds or sets:
                raise InputError("auto takes no bounds or type sets")
            else:
                made = CollectionSpec()
        except JkrdemError as err:
            raise c.fail(label, f"is {_short(spec)}: {err.message}") from None
        r.nl_style, r.nl_collections = style, made
    start = c.array(g, "start", "iu", ndim=1)
    if start.shape[0] < 1:
        raise c.fail("neighbor/start", "is empty, expected one offset per particle and one")
    rows = start.shape[0] - 1
    j = c.array(g, "j", "iu", ndim=1)
    c.within(start[:1], "neighbor/start", 0, 0, "first offset")
    c.within(start, "neighbor/start", 0, j.shape[0], "offset")
    if np.any(np.diff(start.astype(np.int64)) < 0):
        k = int(np.flatnonzero(np.diff(start.astype(np.int64)) < 0)[0])
        raise c.fail("neighbor/start", f"decreases at row {k} ({int(start[k])} then "
                     f"{int(start[k + 1])})")
    if int(start[-1]) != j.shape[0]:
        raise c.fail("neighbor/start", f"ends at {int(start[-1])}, but neighbor/j holds "
                     f"{j.shape[0]} entries")
    c.within(j, "neighbor/j", 0, rows - 1, "index")
    owner = np.repeat(np.arange(rows), np.diff(start.astype(np.int64)))
    if np.any(j == owner):
        k = int(np.flatnonzero(j == owner)[0])
        raise c.fail("neighbor/j", f"lists particle row {int(owner[k])} as its own neighbour")
    npairs = j.shape[0]
    image = c.array(g, "image", "iu", shape=(npairs,))
    c.within(image, "neighbor/image", 0, 26, "image code")
    hist = c.array(g, "hist", "f", ndim=2)
    if hist.shape[0] != npairs or not BASE_LEN <= hist.shape[1] <= HIST_LEN:
        raise c.fail("neighbor/hist", f"has shape {hist.shape}, expected ({npairs}, "
                     f"{BASE_LEN}..{HIST_LEN}) (one row per neighbor/j entry)")
    c.finite(hist, "neighbor/hist")
    arrays = {"start": start.astype(np.int64), "j": j.astype(np.int32),
              "image": image.astype(np.int8), "hist": hist.astype(np.float64)}
    for key, shape in (("shifts", (27, 3)), ("x_ref", (rows, 3))):
        if key in g.data:
            arrays[key] = c.array(g, key, "f", shape=shape).astype(np.float64)
            c.finite(arrays[key], f"neighbor/{key}")
    if "saved_ids" in g.data:
        # files of a list never built hold an empty float array here
        saved = c.array(g, "saved_ids", "iu" if g.data["saved_ids"].size else "fiu", ndim=1)
        if saved.shape[0] not in (rows, 0):
            raise c.fail("neighbor/saved_ids", f"has {saved.shape[0]} ids for a list of "
                         f"{rows} rows")
        c.within(saved, "neighbor/saved_ids", 1, INT64_LIMIT, "id")
        arrays["_saved_ids"] = saved.astype(np.int64)
    if "cell_factor" in g.data:
        factor = c.array(g, "cell_factor", "f", ndim=1).astype(np.float64)
        if not np.all(np.isfinite(factor) & (factor >= 0.5) & (factor <= 1024.0)):
            raise c.fail("neighbor/cell_factor", f"is {_short(factor.tolist())}, allowed "
                         "0.5..1024")
        arrays["_cell_factor"] = factor
    r.nl_arrays = arrays
    r.nl_rows = rows
    r.nl_layout_current = c.flag(g, "layout_current") if "layout_current" in g.attrs else True
    # particles are only ever appended, so a list made before an insertion has fewer rows;
    # its history is then carried over by the ids saved with it at the first build
    if rows > r.n:
        raise c.fail("neighbor/start", f"lists {rows} particles, the file holds {r.n}")
    if npairs and arrays.get("_saved_ids", np.zeros(0)).shape[0] != rows:
        raise c.fail("neighbor/saved_ids", f"is missing or does not name the {rows} rows of "
                     "the list")


def _fixes(c: _Check, g: Group) -> dict:
    if g.data or g.other:
        key = next(iter({**g.data, **g.other}))
        raise c.fail(f"fixes/{key}", "is not a group")
    out = {}
    for key, fg in g.groups.items():
        style = c.text(fg, "style")
        state = c.json(fg, "plain", dict)
        for name in fg.data:
            value = c.array(fg, name, "fiub")
            if value.dtype.kind == "f":
                c.finite(value, fg.where(name))
            state[name] = value
        if fg.groups or fg.other:
            raise c.fail(fg.where(next(iter({**fg.groups, **fg.other}))), "is not a dataset")
        for name in FIX_STATE_KEYS.get(style, ()):
            if name not in state:
                raise c.fail(f"fixes/{key}", f"({style}) lacks its '{name}'")
        for name, value in state.items():
            problem = _fix_value(name, value, state)
            if problem:
                raise c.fail(f"fixes/{key}", f"({style}) '{name}' {problem}")
        out[key.replace("|", "/")] = (style, state)
    return out


def _fix_value(name: str, value, state: dict) -> str | None:
    """What is wrong with one entry of a fix's stored state, or None (unknown keys pass)."""
    def count(v):
        return _is_int(v) and 0 <= v < INT64_LIMIT

    def finite(v, allow_inf=False):
        return _is_number(v) and (math.isfinite(v) or (allow_inf and v == math.inf))
    if name == "rng":
        try:
            if not isinstance(value, dict):
                raise TypeError
            np.random.PCG64().state = value
        except (TypeError, ValueError, KeyError, OverflowError):
            return f"is {_short(value)}, not the state of a PCG64 random stream"
        return None
    rules = {
        "next": (lambda v: v is None or (_is_int(v) and abs(v) < INT64_LIMIT), "an integer"),
        "ninserted": (count, "a count"), "missed": (count, "a count"),
        "mass_inserted": (lambda v: finite(v) and v >= 0, "a finite mass >= 0"),
        "carry": (finite, "a finite number"),
        "ntotal": (lambda v: v is None or (finite(v, True) and v >= 0), "a number >= 0"),
        "per": (lambda v: v is None or finite(v), "a finite number"),
        "stream": (lambda v: v is None or (isinstance(v, list) and len(v) == 2
                                           and _is_int(v[0]) and abs(v[0]) < INT64_LIMIT
                                           and finite(v[1])), "[step, time]"),
        "release_until": (lambda v: _is_int(v) and abs(v) < INT64_LIMIT, "an integer"),
        "elapsed": (finite, "a finite number"),
    }
    if name in rules:
        ok, what = rules[name]
        return None if ok(value) else f"is {_short(value)}, expected {what}"
    if name in ("vertices", "triangle_force", "triangle_torque"):
        vertices = state.get("vertices")
        if not isinstance(vertices, np.ndarray) or vertices.ndim != 3 or \
                vertices.shape[1:] != (3, 3) or vertices.dtype.kind != "f":
            return "expected triangles of shape (m, 3, 3) in 'vertices'"
        want = vertices.shape if name == "vertices" else (vertices.shape[0], 3)
        if not isinstance(value, np.ndarray) or value.shape != want or value.dtype.kind != "f":
            got = value.shape if isinstance(value, np.ndarray) else type(value).__name__
            return f"has shape {got}, expected {want}"
    return None
