"""``delete_atoms group|region|overlap``: the count against numpy, LAMMPS's overlap rule in
known arrangements, and what the survivors keep (groups, ids, contact history) or lose (the
contacts of a deleted partner)."""
import numpy as np
import pytest

from helpers import RHO, W, JKRTheory, e_star, make_sim
from jkrdem import InputError, Simulation

R = 1e-3


def lattice_sim(boundary="f f f", n_side=5):
    sim = Simulation(quiet=True)
    sim.command(f"boundary {boundary}")
    sim.command("region reg block 0 1 0 1 0 1 units box")
    sim.command("create_box 2 reg")
    c = (np.arange(n_side) + 0.5) / n_side
    x = np.stack(np.meshgrid(c, c, c, indexing="ij"), axis=-1).reshape(-1, 3)
    sim.add_particles(x, 0.01, 1000.0, type=np.where(x[:, 2] < 0.5, 1, 2),
                      v=np.arange(x.shape[0] * 3, dtype=float).reshape(-1, 3))
    return sim


def test_region_deletes_exactly_the_particles_inside_and_compresses_ids():
    sim = lattice_sim()
    sim.command("group low type 1")
    sim.command("region ball sphere 0.5 0.5 0.5 0.35 units box")
    x0, v0, t0 = sim.state.x.copy(), sim.state.v.copy(), sim.state.type.copy()
    low0 = (sim.state.mask & sim.group_bit("low")) != 0
    inside = np.einsum("ij,ij->i", x0 - 0.5, x0 - 0.5) <= 0.35 ** 2
    sim.command("delete_atoms region ball")
    assert sim.messages[-1] == f"Deleted {inside.sum()} atoms, new total = {(~inside).sum()}"
    assert 0 < inside.sum() < inside.size
    # the survivors, in the order of their old ids, with every attribute and their group
    assert sim.extract("id").tolist() == list(range(1, (~inside).sum() + 1))
    assert np.array_equal(sim.extract("x"), x0[~inside])
    assert np.array_equal(sim.extract("v"), v0[~inside])
    assert np.array_equal(sim.extract("type"), t0[~inside])
    low = (sim.state.by_id("mask") & sim.group_bit("low")) != 0
    assert np.array_equal(low, low0[~inside])
    sim.command("create_atoms 1 single 0.5 0.5 0.5 units box")
    assert sim.extract("id")[-1] == (~inside).sum() + 1


def test_group_delete_with_compress_no_keeps_the_ids():
    sim = lattice_sim()
    sim.command("group high type 2")
    high = sim.state.type == 2
    ids = sim.state.id[~high]
    sim.command("delete_atoms group high compress no bond yes mol yes")
    assert sim.extract("id").tolist() == sorted(ids.tolist())
    assert sim.group_rows("high").size == 0
    assert any("bonds of a deleted particle" in m for m in sim.messages)
    assert any("no molecule" in m for m in sim.messages)
    sim.command("create_atoms 1 single 0.5 0.5 0.5 units box")
    assert sim.extract("id")[-1] == 126                # ids are not reused


def pair_distances(x, length=None):
    d = x[:, None, :] - x[None, :, :]
    if length is not None:
        d -= length * np.round(d / length)
    r = np.sqrt((d ** 2).sum(axis=-1))
    return r[np.triu_indices(x.shape[0], 1)]


def test_overlap_deletes_one_of_each_close_pair_and_no_close_pair_remains():
    """Eight well separated dimers (centres 0.03 apart) and eight singles: cutoff 0.05 deletes
    exactly one per dimer, the minimal set; of an isolated pair the lower id goes (LAMMPS's
    loop in id order)."""
    sim = Simulation(quiet=True)
    sim.command("region reg block 0 1 0 1 0 1 units box")
    sim.command("create_box 1 reg")
    rng = np.random.default_rng(3)
    sites = np.stack(np.meshgrid(*[[0.2, 0.45, 0.7]] * 3, indexing="ij"), -1).reshape(-1, 3)
    sites = sites[rng.permutation(27)[:16]]
    x = np.concatenate([sites, sites[:8] + [0.03, 0, 0]])     # ids 17..24 pair with 1..8
    sim.add_particles(x, 0.01, 1000.0)
    sim.command("delete_atoms overlap 0.05 all all compress no")
    assert sim.extract("id").tolist() == list(range(9, 25))
    assert pair_distances(sim.extract("x")).min() >= 0.05


def test_overlap_between_two_groups_deletes_the_one_in_the_first():
    sim = Simulation(quiet=True)
    sim.command("region reg block 0 1 0 1 0 1 units box")
    sim.command("create_box 2 reg")
    # colloids 1, 2 (type 2), solvent 3..6 (type 1): 3 and 6 are close to a colloid,
    # 4 and 5 close to each other only
    sim.add_particles([[0.2, 0.5, 0.5], [0.8, 0.5, 0.5]], 0.01, 1000.0, type=2)
    sim.add_particles([[0.22, 0.5, 0.5], [0.5, 0.2, 0.5], [0.5, 0.21, 0.5], [0.79, 0.5, 0.5]],
                      0.01, 1000.0, type=1)
    sim.command("group colloid type 2")
    sim.command("group solvent type 1")
    sim.command("delete_atoms overlap 0.05 solvent colloid compress no")
    assert sim.extract("id").tolist() == [1, 2, 4, 5]
    sim.command("delete_atoms overlap 0.05 solvent colloid compress no")   # nothing more
    assert sim.messages[-1] == "Deleted 0 atoms, new total = 4"


def test_overlap_chain_follows_the_id_order_rule():
    """A chain 1-2-3 (1-2 and 2-3 close, 1-3 not): 1 goes (2 is there), 2 goes (3 is
    there, 1 is gone), 3 stays (its one partner is gone): LAMMPS's serial result, which the
    doc warns need not be the minimal set."""
    sim = Simulation(quiet=True)
    sim.command("region reg block 0 1 0 1 0 1 units box")
    sim.command("create_box 1 reg")
    sim.add_particles([[0.5, 0.5, 0.5], [0.54, 0.5, 0.5], [0.58, 0.5, 0.5]], 0.01, 1000.0)
    sim.command("delete_atoms overlap 0.05 all all compress no")
    assert sim.extract("id").tolist() == [3]


@pytest.mark.parametrize("boundary,left", [("p p p", [1, 2, 3, 4, 5, 6, 7, 8, 10]),
                                             ("f p p", list(range(1, 11)))])
def test_overlap_sees_pairs_across_a_periodic_boundary(boundary, left):
    sim = lattice_sim(boundary, n_side=2)          # 8 at 0.25 and 0.75: all far apart
    # 0.04 apart through x = 0 (0.96 within the box)
    sim.add_particles([[0.01, 0.5, 0.5], [0.97, 0.5, 0.5]], 0.01, 1000.0)
    sim.command("delete_atoms overlap 0.1 all all compress no")
    assert sim.extract("id").tolist() == left
    length = 1.0 if boundary.startswith("p") else None
    assert pair_distances(sim.extract("x"), length).min() >= 0.1


NECK = JKRTheory(W, e_star(), R / 2)


def neck_pair(extra: bool, delete: str | None, compress: str = "yes"):
    """Two spheres in JKR contact (jkr/general), then pulled apart to a gap of δ_c/2: only
    the neck flag of their history holds them. ``extra``: a third sphere far away, id 1."""
    sim = make_sim("model jkr/general tangential history")
    if extra:
        sim.add_particles([[0.03, 0.03, 0.03]], radius=R, density=RHO)
    sim.add_particles([[0, 0, 0], [2 * R - NECK.delta_c, 0, 0]], radius=R, density=RHO)
    sim.dt = 1e-7
    sim.run(1)                                      # the contact and its neck start
    if delete:
        sim.command(f"group gone id {delete}")
        sim.command(f"delete_atoms group gone compress {compress}")
    rows = np.argsort(sim.state.id, kind="stable")
    sim.state.x[rows[-1], 0] = 2 * R + 0.5 * NECK.delta_c
    sim.run(0)
    return sim


@pytest.mark.parametrize("compress", ["yes", "no"])
def test_survivors_keep_their_contact_history_when_ids_are_renumbered(compress):
    ref = neck_pair(False, None).extract("f")
    assert ref[0, 0] > 0.1 * NECK.Fc                # the neck pulls 2 back: attraction
    sim = neck_pair(True, "1", compress)
    assert sim.extract("id").tolist() == ([1, 2] if compress == "yes" else [2, 3])
    assert np.array_equal(sim.extract("f"), ref)
    assert sim.contact_stats()["neck_contacts"] == 1


def test_a_deleted_partner_leaves_no_force_and_no_stale_history():
    sim = neck_pair(False, "2")
    assert sim.state.n == 1 and np.all(sim.extract("f") == 0.0)
    # deleted before any run, and a new sphere takes id 2 and the old partner's place at
    # once: a fresh contact at a gap (no neck, no force), as if the two had never touched
    sim = make_sim("model jkr/general tangential history")
    sim.add_particles([[0, 0, 0], [2 * R - NECK.delta_c, 0, 0]], radius=R, density=RHO)
    sim.dt = 1e-7
    sim.run(1)
    assert sim.contact_stats()["contacts"] == 1
    sim.command("group gone id 2")
    sim.command("delete_atoms group gone")
    sim.add_particles([[2 * R + 0.5 * NECK.delta_c, 0, 0]], radius=R, density=RHO)
    assert sim.extract("id").tolist() == [1, 2]
    sim.run(0)
    assert np.all(sim.extract("f") == 0.0) and sim.contact_stats()["neck_contacts"] == 0


def test_a_run_after_deletion_matches_one_without_the_deleted_particles():
    """Hertz with tangential history, an oblique impact in progress when a far particle is
    deleted: the rest of the run is the run where it was never there. That run recomputes
    its forces at the second run's set-up too (a neutral ``fix viscous 0`` changes what the
    forces were computed for), so the two make the same operations: equal bit for bit."""
    def script(extra, forget=False):
        sim = make_sim("model hertz tangential history", gamma=None)
        if extra:
            sim.add_particles([[0.03, 0.03, 0.03]], radius=R, density=RHO)
        sim.add_particles([[0, 0, 0], [1.9723e-3, 3e-4, 0]], radius=R, density=RHO,
                          v=[[0.05, 0, 0], [-0.05, 0.02, 0]])      # 5 µm overlap
        sim.command("fix integr all nve/sphere")
        sim.dt = 1e-7
        sim.run(300)
        if extra:
            sim.command("group far id 1")
            sim.command("delete_atoms group far")
        else:
            sim.command("fix v0 all viscous 0")
        if forget:
            sim.neighbor.hist[:] = 0.0
        sim.run(300)
        return sim
    ref, sim = script(False), script(True)
    assert sim.contact_stats()["contacts"] == 1
    for name in ("x", "v", "omega", "f"):
        assert np.array_equal(ref.extract(name), sim.extract(name)), name
    # the history mattered: forgotten, the tangential spring starts again from zero
    lost = script(False, forget=True)
    assert not np.allclose(lost.extract("omega"), ref.extract("omega"), rtol=1e-3, atol=0)


@pytest.mark.parametrize("line,needle", [
    ("delete_atoms regoin ball", "did you mean region?"),
    ("delete_atoms porosity ball 0.1 12345", "'porosity' is not available yet"),
    ("delete_atoms region ball compres no", "did you mean compress?"),
    ("delete_atoms region ball compress maybe", "allowed: no, yes"),
    ("delete_atoms region nothere", "unknown region ID 'nothere'"),
    ("delete_atoms group nothere", "unknown group 'nothere'"),
    ("delete_atoms overlap 0 all all", "cutoff > 0"),
    ("delete_atoms overlap 0.1 all", "expected 4 arguments"),
    ("delete_atoms region", "expected at least 2 arguments"),
])
def test_refusals(line, needle):
    sim = lattice_sim(n_side=2)
    sim.command("region ball sphere 0.5 0.5 0.5 0.3 units box")
    with pytest.raises(InputError, match=needle.replace("?", r"\?")):
        sim.command(line)
    assert sim.state.n == 8


def test_delete_atoms_needs_the_box():
    sim = Simulation(quiet=True)
    sim.command("region ball sphere 0.5 0.5 0.5 0.3 units box")
    with pytest.raises(InputError, match="needs the box"):
        sim.command("delete_atoms region ball")


def test_fix_adapt_reset_restores_the_right_particles_after_ids_are_compressed():
    """fix adapt ... reset yes keeps the original radii by id: compressing the ids must carry
    them to the new numbers (Fix.particles_renumbered), not onto other particles."""
    from jkrdem.script import ScriptRunner
    sim = lattice_sim()
    radius0 = sim.state.by_id("radius")
    radius0[::2] = 0.02                              # every other particle its own size
    sim.state.radius[np.argsort(sim.state.id)] = radius0
    sim.state.update_mass()
    runner = ScriptRunner(sim)
    runner.run_text("variable d atom 2.4*radius\nfix ad all adapt 1 atom diameter v_d reset yes\n"
                    "timestep 1e-9\nrun 1\n", "in.adapt")
    sim.command("region low block 0 1 0 1 0 0.5 units box")
    sim.command("delete_atoms region low")          # ids 1..125 -> the upper half, renumbered
    sim.command("unfix ad")
    # the survivors are the old ids whose z >= 0.5, in order; their radii are back
    c = (np.arange(5) + 0.5) / 5
    x = np.stack(np.meshgrid(c, c, c, indexing="ij"), axis=-1).reshape(-1, 3)
    old_ids = np.flatnonzero(x[:, 2] > 0.5) + 1      # z = 0.5 lies on the region: deleted
    np.testing.assert_array_equal(sim.state.by_id("radius"), radius0[old_ids - 1])
