"""``velocity create|scale|ramp|zero angular``, checked against numpy: the temperature as
LAMMPS's compute temp (Σ m v² / ((3N - 3) k_B)), the momenta, the ramp's closed form."""
import numpy as np
import pytest

from jkrdem import InputError, Simulation

KB_SI, KB_CGS = 1.380649e-23, 1.380649e-16


def grid_sim(n_side=6, units="si", two_types=False, boundary="f f f"):
    sim = Simulation(units=units, quiet=True)
    sim.command(f"boundary {boundary}")
    sim.command("region reg block 0 1 0 1 0 1 units box")
    sim.command(f"create_box {2 if two_types else 1} reg")
    c = (np.arange(n_side) + 0.5) / n_side
    x = np.stack(np.meshgrid(c, c, c, indexing="ij"), axis=-1).reshape(-1, 3)
    types = np.where(x[:, 0] < 0.5, 1, 2) if two_types else 1
    sim.add_particles(x, 0.01, 1000.0, type=types)
    if two_types:
        sim.command("set type 2 density 4000")    # four times the mass
    return sim


def temperature(sim, kb=KB_SI, rows=None):
    m, v = sim.state.mass, sim.state.v
    if rows is not None:
        m, v = m[rows], v[rows]
    return (m * (v ** 2).sum(axis=1)).sum() / ((3 * m.size - 3) * kb)


def angular_momentum(sim):
    m, x, v = sim.state.mass, sim.state.x, sim.state.v
    r = x - (m[:, None] * x).sum(axis=0) / m.sum()
    return (m[:, None] * np.cross(r, v)).sum(axis=0)


def test_create_gives_exactly_t_with_zero_momentum_and_rotation():
    sim = grid_sim()
    sim.command("velocity all create 300 4928459 rot yes dist gaussian")
    m, v = sim.state.mass, sim.state.v
    # the scaling is one multiplication: T to round-off
    assert temperature(sim) == pytest.approx(300.0, rel=1e-12)
    p = (m[:, None] * v).sum(axis=0)
    scale = (m[:, None] * np.abs(v)).sum(axis=0)
    assert np.all(np.abs(p) < 1e-12 * scale)
    lscale = (m[:, None] * np.abs(np.cross(sim.state.x - 0.5, v))).sum(axis=0)
    assert np.all(np.abs(angular_momentum(sim)) < 1e-12 * lscale)
    assert np.all(sim.state.omega == 0.0)          # spins are not touched


def test_create_without_mom_keeps_the_drift_and_cgs_uses_its_boltzmann_constant():
    sim = grid_sim(units="cgs")
    sim.command("velocity all create 10 77 mom no")
    assert temperature(sim, KB_CGS) == pytest.approx(10.0, rel=1e-12)
    p = (sim.state.mass[:, None] * sim.state.v).sum(axis=0)
    assert np.abs(p).max() > 1e-6 * (sim.state.mass[:, None] * np.abs(sim.state.v)).sum()


def test_create_is_deterministic_and_loop_all_follows_ids_not_rows():
    a, b = grid_sim(), grid_sim()
    a.command("velocity all create 300 12345")
    b.command("velocity all create 300 12345")
    assert np.array_equal(a.extract("v"), b.extract("v"))
    b.command("velocity all create 300 12346")
    assert not np.allclose(a.extract("v"), b.extract("v"), rtol=0.01, atol=0)
    # the same particles stored in another row order: the same velocity per id
    c = grid_sim()
    c.state.permute(np.random.default_rng(0).permutation(c.state.n))
    c.command("velocity all create 300 12345")
    # the momentum and temperature sums run in another order: equal to round-off
    va = a.extract("v")
    assert np.allclose(va, c.extract("v"), rtol=0, atol=1e-13 * np.abs(va).max())


@pytest.mark.parametrize("dist", ["uniform", "gaussian"])
def test_loop_geom_velocity_depends_on_position_and_seed_only(dist):
    a = grid_sim()
    x = a.state.x.copy()
    a.command(f"velocity all create 300 999 loop geom dist {dist}")
    # other ids and another creation order for the same places
    b = Simulation(quiet=True)
    b.command("region reg block 0 1 0 1 0 1 units box")
    b.command("create_box 1 reg")
    order = np.random.default_rng(1).permutation(x.shape[0])
    b.add_particles(x[order], 0.01, 1000.0)
    b.command(f"velocity all create 300 999 loop geom dist {dist}")
    va = a.state.v[order]
    assert np.allclose(b.state.v, va, rtol=0, atol=1e-13 * np.abs(va).max())
    b.command(f"velocity all create 300 998 loop geom dist {dist}")
    assert not np.allclose(b.state.v, a.state.v[order], rtol=0.01, atol=0)


def test_dist_shapes_and_equipartition():
    """Uniform components are bounded by √3 times their rms (a flat density on [-½, ½]);
    gaussian ones have kurtosis 3 (uniform: 1.8). 6859 particles: the kurtosis' standard error
    is √(24/20577) ≈ 0.03, so ±0.2 is > 6 standard errors."""
    for dist, kurt in (("uniform", 1.8), ("gaussian", 3.0)):
        sim = grid_sim(19)
        sim.command(f"velocity all create 1 5 dist {dist} mom no")
        v = sim.state.v.ravel()
        rms = np.sqrt((v ** 2).mean())
        assert ((v - v.mean()) ** 4).mean() / v.var() ** 2 == pytest.approx(kurt, abs=0.2)
        if dist == "uniform":
            assert np.abs(v).max() <= np.sqrt(3.0) * rms * (1 + 1e-12)
    # velocities go as 1/√m: both halves hold the same mean m v² (3000 particles per type:
    # the ratio's standard error ~3%, 15% tolerance)
    sim = grid_sim(18, two_types=True)
    sim.command("velocity all create 300 31 mom no")
    m, v = sim.state.mass, sim.state.v
    mv2 = m * (v ** 2).sum(axis=1)
    t1, t2 = sim.state.type == 1, sim.state.type == 2
    assert m[t2].mean() == pytest.approx(4 * m[t1].mean())
    assert mv2[t2].mean() / mv2[t1].mean() == pytest.approx(1.0, rel=0.15)


def test_create_on_a_group_sum_yes_and_scale():
    sim = grid_sim()
    sim.command("region left block 0 0.5 0 1 0 1 units box")
    sim.command("group left region left")
    sim.command("velocity all set 1 2 3 units box")
    rows = sim.group_rows("left")
    other = np.setdiff1d(np.arange(sim.state.n), rows)
    ref = grid_sim()
    ref.command("region left block 0 0.5 0 1 0 1 units box")
    ref.command("group left region left")
    ref.command("velocity left create 50 8 rot yes")
    sim.command("velocity left create 50 8 rot yes sum yes")
    assert np.allclose(sim.state.v[rows], ref.state.v[rows] + [1, 2, 3], rtol=0, atol=1e-14)
    assert np.array_equal(sim.state.v[other], np.tile([1.0, 2.0, 3.0], (other.size, 1)))
    sim.command("velocity left scale 7")
    assert temperature(sim, rows=rows) == pytest.approx(7.0, rel=1e-12)
    assert np.array_equal(sim.state.v[other], np.tile([1.0, 2.0, 3.0], (other.size, 1)))


def test_ramp_is_linear_and_clamped():
    sim = grid_sim()
    sim.command("velocity all set 0 1 0 units box")
    sim.command("velocity all ramp vx -2 4 z 0.3 0.7 units box")
    z = sim.state.x[:, 2]
    want = -2 + 6 * np.clip((z - 0.3) / 0.4, 0, 1)
    assert np.allclose(sim.state.v[:, 0], want, rtol=0, atol=1e-14)
    assert np.all(sim.state.v[:, 1] == 1.0) and np.all(sim.state.v[:, 2] == 0.0)
    sim.command("velocity all ramp vy 0 1 x 1 0 sum yes units box")    # chi < clo
    assert np.allclose(sim.state.v[:, 1], 1 + (1 - sim.state.x[:, 0]), rtol=0, atol=1e-14)


def test_zero_angular_removes_a_rigid_rotation_only():
    sim = grid_sim(4, boundary="p f f")
    sim.state.image[:, 0] = np.where(sim.state.x[:, 0] > 0.5, -1, 0)   # unwrapped: two clumps
    m = sim.state.mass
    xu = sim.state.x + np.outer(sim.state.image[:, 0], [1.0, 0, 0])
    xcm = (m[:, None] * xu).sum(axis=0) / m.sum()
    w = np.array([0.3, -1.0, 2.0])
    sim.state.v[:] = np.cross(w, xu - xcm) + [0.1, 0.2, 0.3]
    sim.command("velocity all zero angular")
    assert np.allclose(sim.state.v, [0.1, 0.2, 0.3], rtol=0, atol=1e-13)


def test_velocity_notes_and_refusals():
    sim = grid_sim(2)
    sim.command("velocity all create 1 3 units box loop local")
    assert any("loop local" in msg for msg in sim.messages)
    assert any("does not use units" in msg for msg in sim.messages)
    cases = [
        ("velocity all create 300 0", "positive seed"),
        ("velocity all create -1 3", "temperature >= 0"),
        ("velocity all create 300 3 dist unifrm", "did you mean uniform?"),
        ("velocity all create 300 3 mon yes", "did you mean mom?"),
        ("velocity all create 300 3 temp mytemp", "no temperature computes"),
        ("velocity all create 300 3 loop geometry", "did you mean geom?"),
        ("velocity all crate 300 3", "did you mean create?"),
        ("velocity all ramp vel 0 1 x 0 1", "allowed: vx, vy, vz"),
        ("velocity all ramp vx 0 1 x 0.5 0.5", "clo != chi"),
        ("velocity all zero angulr", "did you mean angular?"),
    ]
    for line, needle in cases:
        with pytest.raises(InputError, match=needle.replace("?", r"\?")):
            sim.command(line)
    sim.command("group one id 1")
    with pytest.raises(InputError, match="at least 2 particles"):
        sim.command("velocity one create 300 3")
    sim.command("velocity all set 0 0 0 units box")
    with pytest.raises(InputError, match="temperature is 0"):
        sim.command("velocity all scale 300")
