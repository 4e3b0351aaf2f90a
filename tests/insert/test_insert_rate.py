"""insert/rate/region: a particle rate into a region, the fractional part carried so after k
insertion steps exactly floor(k · rate · insert_every · Δt) particles are in, until the total."""
import numpy as np
import pytest

from insert_helpers import box_sim, commands, count_overlaps
from jkrdem import InputError
from jkrdem.insert.geometry import inside

SETUP = """
    timestep 1e-5
    region ins cylinder z 0.01 0.01 0.008 0.01 0.03 units box
    fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius gaussian number 0.0005 0.00005
    fix pdd all particledistribution/discrete 15485867 1 pts 1.0
"""


def rate_sim(words):
    sim = box_sim(boundary="f f f", hi=(0.02, 0.02, 0.04))
    commands(sim, SETUP + f"fix ins all insert/rate/region seed 32452843 distributiontemplate pdd "
                          f"{words} region ins\nfix nve all nve/sphere")
    return sim


def test_counts_follow_the_rate_and_stop_at_the_total():
    """2345 particles/s · 100 steps · 1e-5 s = 2.345 per insertion step (steps 1, 101, ...)."""
    sim = rate_sim("nparticles 20 particlerate 2345 insert_every 100 all_in yes")
    counts = []
    sim.run(1)
    counts.append(sim.state.n)
    for _ in range(9):
        sim.run(100)
        counts.append(sim.state.n)
    due = [min(int(np.floor(2.345 * k + 1e-9)), 20) for k in range(1, 11)]
    assert counts == due == [2, 4, 7, 9, 11, 14, 16, 18, 20, 20]
    assert sim.fixes["ins"].next_insertion == -1
    assert inside(sim.regions["ins"], sim.state.x, sim.state.radius).all()
    assert count_overlaps(sim.state.x, sim.state.radius, sim.box) == 0


def test_insert_every_is_required_and_once_is_refused():
    with pytest.raises(InputError, match="needs 'insert_every n'"):
        rate_sim("nparticles 20 particlerate 2345")
    with pytest.raises(InputError, match="'insert_every once' is not allowed"):
        rate_sim("nparticles 20 particlerate 2345 insert_every once")


def test_start_delays_the_first_insertion():
    sim = rate_sim("nparticles 20 particlerate 2345 insert_every 100 start 51")
    sim.run(50)
    assert sim.state.n == 0
    sim.run(1)
    assert sim.state.n == 2
