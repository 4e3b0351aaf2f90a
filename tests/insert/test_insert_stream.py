"""insert/stream: particles appear in the slab behind the face, ride through it at the normal
velocity and leave the face with the insertion velocity; each insertion brings
rate · insert_every · Δt particles (fraction carried), insert_every follows from
extrude_length, and the stream stops at the total."""
import math

import numpy as np
import pytest

from insert_helpers import FaceStub, box_sim, commands, count_overlaps, square
from jkrdem import InputError

DT = 1e-5
FACE_Z = 0.03
L = 0.004            # extrude_length: 400 steps at |v.n| = 1 m/s


def stream(extra: str, vel="0 0 -1", target="nparticles 50 particlerate 2600"):
    sim = box_sim(boundary="p p f", hi=(0.02, 0.02, 0.05))
    sim.add_fix(FaceStub("inface", square(FACE_Z)))
    commands(sim, f"""
        timestep {DT}
        fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0005
        fix pdd all particledistribution/discrete 15485867 1 pts 1.0
        fix ins all insert/stream seed 32452843 distributiontemplate pdd {target} vel constant {vel} insertion_face inface {extra}
        fix nve all nve/sphere
    """)
    return sim


def test_count_after_each_insertion_and_total():
    """particlerate 2600 · 400 steps · 1e-5 s = 10.4 per insertion: after k insertions
    floor(10.4 k) were due (10, 20, 31, 41), then the total of 50 caps the fifth."""
    sim = stream(f"extrude_length {L}")
    counts = []
    sim.run(1)
    counts.append(sim.state.n)
    for _ in range(5):
        sim.run(400)
        counts.append(sim.state.n)
    assert counts == [10, 20, 31, 41, 50, 50]
    assert sim.fixes["ins"].next_insertion == -1
    assert count_overlaps(sim.state.x, sim.state.radius, sim.box) == 0


def test_insert_every_follows_extrude_length_and_duration_sets_the_slab():
    sim = stream(f"extrude_length {L}")
    sim.run(1)
    assert sim.fixes["ins"].next_insertion == 401          # int(L / (|v.n| dt)) = 400
    sim = stream("insert_every 300 duration 250")
    sim.run(1)
    depth = sim.extract("x")[:, 2] - FACE_Z
    r = 0.0005
    assert sim.fixes["ins"].next_insertion == 301
    # with the overlap check the centres span r .. L + r behind the face (as LIGGGHTS)
    assert depth.min() >= r and depth.max() <= 250 * DT * 1.0 + r


def test_particles_start_in_the_slab_with_the_normal_velocity_then_leave_with_vel():
    """vel 0.3 0 -1 is oblique; the face normal points up, so it is flipped (v.n > 0) and the
    slab lies above the face. Particles ride at (0, 0, -1) until they reach the face, then move
    on with (0.3, 0, -1)."""
    r = 0.0005
    sim = stream(f"extrude_length {L}", vel="0.3 0 -1")
    sim.run(1)
    x, v = sim.extract("x"), sim.extract("v")
    depth = x[:, 2] - FACE_Z
    assert np.all((depth >= r) & (depth <= L + r))     # overlap check: r .. L + r (LIGGGHTS)
    assert np.all((x[:, :2] >= 0) & (x[:, :2] <= 0.02))
    assert np.array_equal(v, np.tile([0.0, 0.0, -1.0], (10, 1)))
    first = sim.extract("id")
    sim.run(460)        # the first packet (centres up to L + r deep) is through, the second rides
    rows = np.isin(sim.extract("id"), first)
    x, v = sim.extract("x"), sim.extract("v")
    assert np.allclose(v[rows], [0.3, 0.0, -1.0]) and np.all(x[rows, 2] < FACE_Z)
    assert np.array_equal(v[~rows], np.tile([0.0, 0.0, -1.0], ((~rows).sum(), 1)))
    assert np.all(x[~rows, 2] > FACE_Z)


def test_release_position_is_on_the_face():
    sim = stream(f"extrude_length {L}")
    sim.run(1)
    x0 = sim.extract("x")[:, 2]
    ride = np.floor((x0 - FACE_Z + 1e-14) / (1.0 * DT)).astype(int)
    k = int(ride.min())
    sim.run(k)                                # the first particle's release step:
    z = sim.extract("x")[np.argmin(ride), 2]  # less than one step's travel before the face
    assert FACE_Z - 1e-15 <= z < FACE_Z + 1.0 * DT


def test_all_in_keeps_particles_off_the_face_edges():
    sim = stream(f"extrude_length {L} all_in yes", target="nparticles 200 particlerate 50000")
    sim.run(1)
    x = sim.extract("x")
    assert sim.state.n == 200
    assert np.all((x[:, :2] >= 0.0005) & (x[:, :2] <= 0.0195))


def test_mass_and_massrate():
    """mass 0.0002 kg of 1.309e-6 kg spheres: int(152.8) = 152 particles; massrate 0.02 kg/s
    is 15279 particles/s, 61.1 per insertion of 400 steps."""
    sim = stream(f"extrude_length {L}", target="mass 0.0002 massrate 0.02")
    m = 2500 * 4 / 3 * math.pi * 0.0005 ** 3
    sim.run(1)
    assert sim.state.n == math.floor(0.02 / m * 400 * DT)
    sim.run(1200)
    assert sim.state.n == int(0.0002 / m)


@pytest.mark.parametrize("extra, message", [
    (f"extrude_length {L} insert_every 100", "not both"),
    ("", "needs 'extrude_length' or 'insert_every'"),
    ("extrude_length 0.001", "at least 3 largest radii"),
])
def test_extrusion_settings_are_checked(extra, message):
    with pytest.raises(InputError, match=message):
        sim = stream(extra)
        sim.run(1)


def test_velocity_parallel_to_the_face_is_refused():
    with pytest.raises(InputError, match="parallel to the face"):
        stream(f"extrude_length {L}", vel="1 0 0").run(1)


def test_reset_timestep_shifts_the_schedule():
    """LIGGGHTS shifts the next insertion and the release steps with reset_timestep, so a
    stream continues after ``read_restart; reset_timestep 0`` (the insert_stream tutorial)."""
    sim = stream(f"extrude_length {L}")
    sim.run(1)
    assert sim.fixes["ins"].next_insertion == 401
    sim.reset_timestep(5000)
    assert sim.fixes["ins"].next_insertion == 5400
    n = sim.state.n
    sim.run(400)
    assert sim.state.n > n                               # the second packet came at 5400
