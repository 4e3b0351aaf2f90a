"""``fix freeze``, ``fix viscous`` and ``fix wall/reflect`` in the step loop, checked against
closed forms (free flight, mirror images, exponential decay) and Newton's third law."""
import math

import numpy as np
import pytest

from jkrdem import InputError, Simulation

HEAD = """
units si
atom_style granular
boundary {boundary}
region reg block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
create_box 2 reg
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 1e7 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
"""
G = 9.81


def make(body, boundary="f f f"):
    sim = Simulation(quiet=True)
    sim.commands_string(HEAD.format(boundary=boundary) + body)
    return sim


def test_frozen_particles_keep_their_velocity_while_others_hit_them():
    # 1 flies at 2 (frozen, at rest); 3 is frozen with a velocity; gravity and the wall come
    # after the freeze in the script and must not reach the frozen ones
    sim = make("""
create_atoms 1 single -0.0011 0 0 units box
create_atoms 1 single 0.0011 0 0 units box
create_atoms 1 single 0.005 0.005 0 units box
set type 1 diameter 0.002 density 2500
group frozen id 2 3
fix integr all nve/sphere
fix fr frozen freeze
fix g all gravity 9.81 vector 0 0 -1
fix w all wall/gran model hertz tangential history primitive type 1 xplane 0.0022
velocity all set 0 0 0 units box
set atom 1 vx 0.2
set atom 3 vx 0.01
""")
    x0 = sim.extract("x")
    sim.run(1500)
    hooks = [h.__self__.id for h in sim._hooks("post_force")]
    assert hooks[-1] == "fr" and "w" in hooks            # after every force, the wall too
    assert sim.step_plan.gravity_bit == 0              # gravity not folded into the kick
    v, x = sim.extract("v"), sim.extract("x")
    # frozen: exactly the start velocity, and the free flight at it
    assert v[1].tolist() == [0, 0, 0] and v[2].tolist() == [0.01, 0, 0]
    assert x[1].tolist() == x0[1].tolist()
    assert x[2, 0] == pytest.approx(x0[2, 0] + 0.01 * 1500e-6, rel=1e-12)
    assert np.all(sim.extract("omega")[1:] == 0.0)
    assert v[0, 0] < -0.05                             # 1 bounced off the frozen sphere
    # f_fr against Newton's third law, with 1 pressed 10 µm into 2
    sim.commands_string("set atom 1 x -0.00089\nset atom 1 vx 0\nrun 0")
    f = sim.extract("f")
    m = sim.extract("mass")
    pair_on_1 = f[0] - m[0] * np.array([0, 0, -G])
    assert abs(pair_on_1[0]) > 1e-3                    # 10 µm overlap: a real force
    removed = -pair_on_1 + (m[1] + m[2]) * np.array([0, 0, -G])
    got = np.array([sim.get_thermo(f"f_fr[{k}]") for k in (1, 2, 3)])
    assert np.allclose(got, removed, rtol=1e-12, atol=1e-15)
    assert np.all(f[1:] == 0.0) and np.all(sim.extract("torque")[1:] == 0.0)


def test_second_freeze_and_bad_arguments_are_refused():
    sim = make("create_atoms 1 single 0 0 0 units box\nfix fr all freeze")
    with pytest.raises(InputError, match="one freeze fix"):
        sim.command("fix fr2 all freeze")
    sim.command("fix fr all freeze")                   # the same ID replaces it
    with pytest.raises(InputError, match="expected 0 arguments"):
        sim.command("fix fr all freeze 1")
    assert any("after every other force" in m for m in sim.messages)


def run_single(body, steps, boundary="f f f"):
    sim = make("create_atoms 1 single 0 0 0 units box\n"
               "create_atoms 2 single 0.005 0.005 0.005 units box\n"
               "set type 1 diameter 0.002 density 2500\n"
               "set type 2 diameter 0.002 density 2500\n" + body, boundary)
    sim.run(steps)
    return sim


def verlet_drag(v0, a, steps):
    """Velocity Verlet with F = -γ v read at the half step (a = γ dt / m), written out; the
    run's set-up force (as LAMMPS's setup) reads the start velocity."""
    v, f = v0, -a * v0
    for _ in range(steps):
        vh = v + 0.5 * f
        f = -a * vh
        v = vh + 0.5 * f
    return v


def test_viscous_drag_decays_as_the_verlet_recursion_and_exponential():
    m = 2500 * 4 / 3 * math.pi * 1e-9
    gamma = m / 1e-3                    # decay time 1 ms = 1000 steps
    sim = run_single(f"fix integr all nve/sphere\nfix visc all viscous {gamma!r} scale 2 3\n"
                     "velocity all set 0.1 0 0 units box", 1000)
    v = sim.extract("v")[:, 0]
    # the scheme exactly (round-off only), and e^-1 to O(γdt/m) = 1e-3
    assert v[0] == pytest.approx(verlet_drag(0.1, 1e-3, 1000), rel=1e-12)
    assert v[1] == pytest.approx(verlet_drag(0.1, 3e-3, 1000), rel=1e-12)
    assert v[0] == pytest.approx(0.1 * math.exp(-1.0), rel=2e-3)
    assert v[1] == pytest.approx(0.1 * math.exp(-3.0), rel=5e-3)
    assert np.all(sim.extract("omega") == 0.0)


def test_viscous_with_gravity_reaches_the_terminal_velocity_and_gravity_stays_fused():
    m = 2500 * 4 / 3 * math.pi * 1e-9
    gamma = m / 2e-4
    sim = run_single(f"fix integr all nve/sphere\nfix g all gravity 9.81 vector 0 0 -1\n"
                     f"fix visc all viscous {gamma!r}", 3000)   # 15 decay times: e^-15
    assert sim.step_plan.gravity_bit != 0              # viscous only adds forces
    vz = sim.extract("v")[:, 2]
    assert np.allclose(vz, -m * G / gamma, rtol=1e-5)


def test_viscous_refusals():
    sim = make("create_atoms 1 single 0 0 0 units box")
    with pytest.raises(InputError, match="did you mean scale"):
        sim.command("fix v all viscous 0.1 scal 1 2")
    with pytest.raises(InputError, match="scale type ratio"):
        sim.command("fix v all viscous 0.1 scale 1")
    sim.command("fix v all viscous 0.1 scale 5 2")
    with pytest.raises(InputError, match="scale type 5 is not one of"):
        sim.run(0)


def test_reflect_mirrors_free_flight_and_reverses_the_normal_velocity():
    sim = run_single("fix integr all nve/sphere\n"
                     "fix wr all wall/reflect xhi 0.002 ylo EDGE units box\n"
                     "velocity all set 1.0 -2.0 0.25 units box", 8000)
    assert sim.step_plan.drift_check is False          # the rebuild test sees reflected x
    x, v = sim.extract("x"), sim.extract("v")
    t = 8000e-6
    # 1: x mirrored at 0.002, y at the box's ylo -0.01; z free (the z offset of 5 mm keeps
    # the two apart). The positions add 8000 steps of round-off: rel 1e-9
    assert x[0] == pytest.approx([2 * 0.002 - 1.0 * t, 2 * -0.01 - (-2.0 * t), 0.25 * t],
                                 rel=1e-9)
    assert v[0].tolist() == [-1.0, 2.0, 0.25]
    # 2 starts beyond xhi: mirrored at its first step (x = 0.005 + 1 µm), then flies back
    assert x[1, 0] == pytest.approx(2 * 0.002 - (0.005 + 1e-6) - 1.0 * (t - 1e-6), rel=1e-9)
    assert x[1, 1] == pytest.approx(2 * -0.01 - (0.005 - 2.0 * t), rel=1e-9)
    assert v[1].tolist() == [-1.0, 2.0, 0.25]


def test_reflected_particle_triggers_rebuilds_and_collides():
    """1 and 2 fly side by side (2 mm gap, skin 0.2 mm) at the wall: as one, they need no
    rebuild. 1 is mirrored and flies back into 2: only a displacement test made on the
    reflected positions sees them close in (the free-flight ones stay the same for both)."""
    sim = make("""
create_atoms 1 single 0.004 0 0 units box
create_atoms 1 single 0.0 0 0 units box
set type 1 diameter 0.002 density 2500
fix integr all nve/sphere
fix wr all wall/reflect xhi 0.0085 units box
velocity all set 1.0 0 0 units box
""")
    sim.run(6500)         # at the wall after 4.5 ms, they touch 1 ms later, apart after that
    v = sim.extract("v")
    assert v[1, 0] < -0.2                               # 2 was hit and moves back
    # after the wall, the momentum was 0 (equal masses, ±1 m/s) and the collision keeps it
    assert abs(v[0, 0] + v[1, 0]) < 1e-9


def test_reflect_variable_wall_follows_the_step_being_made():
    sim = run_single("variable w equal 0.003-1e-7*step\n"
                     "fix integr all nve/sphere\n"
                     "fix wr all wall/reflect xhi v_w units box\n"
                     "velocity all set 0 0 0 units box\nset atom 1 vx 1.0", 5000)
    x = sim.extract("x")
    # step n moves 1 to n µm and the wall to w(n) = 0.003 - 1e-7 n (``step`` is the step
    # being made, as LAMMPS's ntimestep); the first n with n µm > w(n) mirrors it to
    # 2 w(n) - n µm, from where it flies back at 1 m/s. With w(n - 1) instead the end point
    # would be 2e-10 further: the tolerance is far below that
    w = lambda n: 0.003 - 1e-7 * n
    n_r = next(n for n in range(1, 5000) if n * 1e-6 > w(n))
    assert x[0, 0] == pytest.approx(2 * w(n_r) - n_r * 1e-6 - (5000 - n_r) * 1e-6, abs=2e-11)
    assert x[1, 0] <= w(sim.step)


def test_reflect_refusals():
    sim = make("create_atoms 1 single 0 0 0 units box", boundary="p f f")
    for line, needle in [
        ("fix wr all wall/reflect xhigh 0.1", "did you mean xhi?"),
        ("fix wr all wall/reflect xhi", "expected at least 2 arguments"),
        ("fix wr all wall/reflect yhi 0.1 yhi 0.2", "given twice"),
        ("fix wr all wall/reflect yhi abc", "EDGE or v_name"),
        ("fix wr all wall/reflect yhi 0.1 units boxx", "did you mean box?"),
    ]:
        with pytest.raises(InputError, match=needle.replace("?", r"\?")):
            sim.command(line)
    sim.command("fix wr all wall/reflect xlo EDGE units box")
    with pytest.raises(InputError, match="periodic"):
        sim.run(0)
    sim.command("fix wr all wall/reflect ylo v_nothere units box")
    with pytest.raises(InputError, match="variable 'nothere'"):
        sim.run(0)
