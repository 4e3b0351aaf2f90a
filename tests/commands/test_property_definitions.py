"""A material property is set by one ``fix property/global`` (issue 11: two fixes for the same
property, or for two names of it, used to be accepted and the last one won; LIGGGHTS refuses
"There is already a fix that registers a variable of the same name")."""
import pytest

from jkrdem import InputError, Simulation
from jkrdem.script import ScriptRunner

BOX = """\
units si
region reg block 0 0.01 0 0.01 0 0.01 units box
create_box 1 reg
fix m1 all property/global youngsModulus peratomtype 5e6
"""


def run(text: str) -> ScriptRunner:
    runner = ScriptRunner(Simulation(quiet=True))
    runner.run_text(BOX + text, "in.props")
    return runner


def test_a_second_fix_for_the_same_property_is_refused_at_its_line():
    with pytest.raises(InputError) as err:
        run("fix m9 all property/global youngsModulus peratomtype 1e7\n")
    text = str(err.value)
    assert "in.props:5" in text and "fix m1 already sets" in text and "unfix m1" in text


def test_two_names_of_one_property_in_two_fixes_are_refused():
    with pytest.raises(InputError, match="another name of it"):
        run("fix c1 all property/global cohesionEnergyDensity peratomtypepair 1 0.05\n"
            "fix c2 all property/global cohesionEnergySurfaceDensity peratomtypepair 1 0.07\n")


def test_the_same_id_replaces_the_definition():
    runner = run("fix m1 all property/global youngsModulus peratomtype 1e7\n")
    assert runner.sim.materials.per_type("youngsModulus", 1)[0] == pytest.approx(1e7)


def test_after_unfix_the_property_may_be_set_again():
    runner = run("unfix m1\nfix m2 all property/global youngsModulus peratomtype 2e7\n")
    assert runner.sim.materials.per_type("youngsModulus", 1)[0] == pytest.approx(2e7)
