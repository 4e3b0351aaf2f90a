
import pytest

from helpers import W, JKRTheory, e_star, make_sim, normal_force_on_1, place_pair, set_gap


def test_startup_summary_states_what_the_inputs_mean():
    sim = make_sim("model jkr/general tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=1e-5)
    sim.dt = 1.712273e-5
    sim.run(0)
    text = "\n".join(sim.messages)
    th = JKRTheory(W, e_star(), 0.5e-3)
    assert f"E* = {e_star():.6g}" in text and "w = 0.1" in text
    assert f"F_c = {th.Fc:.6g}" in text and f"a_0 = {th.a0:.6g}" in text
    assert f"delta_c = {th.delta_c:.6g}" in text
    assert "Rayleigh time 8.5613" in text  # bench README: 8.5614e-5 and "= 20% of the Rayleigh time" in text


def test_timestep_above_rayleigh_time_warns_loudly():
    sim = make_sim("model hertz tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=1e-3)
    sim.dt = 2e-4
    sim.run(1)
    assert sum("very likely unstable" in m for m in sim.messages) == 2     # at start and end


def test_neighbour_cutoff_covers_the_neck_beyond_the_skin():
    """Skin far smaller than δ_c: the list must still reach a pair held at −0.95 δ_c, because
    its cutoff includes the largest break distance."""
    r = 1e-3
    th = JKRTheory(W, e_star(), r / 2)
    sim = make_sim("model jkr/general tangential history", skin=1e-3 * th.delta_c)
    place_pair(sim, r, r, gap=-1e-7)
    sim.run(1)
    set_gap(sim, r, r, 0.95 * th.delta_c)
    sim.run(1)
    expected = float(th.force(th.a_hat_of_delta(-0.95 * th.delta_c)))
    assert normal_force_on_1(sim) == pytest.approx(expected, abs=1e-8 * th.Fc)
    assert sim.neighbor.reach >= th.delta_c * (1 - 1e-12)
