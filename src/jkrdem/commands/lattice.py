"""Filling space with particles the LAMMPS way: ``lattice sc a``, ``create_atoms T box|region
R``, ``displace_atoms G random dx dy dz seed``, and ``read_data file``."""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError, unknown
from .args import check_particle_count, expect, integer, number, options
from .defaults import DEFAULT_DENSITY, DEFAULT_DIAMETER

LATTICE_STYLES = ("sc", "none")


class Lattice:
    def __init__(self, spacing: float, origin=(0.0, 0.0, 0.0)):
        self.spacing = spacing
        self.origin = np.asarray(origin, dtype=np.float64)

    def _range(self, lo, hi):
        a = self.spacing
        with np.errstate(over="ignore", invalid="ignore"):
            return (np.ceil((lo - self.origin * a) / a - 1e-12),
                    np.ceil((hi - self.origin * a) / a - 1e-12))

    def count(self, lo: np.ndarray, hi: np.ndarray) -> float:
        """Points of the grid :meth:`points` builds (a float: it may be far beyond int64)."""
        first, last = self._range(lo, hi)
        n = np.prod(np.maximum(last - first, 0.0))
        return float(n) if np.isfinite(n) else math.inf

    def points(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Lattice points p with lo <= p < hi."""
        a = self.spacing
        first, last = (v.astype(np.int64) for v in self._range(lo, hi))
        axes = [(np.arange(f, l) + o) * a for f, l, o in zip(first, last, self.origin)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        return grid[np.all((grid >= lo) & (grid < hi), axis=1)]


def cmd_lattice(runner, args):
    expect(args, (1, None), "lattice sc spacing [origin x y z]")
    style = args[0]
    if style not in LATTICE_STYLES:
        raise unknown("lattice style", style, LATTICE_STYLES)
    if style == "none":
        runner.lattice = None
        return
    expect(args, (2, None), "lattice sc spacing [origin x y z]")
    spacing = number(args[1], "the lattice spacing")
    if spacing <= 0:
        raise InputError(f"lattice spacing must be positive, got {spacing:g}", token=args[1])
    origin = (0.0, 0.0, 0.0)
    rest = args[2:]
    while rest:
        if rest[0] != "origin":
            raise unknown("lattice keyword", rest[0], ("origin",))
        expect(rest, (4, None), "lattice sc spacing origin x y z")
        origin = tuple(number(t, "a lattice origin fraction") for t in rest[1:4])
        if any(not 0.0 <= o < 1.0 for o in origin):
            raise InputError("lattice origin fractions must be in [0, 1)", token=rest[1])
        rest = rest[4:]
    runner.lattice = Lattice(spacing, origin)


def create_on_lattice(runner, args) -> None:
    """``create_atoms T box`` / ``create_atoms T region R``: one particle per lattice point."""
    sim = runner.sim
    lattice = getattr(runner, "lattice", None)
    if lattice is None:
        raise InputError(f"create_atoms {args[1]} needs a lattice: define one with "
                         "'lattice sc spacing' first", token=args[1])
    if sim.box is None:
        raise InputError("create the box before create_atoms", token=args[1])
    t = integer(args[0], "the atom type T")
    where = "the box" if args[1] == "box" else f"region {args[2] if len(args) > 2 else ''}"
    what = f"the lattice sc {lattice.spacing:g} over {where}"
    if args[1] == "box":
        check_particle_count(lattice.count(sim.box.lo, sim.box.hi), what, args[1])
        points = lattice.points(sim.box.lo, sim.box.hi)
        rest = args[2:]
    else:
        expect(args, (3, None), "create_atoms T region regionID")
        if args[2] not in sim.regions:
            raise unknown("region", args[2], sim.regions)
        region = sim.regions[args[2]]
        lo, hi = region.bounds()
        lo, hi = np.maximum(lo, sim.box.lo), np.minimum(hi, sim.box.hi)
        check_particle_count(lattice.count(lo, hi), what, args[2])
        points = lattice.points(lo, hi)
        points = points[region.contains(points)]
        rest = args[3:]
    options(runner, "create_atoms", rest, ("units",), lengths=False)
    if len(points):
        sim.add_particles(points, 0.5 * DEFAULT_DIAMETER, DEFAULT_DENSITY, type=t)
    sim.log(f"created {len(points)} particles on the lattice")


def cmd_displace_atoms(runner, args):
    usage = "displace_atoms GROUP random dx dy dz seed [units box]"
    expect(args, (2, None), usage)
    sim = runner.sim
    rows = sim.group_rows(args[0])
    if args[1] != "random":
        raise InputError(f"displace_atoms style '{args[1]}' is not available yet",
                         token=args[1], allowed=["random"])
    expect(args, (6, None), usage)
    amplitude = np.array([number(t, "a displacement amplitude") for t in args[2:5]])
    seed = integer(args[5], "the random seed")
    if seed <= 0:
        raise InputError(f"seed must be a positive integer, got {seed}", token=args[5])
    options(runner, "displace_atoms", args[6:], ("units",))
    rng = np.random.default_rng(seed)
    sim.state.x[rows] += rng.uniform(-1.0, 1.0, size=(rows.size, 3)) * amplitude


def cmd_read_data(runner, args):
    expect(args, 1, "read_data file")
    from ..io.lammps_data import read_sphere_data
    sim = runner.sim
    data = read_sphere_data(args[0])
    sim.create_box(data.lo, data.hi, data.ntypes)
    sim.state.add(data.x, data.radius, data.density, type=data.type, v=data.v, omega=data.omega,
                  ids=data.id)
    sim.state.image[:] = data.image
    sim.log(f"read {data.id.size} particles from {args[0]}")
