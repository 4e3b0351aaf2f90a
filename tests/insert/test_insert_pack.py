"""insert/pack: reaches the requested count or volume fraction without overlaps (all pairs
checked by brute force), keeps whole spheres in the region with all_in, counts what is there
already, and is reproducible for a seed."""
import numpy as np
import pytest

from insert_helpers import box_sim, commands, count_overlaps
from jkrdem.insert.geometry import inside

TEMPLATES = """
    fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0005
    fix pts2 all particletemplate/sphere 15485867 atom_type 2 density constant 2500 radius gaussian number 0.0004 0.00004
    fix pdd all particledistribution/discrete 49979687 2 pts1 0.5 pts2 0.5
"""


def packed(target: str, seed=32452843, extra="", boundary="p p f", maxattempt=200):
    sim = box_sim(boundary=boundary)
    commands(sim, "region ins block 0 0.02 0 0.02 0 0.02 units box\n" + TEMPLATES)
    commands(sim, f"fix ins all insert/pack seed {seed} distributiontemplate pdd maxattempt {maxattempt} "
                  f"all_in yes {extra} {target} region ins")
    sim.run(1)
    return sim


def test_particles_in_region_reached_without_overlaps():
    sim = packed("particles_in_region 2500")
    s = sim.state
    assert s.n == 2500
    assert count_overlaps(s.x, s.radius, sim.box) == 0
    assert inside(sim.regions["ins"], s.x, s.radius).all()     # all_in: whole spheres
    assert set(np.unique(s.type)) == {1, 2}


def test_volume_fraction_reached_within_one_particle():
    """φ = 0.25 of the 8e-6 m³ region: the count is (φV − V_held)/V̄ rounded at random, so the
    result is off by at most one mean particle volume plus the spread of the drawn sizes
    (checked at 3 standard deviations of the sum of volumes). Random sequential placement
    with 200 tries per particle leaves ~0.3 % of them without room at this fraction (the
    summary line says how many); with 2000 tries every particle finds one."""
    sim = packed("volumefraction_region 0.25", maxattempt=2000)
    s = sim.state
    vol = 4 / 3 * np.pi * s.radius ** 3
    phi = vol.sum() / 8e-6
    assert count_overlaps(s.x, s.radius, sim.box) == 0
    assert not any("found no room" in m for m in sim.messages)
    tol = (vol.mean() + 3 * vol.std() * np.sqrt(s.n)) / 8e-6
    assert abs(phi - 0.25) < tol, (phi, tol)
    assert tol < 0.005


def test_existing_particles_count_and_are_not_overlapped():
    sim = box_sim()
    commands(sim, "region ins block 0 0.02 0 0.02 0 0.02 units box\n" + TEMPLATES)
    g = (np.arange(5) + 0.5) * 0.004
    grid = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)   # 125 in the region
    sim.add_particles(grid, radius=0.0015, density=2500.0)
    commands(sim, "fix ins all insert/pack seed 32452843 distributiontemplate pdd "
                  "particles_in_region 1000 region ins")
    sim.run(1)
    s = sim.state
    assert s.n == 1000                              # 875 inserted next to the 125 there
    assert count_overlaps(s.x, s.radius, sim.box) == 0


def test_same_seed_same_packing_other_seed_another():
    a = packed("particles_in_region 800").extract("x")
    b = packed("particles_in_region 800").extract("x")
    c = packed("particles_in_region 800", seed=86028121).extract("x")
    assert np.array_equal(a, b)
    assert a.shape == c.shape and not np.allclose(a, c)


def test_insert_every_refills_the_region_and_velocity_is_set():
    """Particles leave the thin region at 10 m/s; every 10 steps it is topped up to 50."""
    sim = box_sim(boundary="p p m")
    commands(sim, f"""
        region ins block 0 0.02 0 0.02 0.030 0.032 units box
        {TEMPLATES}
        fix ins all insert/pack seed 32452843 distributiontemplate pdd insert_every 10 vel constant 0 0 -10 omega constant 0 0 5 particles_in_region 50 region ins
        fix nve all nve/sphere
        timestep 1e-5
    """)
    region = sim.regions["ins"]
    sim.run(1)
    assert sim.state.n == 50
    assert np.all(sim.state.v == [0, 0, -10]) and np.all(sim.state.omega == [0, 0, 5])
    for k in range(3):
        sim.run(10)                     # steps 2..11: the last one inserts again
        assert inside(region, sim.state.x, None).sum() == 50     # topped up after the drift
    assert sim.state.n > 50
    assert sim.fixes["ins"].next_insertion == sim.step + 10


def test_run_summary_line():
    sim = packed("particles_in_region 100")
    sim.run(0)                     # logs the summary of the run before if no end-of-run hook did
    lines = [m for m in sim.messages if m.startswith("ins: inserted")]
    assert lines == ["ins: inserted 100 particles in 1 insertion step (total 100; target "
                     "particles_in_region 100)"]


@pytest.mark.parametrize("verbose, count", [("yes", 1), ("no", 0)])
def test_verbose_logs_each_insertion_step(verbose, count):
    sim = packed("particles_in_region 100", extra=f"verbose {verbose}")
    assert sum(m.startswith("ins: step 1: inserted 100 particles") for m in sim.messages) == count


def test_overlapcheck_no_overlaps_and_the_checker_sees_it():
    """Without the check particles land anywhere: the brute-force counter must find overlaps
    (so its zero above means something)."""
    sim = packed("particles_in_region 2500", extra="overlapcheck no")
    assert sim.state.n == 2500
    assert count_overlaps(sim.state.x, sim.state.radius, sim.box) > 100
