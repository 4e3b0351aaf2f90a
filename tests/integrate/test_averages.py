"""``fix ave/atom``: per-atom averages of particles in free fall against the closed form,
the averages following particles that are reordered or inserted mid-window, per-atom inputs
(computes, atom variables, another ave/atom), restarts, and the refusals of bad arguments."""
from __future__ import annotations

import numpy as np
import pytest

import jkrdem

G, DT = 9.81, 1e-4
# spheres on a coarse grid (no two closer than 10 radii: no contact), each with its own
# vertical velocity
N = 8
X0 = np.array([[0.01 + 0.02 * (k % 4), 0.02 + 0.04 * (k // 4), 0.05 + 0.002 * k]
               for k in range(N)])
VZ0 = np.linspace(-0.4, 0.5, N)


def free_fall(nevery=2, nrepeat=5, nfreq=20, values="z vz", group="all"):
    sim = jkrdem.Simulation(quiet=True)
    sim.create_box([0, 0, 0], [0.1, 0.1, 0.1], ntypes=1)
    sim.set_property("youngsModulus", "peratomtype", [1e7])
    sim.set_property("poissonsRatio", "peratomtype", [0.25])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[0.5]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[0.5]])
    sim.set_pair_model("model hertz tangential history")
    v = np.zeros((N, 3))
    v[:, 2] = VZ0
    sim.add_particles(X0, radius=0.001, density=2500.0, v=v)
    sim.dt = DT
    for line in ("fix nve all nve/sphere", f"fix g all gravity {G} vector 0 0 -1",
                 "group low id 1:4", f"fix z {group} ave/atom {nevery} {nrepeat} {nfreq} {values}"):
        sim.command(line)
    return sim


def z_exact(steps, z0=X0[:, 2], v0=VZ0):
    """z(t) = z0 + v0 t - g t^2 / 2 at t = step * dt (rows: steps, columns: particles)."""
    t = np.asarray(steps, dtype=float)[:, None] * DT
    return z0[None, :] + v0[None, :] * t - 0.5 * G * t ** 2


def by_id(sim, values):
    return values[np.argsort(sim.state.id, kind="stable")]


def test_free_fall_average_of_z_and_vz_is_the_mean_of_the_closed_form():
    """Nevery 2 Nrepeat 5 Nfreq 20 after 40 steps: the mean of z(t) and vz(t) = v0 - g t over
    the steps 32, 34 .. 40. Velocity Verlet is exact for a constant acceleration (x gains
    v dt + a dt^2/2 per step, v gains a dt), so the only difference is round-off: 1e-12
    relative, where a first-order error would be ~1e-5."""
    sim = free_fall()
    sim.run(40)
    got = by_id(sim, sim.fixes["z"].compute_peratom(sim))
    steps = np.arange(32, 41, 2)
    np.testing.assert_allclose(got[:, 0], z_exact(steps).mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(got[:, 1], (VZ0[None, :] - G * steps[:, None] * DT).mean(axis=0),
                               rtol=1e-12, atol=1e-15)
    # the average is not simply the last value
    assert np.all(np.abs(got[:, 0] - by_id(sim, sim.state.x[:, 2])) > 1e-7)


def test_the_group_only_and_zero_elsewhere():
    sim = free_fall(group="low", values="z")
    sim.run(20)
    got = by_id(sim, sim.fixes["z"].compute_peratom(sim))
    assert got.shape == (N,)
    np.testing.assert_allclose(got[:4], z_exact(np.arange(12, 21, 2))[:, :4].mean(axis=0),
                               rtol=1e-12)
    assert np.all(got[4:] == 0.0)


def test_averages_follow_reordered_rows_and_inserted_particles_start_at_zero():
    """Run 15 (samples 12, 14 of the window ending at 20), reverse the rows, insert a particle
    at rest, run 5 (samples 16, 18, 20): the old particles' averages are the full means; the
    new one's is the sum of its 3 samples over Nrepeat 5, as LAMMPS (its sum starts at 0)."""
    sim = free_fall(values="z")
    sim.run(15)
    sim.state.permute(np.arange(sim.state.n)[::-1].copy())
    sim.add_particles([[0.05, 0.09, 0.03]], radius=0.001, density=2500.0)
    sim.run(5)
    got = by_id(sim, sim.fixes["z"].compute_peratom(sim))
    np.testing.assert_allclose(got[:N], z_exact(np.arange(12, 21, 2)).mean(axis=0), rtol=1e-12)
    new = z_exact(np.arange(16, 21, 2) - 15, z0=np.array([0.03]), v0=np.zeros(1))
    assert got[N] == pytest.approx(new.sum() / 5, rel=1e-12)


def test_compute_variable_and_another_ave_atom_as_inputs():
    """c_ID[I] of property/atom, v_name of an atom variable and f_ID of another ave/atom
    (Nevery 20 = its Nfreq): the averages of z, 2z+1 and of the block means of z."""
    sim = free_fall(nevery=1, nrepeat=1, nfreq=20, values="z")
    sim.command("compute p all property/atom vz z")
    sim.command("variable w atom 2*z+1")
    sim.command("fix b all ave/atom 1 4 20 c_p[2] v_w")
    sim.command("fix c all ave/atom 20 2 40 f_z")
    sim.run(40)
    b = by_id(sim, sim.fixes["b"].compute_peratom(sim))
    zmean = z_exact(np.arange(37, 41)).mean(axis=0)
    np.testing.assert_allclose(b[:, 0], zmean, rtol=1e-12)
    np.testing.assert_allclose(b[:, 1], 2 * zmean + 1, rtol=1e-12)
    c = by_id(sim, sim.fixes["c"].compute_peratom(sim))
    np.testing.assert_allclose(c, z_exact([20, 40]).mean(axis=0), rtol=1e-12)


def test_restart_mid_window_continues_bit_for_bit(tmp_path):
    whole = free_fall()
    whole.run(40)
    half = free_fall()
    half.run(30)
    path = tmp_path / "z.restart"
    half.command(f"write_restart {path}")
    again = jkrdem.Simulation(quiet=True)
    again.command(f"read_restart {path}")
    again.set_pair_model("model hertz tangential history")
    again.dt = DT
    for line in ("fix nve all nve/sphere", f"fix g all gravity {G} vector 0 0 -1",
                 "fix z all ave/atom 2 5 20 z vz"):
        again.command(line)
    again.run(10)
    assert again.step == 40
    assert np.array_equal(by_id(again, again.fixes["z"].compute_peratom(again)),
                          by_id(whole, whole.fixes["z"].compute_peratom(whole)))


def test_unfix_removes_the_per_atom_fields():
    sim = free_fall()
    sim.run(1)
    assert any(name.startswith("ave/atom z") for name in sim.state.field_names())
    sim.command("unfix z")
    assert not any(name.startswith("ave/atom z") for name in sim.state.field_names())


@pytest.mark.parametrize("line, words", [
    ("fix a all ave/atom 1 1 10 zz", ["unknown fix ave/atom value 'zz'", "did you mean z?"]),
    ("fix a all ave/atom 1 1 10", ["expected at least 4 arguments"]),
    ("fix a all ave/atom 2 3 5 z", ["Nfreq 5 must be a multiple of Nevery 2"]),
    ("fix a all ave/atom 1 1 10 z vz fq", ["unknown fix ave/atom value 'fq'"]),
    ("variable e equal 1\nfix a all ave/atom 1 1 10 v_e", ["needs an atom-style variable"]),
    ("compute k all ke\nfix a all ave/atom 1 1 10 c_k", ["has no per-atom values"]),
    ("fix a all ave/atom 1 1 10 f_nve", ["fix nve has no per-atom values"]),
    ("fix b all ave/atom 1 1 10 z vz\nfix a all ave/atom 10 1 10 f_b", ["f_b[1] .. f_b[2]"]),
    ("fix b all ave/atom 1 1 10 z\nfix a all ave/atom 5 1 10 f_b", ["every 10 steps"]),
])
def test_bad_arguments(line, words):
    sim = free_fall()
    with pytest.raises(jkrdem.InputError) as e:
        sim.commands_string(line)
    for word in words:
        assert word in str(e.value), str(e.value)


def test_a_sample_at_the_set_up_sees_the_set_up_forces():
    """LAMMPS samples at a run's set-up after the set-up forces: two spheres that start
    overlapping push each other at step 0, before any step is made (Fix.setup_end)."""
    sim = jkrdem.Simulation(quiet=True)
    sim.create_box([-0.01] * 3, [0.01] * 3, ntypes=1)
    for name, kind, value in (("youngsModulus", "peratomtype", [1e7]),
                              ("poissonsRatio", "peratomtype", [0.25]),
                              ("coefficientRestitution", "peratomtypepair", [[0.5]]),
                              ("coefficientFriction", "peratomtypepair", [[0.5]])):
        sim.set_property(name, kind, value)
    sim.set_pair_model("model hertz tangential history")
    sim.add_particles([[-0.00099, 0, 0], [0.00099, 0, 0]], radius=0.001, density=2500.0)
    sim.commands_list(["fix nve all nve/sphere", "group one id 1",
                       "compute f1 one reduce sum fx", "fix a all ave/time 1 1 1 c_f1",
                       "fix x all ave/atom 1 1 1 fx"])
    sim.run(0)
    push = sim.extract_compute("f1")
    assert push < -1e-3                       # the left sphere is pushed to -x
    assert sim.get_thermo("f_a") == push
    per_atom = sim.fixes["x"].compute_peratom(sim)
    assert per_atom[np.argsort(sim.extract("id"))][0] == push
