"""Build the agglomerate of in.agglomerate: a random dense ball of equal JKR spheres.

    python make_agglomerate.py [--particles 400] [--seed 1]   -> agglomerate.data

The spheres (radius 0.5 mm) start at random, without overlap, in a ball at a solid fraction of
0.2 and are pulled together by a central acceleration of 20 m/s^2 (velocity kicks towards the
centre every 10 steps, through the Python API) while weakly adhesive JKR contacts with low
friction let them pack densely; then the pull stops and the velocities are zeroed repeatedly
until the ball rests. The positions (centred on the origin) go to a LAMMPS data file that
in.agglomerate reads; the bonds are made there, between centres closer than 1.05 diameters.
"""
from __future__ import annotations

import argparse

import numpy as np

import jkrdem

R = 0.5e-3
RHO = 2500.0


def random_ball(n: int, phi: float, rng) -> np.ndarray:
    big = R * (n / phi) ** (1 / 3)
    x = np.zeros((0, 3))
    while len(x) < n:
        p = rng.uniform(-big, big, 3)
        if np.linalg.norm(p) > big - R:
            continue
        if len(x) and np.min(np.sum((x - p) ** 2, axis=1)) < (2.02 * R) ** 2:
            continue
        x = np.vstack([x, p])
    return x


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=400)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="agglomerate.data")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    x = random_ball(args.particles, 0.2, rng)
    half = 0.05
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.create_box((-half,) * 3, (half,) * 3, ntypes=1, boundary=("f", "f", "f"))
    sim.add_particles(x, radius=R, density=RHO)
    sim.set_property("youngsModulus", "peratomtype", [1e8])
    sim.set_property("poissonsRatio", "peratomtype", [0.25])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[0.2]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[0.05]])
    sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[0.02]])
    sim.set_pair_model("model jkr tangential history")
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.set_neighbor(0.2 * R)
    sim.dt = 2.5e-6
    s = sim.state
    g, every = 20.0, 10
    for _ in range(1200):                      # 30 ms of central pull
        d = -s.x
        s.v += g * every * sim.dt * d / np.linalg.norm(d, axis=1)[:, None]
        sim.run(every, progress=False)
    for _ in range(200):                       # 5 ms of rest: kinetic damping
        s.v[:] = 0.0
        s.omega[:] = 0.0
        sim.run(every, progress=False)
    x = sim.extract("x")
    x -= x.mean(axis=0)
    rad = np.linalg.norm(x, axis=1)
    ball = np.quantile(rad, 0.9) + R
    stats = sim.contact_stats()
    phi = np.sum(rad < ball - 3 * R) * (R / (ball - 3 * R)) ** 3
    ids = np.arange(1, len(x) + 1)
    with open(args.out, "w") as f:
        f.write(f"LAMMPS data file: agglomerate of {len(x)} JKR spheres r = {R:g} m "
                f"(make_agglomerate.py --seed {args.seed})\n\n")
        f.write(f"{len(x)} atoms\n1 atom types\n\n")
        f.writelines(f"{-half:g} {half:g} {ax}lo {ax}hi\n" for ax in "xyz")
        f.write("\nAtoms # sphere\n\n")
        f.writelines(f"{i} 1 {2 * R:.17g} {RHO:g} {p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n" for i, p in zip(ids, x))
    print(f"{len(x)} spheres, ball radius {ball * 1e3:.2f} mm, inner solid fraction {phi:.3f}, "
          f"mean coordination {stats['coordination']:.2f} -> {args.out}")


if __name__ == "__main__":
    main()
