"""``coarsegraining ℓ [model_check error|warn|off] [adhesion_scaling linear|quadratic]``
(contact-models.md §8) and ``Simulation.set_coarse_graining``: the skin ×ℓ, the JKR work of
adhesion ×ℓ (×ℓ² with ``adhesion_scaling quadratic``) in the coefficient tables of pairs and
walls, hertz unchanged, a log line per scaling, and ``model_check`` for the models without a
known scaling (rolling friction, bonds, sjkr). The insertion commands read
``sim.coarse_graining`` for the radii they insert (not tested here)."""
import dataclasses
import json

import h5py
import pytest

from jkrdem import InputError, Simulation
from jkrdem.contact import coefficients as C
from jkrdem.core.coarse_graining import CoarseGraining
from jkrdem.io import restart

GAMMA = 0.05

HEAD = ("units si", "atom_style granular", "boundary f f f")
BOX = ("region reg block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box", "create_box 1 reg")
MATERIALS = (
    "fix m1 all property/global youngsModulus peratomtype 1e7",
    "fix m2 all property/global poissonsRatio peratomtype 0.25",
    "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
    "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
)
ATOMS = ("create_atoms 1 single 0 0 0", "create_atoms 1 single 0.003 0 0",
         "set type 1 diameter 0.002 density 2500")


def sim_after(*lines):
    sim = Simulation(quiet=True)
    for line in lines:
        sim.command(line)
    return sim


def jkr_sim(cg_line=None, extra=()):
    lines = list(HEAD) + ([cg_line] if cg_line else []) + list(BOX) + list(MATERIALS) + [
        f"fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 {GAMMA}",
        "pair_style gran model jkr tangential history", "pair_coeff * *",
        "fix floor all wall/gran model jkr tangential history primitive type 1 zplane -0.005",
        *ATOMS, *extra, "run 0"]
    return sim_after(*lines)


@pytest.mark.parametrize("scaling, power", [(None, 1), ("linear", 1), ("quadratic", 2)])
def test_jkr_work_of_adhesion_scales_in_pair_and_wall_tables(scaling, power):
    line = "coarsegraining 2" + (f" adhesion_scaling {scaling}" if scaling else "")
    sim = jkr_sim(line)
    w = 2 * GAMMA * 2.0 ** power
    assert sim.coarse_graining.factor == 2.0
    assert sim.pair.coef[0, 0, C.W] == pytest.approx(w, rel=1e-15)
    assert sim.fixes["floor"].coef[0, 0, C.W] == pytest.approx(w, rel=1e-15)
    ref = jkr_sim()
    assert ref.pair.coef[0, 0, C.W] == pytest.approx(2 * GAMMA, rel=1e-15)
    # everything but the adhesion is unchanged (hertz needs no scaling)
    for col in range(C.NCOEF):
        if col not in (C.W, C.C_JKR):
            assert sim.pair.coef[0, 0, col] == ref.pair.coef[0, 0, col]


def test_log_states_each_scaling():
    sim = jkr_sim("coarsegraining 2")
    text = "\n".join(sim.messages)
    assert "coarsegraining 2: radii of inserted particles x 2" in text
    assert "coarsegraining 2: neighbour skin 0.001 -> 0.002" in text
    assert "coarsegraining 2: JKR work of adhesion w x 2" in text and "l^2 = 4" in text
    assert "coarsegraining 2: hertz and hooke contacts unchanged" in text
    # the start-up summary then reports the scaled w = 0.2
    assert any("w = 0.2;" in m for m in sim.messages)


@pytest.mark.parametrize("order", ["neighbor first", "coarsegraining first"])
def test_skin_is_scaled_whatever_the_order(order):
    lines = ["neighbor 0.0005 bin", "coarsegraining 3"]
    if order == "coarsegraining first":
        lines.reverse()
    sim = sim_after(*HEAD, *lines, *BOX)
    assert sim.neighbor.skin == pytest.approx(0.0015, rel=1e-15)


def test_api_call_twice_does_not_compound_and_units_keep_it():
    sim = Simulation(quiet=True)
    sim.set_coarse_graining(2.0)
    sim.set_coarse_graining(4.0)
    assert sim.neighbor.skin == pytest.approx(0.004, rel=1e-15)
    sim = sim_after("coarsegraining 2 model_check warn", "units cgs", *BOX)
    assert sim.coarse_graining == CoarseGraining(2.0, model_check="warn")
    assert sim.neighbor.skin == pytest.approx(0.2, rel=1e-15)
    assert sim.materials.coarse_graining is sim.coarse_graining      # held in one place


ROLLING = ("fix m6 all property/global coefficientRollingFriction peratomtypepair 1 0.1",
           "pair_style gran model hertz tangential history rolling_friction cdt",
           "pair_coeff * *")


def rolling_lines(cg_line):
    return (*HEAD, cg_line, *BOX, *MATERIALS, *ROLLING, *ATOMS, "run 0")


def test_model_check_error_refuses_rolling_friction_by_default():
    with pytest.raises(InputError) as err:
        sim_after(*rolling_lines("coarsegraining 2"))
    text = str(err.value)
    assert "rolling_friction cdt" in text and "no known coarse-graining scaling" in text
    assert "model_check warn" in text


def test_model_check_warn_and_off():
    sim = sim_after(*rolling_lines("coarsegraining 2 model_check warn"))
    warned = [m for m in sim.messages if m.startswith("WARNING") and "rolling_friction cdt" in m]
    assert len(warned) == 1 and "no known coarse-graining scaling" in warned[0]
    sim = sim_after(*rolling_lines("coarsegraining 2 model_check off"))
    assert not [m for m in sim.messages if "no known coarse-graining scaling" in m
                and m.startswith("WARNING")]
    # l = 1 is no coarse-graining: nothing to check
    sim_after(*rolling_lines("coarsegraining 1"))


def test_model_check_covers_bonds():
    bond = ("fix b1 all property/global radiusMultiplierBond peratomtypepair 1 1",
            "fix b2 all property/global normalBondStiffnessPerUnitArea peratomtypepair 1 1e10",
            "fix b3 all property/global tangentialBondStiffnessPerUnitArea peratomtypepair 1 1e10",
            "fix b4 all property/global createDistanceBond peratomtypepair 1 0.0025",
            "fix b5 all property/global maxDistanceBond peratomtypepair 1 0.003",
            "fix b6 all property/global tsCreateBond scalar 1",
            "pair_style gran model hertz tangential history cohesion bond dampingBond off",
            "pair_coeff * *")
    with pytest.raises(InputError, match="cohesion bond"):
        sim_after(*HEAD, "coarsegraining 2", *BOX, *MATERIALS, *bond, *ATOMS, "run 0")


@pytest.mark.parametrize("line, words", [
    ("coarsegraining 0", "must be a finite number > 0, got 0"),
    ("coarsegraining -2", "must be a finite number > 0, got -2"),
    ("coarsegraining two", "bad number 'two'"),
    ("coarsegraining", "expected 1 to 5 arguments"),
    ("coarsegraining 2 model_check warning", "unknown model_check value 'warning'"),
    ("coarsegraining 2 modelcheck warn", "unknown coarsegraining keyword 'modelcheck'"),
    ("coarsegraining 2 adhesion_scaling cubic", "unknown adhesion_scaling value 'cubic'"),
])
def test_bad_coarsegraining_lines(line, words):
    with pytest.raises(InputError) as err:
        sim_after(line)
    text = str(err.value)
    assert words in text and "\n" not in text
    assert text.startswith("coarsegraining: ")


def test_the_setting_is_one_validated_value():
    cg = CoarseGraining(2, adhesion_scaling="quadratic")
    assert cg.factor == 2.0 and isinstance(cg.factor, float) and cg.active
    assert cg.adhesion_power == 2 and cg.adhesion_factor == 4.0 and cg.volume_factor == 8.0
    assert not CoarseGraining().active and CoarseGraining().adhesion_factor == 1.0
    with pytest.raises(InputError, match="finite number > 0"):
        CoarseGraining(float("nan"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        cg.factor = 3.0


def test_restart_keeps_the_setting_in_the_old_layout(tmp_path):
    path = tmp_path / "cg.h5"
    sim = sim_after(*HEAD, "coarsegraining 2 model_check warn adhesion_scaling quadratic", *BOX,
                    *ATOMS, f"write_restart {path}")
    with h5py.File(path, "r") as h:
        assert json.loads(h.attrs["coarse_graining"]) == [2.0, 2.0, 2, "warn"]
    back = sim_after(f"read_restart {path}")
    assert back.coarse_graining == sim.coarse_graining
    assert back.neighbor.skin == sim.neighbor.skin


def test_restart_with_two_factors_takes_the_adhesion_one(tmp_path):
    """Older versions held ℓ twice; files where the two differ still read."""
    path = tmp_path / "cg.h5"
    sim_after(*HEAD, "coarsegraining 2", *BOX, *ATOMS, f"write_restart {path}")
    with h5py.File(path, "r+") as h:
        h.attrs["coarse_graining"] = json.dumps([3.0, 2.0, 1, "error"])
    restart.seal_restart(path)
    back = sim_after(f"read_restart {path}")
    assert back.coarse_graining == CoarseGraining(2.0)
    assert any("differs from 2 for adhesion" in m for m in back.messages)
