"""A throw-away cohesion model declared and registered from this test module, not from src/:
the proof that a new sub-model needs its own module and one registration line, no shared file.

``cohesion test/const`` (a "/" in the name on purpose: the kernel-cache name must stay a file
name): a constant attraction F0 (``testAttractionForce``, per type pair) while the surfaces are
closer than D (``testAttractionRange``, scalar), touching or not, through the beyond-contact
hook; one history column counts the steps in contact (setting ``testCount on|off``).

Closed forms: with the spheres at rest and e = 1 the normal force is the Hertz spring
(4/3)E*·sqrt(R*δ)·δ (0 while apart) minus F0; under F0 alone two spheres at rest approach as
s(t) = s0 − F0 (1/m1 + 1/m2) t²/2, which velocity Verlet integrates exactly (constant force).
"""
from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
from numba import njit

import jkrdem
from helpers import RHO, e_star, make_sim, normal_force_on_1, place_pair, set_gap
from jkrdem.contact import compose, registry
from jkrdem.contact.declare import (Coefficient, DeclarationError, Keyword, Property, SubModel)
from jkrdem.walls import CylinderWall, PlaneWall

F0 = 2.0e-4              # N
D = 1.0e-4               # m, the reach beyond touch
R1, R2 = 1e-3, 1.5e-3


def _force_per_pair(model, materials, ntypes):
    return materials.per_pair("testAttractionForce", ntypes, needed_by="cohesion test/const")


def _count_flag(model, materials, ntypes):
    return 1.0 if model.option("testCount") == "on" else 0.0


def _reach(c, r_star, touch):
    return c[RANGE_COL]


DECLARATION = SubModel(
    "cohesion", "test/const", __name__,
    keywords=(Keyword("testCount", ("on", "off"), "on"),),
    properties=(Property("testAttractionForce", "peratomtypepair", 0.0, False, units="force"),
                Property("testAttractionRange", "scalar", 0.0, False, units="length")),
    coefficients=(Coefficient("TEST_F0", _force_per_pair, "attraction F0"),
                  Coefficient("TEST_RANGE", lambda m, mat, n: mat.scalar("testAttractionRange"),
                              "reach D"),
                  Coefficient("TEST_COUNT", _count_flag, "1: count the steps in contact")),
    history=("COUNT",), reach=_reach, beyond=True, coarse_graining=False)
F0_COL = DECLARATION.coef_columns["TEST_F0"]
RANGE_COL = DECLARATION.coef_columns["TEST_RANGE"]
COUNT_COL = DECLARATION.coef_columns["TEST_COUNT"]
COUNT = DECLARATION.history_columns["COUNT"]
COHESION = False         # all of it through the beyond-contact hook, touching or not
BOND = False
BEYOND = True


@njit(cache=True, inline="always")
def force(delta, r, ri, rj, R, c, h, update):
    return 0.0


@njit(cache=True, inline="always")
def near(rsq, ri, rj, h, c):
    reach = ri + rj + c[RANGE_COL]
    return rsq < reach * reach


@njit(cache=True, inline="always")
def surface_force(delta, r, ri, rj, R, m, vn, vt0, vt1, vt2, h, c, dt, update):
    if delta >= 0.0:
        if update and c[COUNT_COL] != 0.0:
            h[COUNT] += 1.0
    elif -delta >= c[RANGE_COL]:
        return False, 0.0, 0.0, 0.0, 0.0
    return True, -c[F0_COL], 0.0, 0.0, 0.0


@njit(cache=True, inline="always")
def bond(dx0, dx1, dx2, rsq, ri, rj, vi0, vi1, vi2, vj0, vj1, vj2, wi0, wi1, wi2, wj0, wj1, wj2,
         h, c, dt, update, create):
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


MODEL = "model hertz tangential history cohesion test/const"


@pytest.fixture
def registered(monkeypatch):
    """The one registration line; undone afterwards so other tests see the built-ins only."""
    import sys
    monkeypatch.setenv("JKRDEM_NO_PRECOMPILE", "1")   # the helper process cannot import us
    decl = registry.register(sys.modules[__name__])
    yield decl
    registry.unregister(decl)


def const_sim(model=MODEL, **kw):
    sim = make_sim(model, e=1.0, gamma=None, **kw)
    sim.set_property("testAttractionForce", "peratomtypepair", [[F0]])
    sim.set_property("testAttractionRange", "scalar", D)
    return sim


def hertz(delta, r_star, es):
    return 4.0 / 3.0 * es * math.sqrt(r_star * delta) * delta


@pytest.mark.parametrize("gap", [-2e-5, 0.0, 0.5 * D, 0.99 * D, 1.5 * D])
def test_pair_force_is_hertz_minus_the_constant(registered, gap):
    """1e-12 relative (one rounding of the Hertz term); exactly F0 while apart within D (the
    beyond-contact hook), exactly nothing beyond it."""
    sim = const_sim()
    place_pair(sim, R1, R2, gap=gap)
    sim.run(0)
    expected = hertz(-gap, R1 * R2 / (R1 + R2), e_star()) if gap < 0 else 0.0
    expected -= F0 if gap < D else 0.0
    assert normal_force_on_1(sim) == pytest.approx(expected, rel=1e-12, abs=0.0)
    f = sim.extract("f")
    assert np.all(f[:, 1:] == 0.0) and f[0, 0] == -f[1, 0]


def test_history_column_counts_steps_in_contact_and_outlives_it(registered):
    """The declared column (9, the cohesion block) counts update steps while touching; the
    neighbour layer keeps it (first column of the block) after the spheres part, within reach."""
    sim = const_sim()
    place_pair(sim, R1, R2, gap=-1e-5)
    sim.run(7)
    col = DECLARATION.history_columns["COUNT"]
    assert sim.neighbor.hist.shape[1] == col + 1
    assert sim.neighbor.hist[:, col].max() == 7.0
    set_gap(sim, R1, R2, 0.5 * D)
    sim.run(3)
    assert sim.neighbor.hist[:, col].max() == 7.0
    assert normal_force_on_1(sim) == pytest.approx(-F0, rel=1e-14)


def test_declared_keyword_reaches_the_coefficients(registered):
    sim = const_sim(MODEL + " settings testCount off")
    assert "testCount off" in sim.pair.model.describe()
    place_pair(sim, R1, R2, gap=-1e-5)
    sim.run(4)
    assert sim.neighbor.hist[:, COUNT].max() == 0.0


def test_two_spheres_pulled_together_follow_the_closed_form(registered):
    """Velocity Verlet is exact for a constant force, so s(t) = s0 − F0(1/m1 + 1/m2)t²/2 holds
    to rounding (1e-9 of the gap travelled)."""
    sim = const_sim()
    s0 = 0.9 * D
    place_pair(sim, R1, R2, gap=s0)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-5
    steps = 200
    sim.run(steps)
    m1, m2 = (4 / 3 * math.pi * r ** 3 * RHO for r in (R1, R2))
    t = steps * sim.dt
    moved = F0 * (1 / m1 + 1 / m2) * t * t / 2
    assert moved < s0                     # still apart: the hook alone acted
    x = sim.extract("x")
    gap = x[1, 0] - x[0, 0] - R1 - R2
    assert s0 - gap == pytest.approx(moved, rel=1e-9)


@pytest.mark.parametrize("height", [0.5 * D, 1.5 * D])
def test_primitive_walls_act_within_reach(registered, height):
    """A plane and a cylinder wall: F0 towards the wall within D of it, nothing beyond."""
    sim = const_sim()
    sim.add_particles([[0.0, 0.0, R1 + height], [0.0, 0.02 - R1 - height, 0.03]], radius=R1,
                      density=RHO)
    sim.add_fix(PlaneWall("floor", MODEL, "zplane", 0.0, material_type=1))
    sim.add_fix(CylinderWall("tube", MODEL, "zcylinder", 0.02, 0.0, 0.0, material_type=1))
    sim.run(0)
    f = sim.extract("f")
    want = F0 if height < D else 0.0
    assert f[0, 2] == pytest.approx(-want, rel=1e-14, abs=0.0)
    assert f[1, 1] == pytest.approx(want, rel=1e-14, abs=0.0)


@pytest.mark.parametrize("height", [0.5 * D, 1.5 * D])
def test_mesh_wall_acts_within_reach(registered, height):
    from jkrdem.walls import shapes
    from jkrdem.walls.mesh import MeshSurface, TriangleMesh
    from jkrdem.walls.mesh_wall import MeshWall
    sim = const_sim()
    tris = shapes.rectangle((-0.01, -0.01, 0.0), (0.02, 0, 0), (0, 0.02, 0), 2, 2)
    sim.add_fix(MeshSurface("m", TriangleMesh(tris, 1)))
    sim.add_fix(MeshWall("w", MODEL, ["m"]))
    sim.add_particles([[0.001, 0.002, R1 + height]], radius=R1, density=RHO)
    sim.run(0)
    want = F0 if height < D else 0.0
    assert sim.extract("f")[0, 2] == pytest.approx(-want, rel=1e-14, abs=0.0)


def test_reach_comes_from_the_declaration(registered):
    """No special case in table.max_reach: the neighbour reach is the declared one."""
    from jkrdem.contact.table import max_reach
    sim = const_sim()
    place_pair(sim, R1, R2, gap=0.5 * D)
    sim.run(0)
    assert max_reach(sim.pair.model, sim.pair.coef, R2) == D


def test_cache_name_has_no_path_characters(registered):
    module = compose.compose("hertz", "history", "off", "test/const")
    name = module.__name__
    assert "/" not in name and "test_const" in name
    assert module.__file__.startswith(str(compose._cache_folder()))


def test_declared_property_range_is_checked(registered):
    sim = const_sim()
    with pytest.raises(jkrdem.PhysicsError, match="testAttractionForce.*must be > 0"):
        sim.set_property("testAttractionForce", "peratomtypepair", [[-1.0]])


def test_unregistered_model_is_unknown():
    with pytest.raises(jkrdem.InputError, match="cohesion model"):
        jkrdem.parse_model(MODEL)


# -- declarations that contradict their module fail when registered --------------------------

_GOOD = '''
from numba import njit
from jkrdem.contact.declare import SubModel
from jkrdem.contact.cohesion._nobond import BEYOND, bond, near, surface_force
COHESION = True
BOND = False
DECLARATION = SubModel("cohesion", "{name}", __name__, history=("COUNT",))
COUNT = 9

@njit
def force(delta, r, ri, rj, R, c, h, update):
    h[{column}] += 1.0
    return 0.0
'''


def _module(tmp_path, monkeypatch, name, text):
    import importlib
    monkeypatch.syspath_prepend(str(tmp_path))
    (tmp_path / f"{name}.py").write_text(textwrap.dedent(text))
    return importlib.import_module(name)


def test_undeclared_history_column_is_refused(tmp_path, monkeypatch):
    """numba has no bounds checks: a column the kernel writes but did not declare would
    overwrite another contact's row, so it is refused at registration."""
    module = _module(tmp_path, monkeypatch, "bad_column_model",
                     _GOOD.format(name="bad/column", column="10"))
    with pytest.raises(DeclarationError, match="writes history column 10"):
        registry.register(module)
    assert "bad/column" not in registry.names("cohesion")


def test_consistent_declaration_registers(tmp_path, monkeypatch):
    module = _module(tmp_path, monkeypatch, "good_column_model",
                     _GOOD.format(name="good/column", column="COUNT"))
    decl = registry.register(module)
    try:
        assert registry.get("cohesion", "good/column") is decl and decl.row_length == 10
    finally:
        registry.unregister(decl)


def test_missing_function_is_refused(tmp_path, monkeypatch):
    text = _GOOD.format(name="bad/missing", column="COUNT").replace(", near", "")
    with pytest.raises(DeclarationError, match="lacks near"):
        registry.register(_module(tmp_path, monkeypatch, "bad_missing_model", text))


def test_duplicate_names_are_refused():
    with pytest.raises(DeclarationError, match="declared twice"):
        SubModel("cohesion", "x", "m", coefficients=(Coefficient("A", None), Coefficient("A", None)))
    with pytest.raises(DeclarationError, match="declared twice"):
        SubModel("cohesion", "x", "m", history=("A", "A"))
    with pytest.raises(DeclarationError, match="no reach"):
        SubModel("cohesion", "x", "m", beyond=True)


@pytest.mark.parametrize("name", registry.BUILTIN)
def test_every_shipped_model_writes_only_the_history_columns_it_declares(name):
    """The shipped models are registered at import without reading their sources (start-up
    time); this reads them, as registration does for every other model."""
    import importlib

    from jkrdem.contact.declare import check_module
    module = importlib.import_module(name)
    check_module(module.DECLARATION, module, read_source=True)
