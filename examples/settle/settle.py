"""Main example: a few thousand cohesive (JKR) spheres settle onto a frictional floor.

    python examples/settle/settle.py [--particles 3000] [--steps 12000] [--quiet]

Material as in the jkr-bed benchmark (1 mm glass-like spheres made soft: E = 10 MPa, surface
energy 0.05 J/m²). At the end it prints the packing fraction of the bed, the mean coordination
number and how many contacts are held in the adhesive neck (overlap < 0, flag still set).
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np

import jkrdem

RADIUS = 0.001
DENSITY = 2500.0
SPACING = 2.2 * RADIUS


def build(n_particles: int, seed: int, quiet: bool) -> jkrdem.Simulation:
    side = 14   # lattice cells per horizontal direction
    layers = math.ceil(n_particles / side ** 2)
    length = side * SPACING
    sim = jkrdem.Simulation(units="si", quiet=quiet)
    sim.create_box((0, 0, 0), (length, length, (layers + 3) * SPACING), ntypes=1,
                   boundary=("p", "p", "f"))
    rng = np.random.default_rng(seed)
    grid = np.stack(np.meshgrid(np.arange(side), np.arange(side), np.arange(layers),
                                indexing="ij"), axis=-1).reshape(-1, 3)[:n_particles]
    x = (grid + 0.5) * SPACING + rng.uniform(-0.1, 0.1, size=grid.shape) * RADIUS
    sim.add_particles(x, radius=RADIUS, density=DENSITY)
    sim.set_property("youngsModulus", "peratomtype", [1e7])
    sim.set_property("poissonsRatio", "peratomtype", [0.25])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[0.5]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[0.5]])
    sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[0.05]])
    model = "model jkr/general tangential history settings breakAt critical"
    sim.set_pair_model(model)
    sim.add_fix(jkrdem.PlaneWall("floor", model, "zplane", 0.0, material_type=1))
    sim.add_fix(jkrdem.NVESphere("integrate"))
    sim.add_fix(jkrdem.Gravity("gravity", 9.81, (0, 0, -1)))
    sim.set_neighbor(0.2 * RADIUS)
    sim.dt = 1.712273e-5     # 20% of the Rayleigh time
    return sim


def report(sim: jkrdem.Simulation) -> dict:
    z = sim.extract("x")[:, 2]
    r = sim.extract("radius")
    top = np.quantile(z, 0.95)
    lo, hi = 2 * RADIUS, top - 2 * RADIUS     # away from the floor and the loose surface
    inside = (z > lo) & (z < hi)
    area = sim.box.length[0] * sim.box.length[1]
    packing = float(np.sum(4.0 / 3.0 * np.pi * r[inside] ** 3) / (area * (hi - lo)))
    stats = sim.contact_stats()
    return {"packing_fraction": packing, "coordination": stats["coordination"],
            "contacts": stats["contacts"], "neck_contacts": stats["neck_contacts"]}


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--particles", type=int, default=3000)
    p.add_argument("--steps", type=int, default=12000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    sim = build(args.particles, args.seed, args.quiet)
    sim.run(0)
    start = time.perf_counter()
    sim.run(args.steps)
    wall = time.perf_counter() - start
    result = report(sim)
    result["particle_steps_per_s"] = sim.state.n * args.steps / wall
    print(f"{sim.state.n} particles, {args.steps} steps in {wall:.1f} s "
          f"({result['particle_steps_per_s']:.3g} particle-steps/s)")
    print(f"packing fraction      {result['packing_fraction']:.3f}")
    print(f"mean coordination     {result['coordination']:.2f}")
    print(f"contacts              {result['contacts']}")
    print(f"contacts in the neck  {result['neck_contacts']}")
    return result


if __name__ == "__main__":
    main()
