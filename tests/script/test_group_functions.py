"""LAMMPS group functions in formulas (count mass xcm vcm fcm bound ke gyration, with an
optional region) against numpy over the extracted state.

Tolerances: rel 1e-12 — the engine and numpy sum the same few doubles in other orders, so
they differ by a few ulps; anything wrong (a missing weight, wrapped positions, a mean instead
of a sum) is off by far more.
"""
import numpy as np
import pytest

from helpers import make_sim
from jkrdem import InputError

REL = 1e-12
L = 0.02            # periodic box length along x


def random_sim(boundary=("f", "f", "f")):
    sim = make_sim("model hertz tangential history", gamma=None, boundary=boundary)
    rng = np.random.default_rng(7)
    n = 9
    sim.add_particles(rng.uniform(-0.04, 0.04, (n, 3)), radius=rng.uniform(1e-3, 2e-3, n),
                      density=2500.0, v=rng.normal(0, 1, (n, 3)))
    sim.state.f[:] = rng.normal(0, 1e-3, (n, 3))       # forces as a run would leave them
    sim.define_group("odd", sim.state.index_of([1, 3, 5, 7, 9]))
    sim.state.permute(rng.permutation(n))              # rows are not in id order
    sim.command("variable unused delete")              # starts the script layer (variables)
    return sim


def value(sim, formula):
    return sim.variables.evaluate(formula)


def numpy_values(sim, sel):
    """Independent values over the particles (id order) selected by the boolean ``sel``."""
    m, x, v, f = (sim.extract(k)[sel] for k in ("mass", "x", "v", "f"))
    M = m.sum()
    xcm = (m[:, None] * x).sum(0) / M
    return {"count": sel.sum(), "mass": M, "xcm": xcm, "vcm": (m[:, None] * v).sum(0) / M,
            "fcm": f.sum(0), "ke": 0.5 * (m * (v ** 2).sum(1)).sum(),
            "gyration": np.sqrt((m * ((x - xcm) ** 2).sum(1)).sum() / M),
            "min": x.min(0), "max": x.max(0)}


def check_all(sim, group, sel, region=""):
    r = f",{region}" if region else ""
    ref = numpy_values(sim, sel)
    assert value(sim, f"count({group}{r})") == ref["count"]
    assert value(sim, f"mass({group}{r})") == pytest.approx(ref["mass"], rel=REL)
    assert value(sim, f"ke({group}{r})") == pytest.approx(ref["ke"], rel=REL)
    assert value(sim, f"gyration({group}{r})") == pytest.approx(ref["gyration"], rel=REL)
    for d, axis in enumerate("xyz"):
        for fn in ("xcm", "vcm", "fcm"):
            assert value(sim, f"{fn}({group},{axis}{r})") == pytest.approx(ref[fn][d], rel=REL)
        assert value(sim, f"bound({group},{axis}min{r})") == ref["min"][d]
        assert value(sim, f"bound({group},{axis}max{r})") == ref["max"][d]


def test_group_functions_equal_numpy_for_all_and_a_group():
    sim = random_sim()
    ids = sim.extract("id")
    check_all(sim, "all", np.ones(ids.size, bool))
    check_all(sim, "odd", ids % 2 == 1)
    # fcm is the total force (LAMMPS), not a mean: the sum over the group
    assert value(sim, "fcm(odd,z)") == pytest.approx(sim.extract("f")[ids % 2 == 1, 2].sum(),
                                                     rel=REL)


def test_group_functions_with_a_region():
    sim = random_sim()
    sim.command("region half block -0.05 0.05 -0.05 0.05 -0.05 0.0 units box")
    x, ids = sim.extract("x"), sim.extract("id")
    below = x[:, 2] <= 0.0
    assert 0 < below.sum() < ids.size and 0 < (below & (ids % 2 == 1)).sum()
    check_all(sim, "all", below, region="half")
    check_all(sim, "odd", below & (ids % 2 == 1), region="half")


def test_group_functions_in_formulas_variables_and_atom_style():
    sim = random_sim()
    x, m = sim.extract("x"), sim.extract("mass")
    xcm = (m * x[:, 0]).sum() / m.sum()
    sim.command("variable zc equal xcm(all,z)")
    sim.command('variable spread equal "2*(bound(all,xmax)-bound(all, xmin))+count(odd)"')
    sim.command("variable dx atom x-xcm(all,x)")
    assert sim.variables.number("zc") == pytest.approx((m * x[:, 2]).sum() / m.sum(), rel=REL)
    assert sim.variables.number("spread") == pytest.approx(
        2 * (x[:, 0].max() - x[:, 0].min()) + 5, rel=REL)
    dx = sim.variables.evaluate_atom("dx")[np.argsort(sim.state.id)]
    np.testing.assert_allclose(dx, x[:, 0] - xcm, rtol=REL, atol=REL * 0.04)
    assert sim.variables.evaluate_boolean("count(all) == 9 && mass(odd) < mass(all)") == 1.0
    assert sim.variables.substitute("$(count(odd):%.1f)") == "5.0"


def test_empty_selection():
    sim = random_sim()
    sim.command("region far block 1 2 1 2 1 2 units box")
    for f in ("count(all,far)", "mass(all,far)", "xcm(all,x,far)", "vcm(odd,y,far)",
              "fcm(all,z,far)", "ke(all,far)", "gyration(all,far)"):
        assert value(sim, f) == 0.0
    sim.command("variable b equal bound(all,zmax,far)")
    assert np.isnan(sim.variables.number("b"))     # no extreme of nothing, as compute reduce


def test_xcm_unwrapped_and_continuous_across_a_periodic_boundary():
    """Two free spheres drift +x through the periodic face at x = L/2: the wrapped mean jumps
    by L, the unwrapped centre of mass moves on at the drift speed (LAMMPS xcm). Their speeds
    differ so that the list is rebuilt (a common drift moves no pair), which wraps them."""
    sim = make_sim("model hertz tangential history", gamma=None, boundary=("p", "f", "f"),
                   lo=(-L / 2, -0.05, -0.05), hi=(L / 2, 0.05, 0.05))
    u = 2.5                                        # equal masses: the mean of 2 and 3 m/s
    sim.add_particles([[L / 2 - 0.004, 0.0, 0.0], [L / 2 - 0.001, 0.01, 0.0]], radius=5e-4,
                      density=2500.0, v=[[2.0, 0, 0], [3.0, 0, 0]])
    sim.command("fix nve all nve/sphere")
    sim.dt = 1e-5
    x0 = value(sim, "xcm(all,x)")
    prev = x0
    for k in range(1, 6):
        sim.run(50)                                # 1.25 mm a chunk
        xc = value(sim, "xcm(all,x)")
        t = k * 50 * sim.dt
        assert xc == pytest.approx(x0 + u * t, rel=1e-9)  # round-off of 250 drift steps
        assert abs(xc - prev - u * 50 * sim.dt) < 1e-9    # no jump of L
        prev = xc
    image = sim.extract("image")
    assert image[:, 0].tolist() == [1, 1]          # both crossed
    x, m = sim.extract("x"), sim.extract("mass")
    xu = x[:, 0] + image[:, 0] * L
    assert x[:, 0].max() < L / 2                   # wrapped into the box
    assert xc == pytest.approx((m * xu).sum() / m.sum(), rel=REL)
    assert value(sim, "gyration(all)") == pytest.approx(
        np.sqrt((m * ((np.c_[xu, x[:, 1:]] - [xc, 0.005, 0]) ** 2).sum(1)).sum() / m.sum()),
        rel=1e-9)
    # bound() is of the wrapped centres, as LAMMPS
    assert value(sim, "bound(all,xmax)") == x[:, 0].max()


@pytest.mark.parametrize("formula, message, suggestion", [
    ("xcm(alll,z)", "unknown group 'alll'", "all"),
    ("xcm(all,zz)", "unknown dimension in xcm() 'zz'", "z"),
    ("bound(all,zmaxx)", "unknown direction in bound() 'zmaxx'", "zmax"),
    ("bound(all,z)", "unknown direction in bound() 'z'", None),
    ("xcm(all)", "xcm() takes xcm(group,x|y|z[,region])", None),
    ("count(all,top,x)", "count() takes count(group[,region])", None),
    ("count()", "got 0 arguments", None),
    ("xcm(all,z,tpo)", "unknown region ID 'tpo'", "top"),
    ("xcmm(all,z)", "unknown function 'xcmm()'", "xcm"),
    ("gyration(all+1)", "must be an ID or keyword word", None),
    ("vcm(all,(x))", "are words (IDs, x|y|z ...), not formulas", None),
    ("angmom(all,x)", "group function 'angmom()' is not available", None),
])
def test_bad_group_function_calls(formula, message, suggestion):
    sim = random_sim()
    sim.command("region top block -0.05 0.05 -0.05 0.05 0 0.05 units box")
    with pytest.raises(InputError) as err:
        sim.variables.evaluate(formula)
    assert message in err.value.message
    assert (err.value.suggestion or None) == suggestion


def test_bad_words_refused_where_the_variable_is_defined():
    sim = random_sim()
    with pytest.raises(InputError, match="unknown dimension in fcm"):
        sim.command("variable f equal fcm(all,w)")
    sim.command("variable later equal count(grains)")       # groups may come later, as LAMMPS
    with pytest.raises(InputError, match="unknown group 'grains'"):
        sim.variables.number("later")
    sim.define_group("grains", sim.group_rows("odd"))
    assert sim.variables.number("later") == 5
