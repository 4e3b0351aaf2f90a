"""Every user mistake is a JkrdemError whose one line names the token and, where sensible, the fix."""
import pytest

from jkrdem import InputError, JkrdemError, PhysicsError, Simulation
from jkrdem.commands import CommandRunner
from jkrdem.core.errors import SourceLocation

BOX = ["units si", "region reg block 0 0.01 0 0.01 0 0.01 units box", "create_box 1 reg"]
MATERIALS = [
    "fix m1 all property/global youngsModulus peratomtype 1e7",
    "fix m2 all property/global poissonsRatio peratomtype 0.25",
    "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
]


def failing(lines, line, cls=InputError):
    """Run ``lines``, then expect ``line`` to raise ``cls``; return its one-line message."""
    sim = Simulation(units="si", quiet=True)
    for ok in lines:
        sim.command(ok)
    with pytest.raises(cls) as err:
        sim.command(line)
    assert isinstance(err.value, JkrdemError)
    assert type(err.value) is cls
    return str(err.value)


def test_unknown_command_suggests_the_right_one():
    text = failing([], "pair_styl gran model hertz")
    assert text.startswith("unknown command 'pair_styl'; allowed: ")
    assert text.endswith("; did you mean pair_style?")


def test_unknown_fix_style():
    text = failing(BOX, "fix integr all nve/spher")
    assert text.startswith("fix: unknown fix style 'nve/spher'; allowed: adapt, ")
    assert " check/timestep/gran, " in text and " gravity, " in text and " nve/sphere, " in text
    assert text.endswith("did you mean nve/sphere?")


def test_misspelled_model_keyword_in_pair_style():
    text = failing(BOX, "pair_style gran model hertz tangential history limitForse on")
    assert text.startswith("pair_style: unknown keyword 'limitForse' for model hertz; allowed: ")
    assert text.endswith("did you mean limitForce?")


def test_unknown_normal_model_suggests_jkr():
    text = failing(BOX, "pair_style gran model jkrr tangential history")
    assert text == ("pair_style: unknown normal model 'jkrr'; allowed: hertz, hooke, jkr, "
                    "jkr/general; did you mean jkr?")


def test_pair_style_without_model_word():
    text = failing(BOX, "pair_style gran hertz tangential history")
    assert "needs the word 'model'" in text and "'hertz'" in text


def test_wrong_argument_count():
    text = failing(["region reg block 0 1 0 1 0 1 units box"], "create_box 1")
    assert text == "create_box: expected 2 arguments (create_box N regionID), got 1: 1"


def test_bad_number():
    assert failing([], "timestep abc") == ("timestep: bad number 'abc': expected the time step "
                                            "(a positive number)")
    assert "'-1e-7'" in failing([], "timestep -1e-7")
    assert "bad integer '1.5'" in failing(BOX, "run 1.5")


def test_missing_property_at_run_names_the_model_that_needs_it():
    lines = BOX + MATERIALS + ["pair_style gran model hertz tangential history", "pair_coeff * *",
                               "create_atoms 1 single 0.005 0.005 0.005 units box"]
    text = failing(lines, "run 0")
    assert text.startswith("run: missing material property 'coefficientFriction' needed by "
                           "tangential model history; define it with: fix ID all property/global "
                           "coefficientFriction peratomtypepair")


def test_youngs_modulus_below_the_si_limit():
    text = failing(BOX, "fix m1 all property/global youngsModulus peratomtype 1e6", PhysicsError)
    assert text.startswith("fix: youngsModulus of type 1 is 1e+06 Pa, below the limit 5e+06 Pa")
    assert "soft_particles yes" in text
    sim = Simulation(units="si", quiet=True)
    for line in BOX + ["soft_particles yes",
                       "fix m1 all property/global youngsModulus peratomtype 1e6"]:
        sim.command(line)   # the override is accepted


def test_asymmetric_pair_matrix():
    box2 = ["region reg block 0 1 0 1 0 1 units box", "create_box 2 reg"]
    text = failing(box2, "fix m3 all property/global coefficientRestitution peratomtypepair 2 "
                   "0.5 0.4 0.3 0.5")
    assert text == ("fix: material property 'coefficientRestitution' must be symmetric: entry "
                    "(1,2) = 0.4 differs from entry (2,1) = 0.3")
    text = failing(box2, "fix m3 all property/global coefficientRestitution peratomtypepair 2 "
                   "0.5 0.4 0.4")
    assert "peratomtypepair 2 needs N*N = 4 values after N, got 3" in text


def test_unknown_region_in_create_box():
    text = failing(["region reg block 0 1 0 1 0 1 units box"], "create_box 1 box")
    assert text.startswith("create_box: unknown region ID 'box'; allowed: reg")


def test_unknown_group_in_set():
    lines = BOX + ["create_atoms 1 single 0.005 0.005 0.005 units box", "group lower type 1"]
    text = failing(lines, "set group lowr diameter 0.002")
    assert text == "set: unknown group 'lowr'; allowed: all, lower; did you mean lower?"


def test_pair_coeff_takes_no_coefficients():
    lines = BOX + ["pair_style gran model hertz tangential history"]
    text = failing(lines, "pair_coeff 1 1 5.0")
    assert text.startswith("pair_coeff: LIGGGHTS takes no coefficients here")
    assert "fix property/global" in text and "pair_coeff 1 1 5.0" in text


def test_location_prefix():
    runner = CommandRunner(Simulation(units="si", quiet=True))
    with pytest.raises(InputError) as err:
        runner.execute("timestep abc   # a comment", SourceLocation("in.test", 7))
    assert str(err.value) == ("in.test:7: timestep: bad number 'abc': expected the time step "
                              "(a positive number)")
    with pytest.raises(InputError) as err:
        runner.execute("pair_styl gran", SourceLocation("in.test", 8))
    assert str(err.value).startswith("in.test:8: unknown command 'pair_styl'")


@pytest.mark.parametrize("lines, line, needle", [
    ([], "atom_style atomic", "unknown atom style 'atomic'"),
    ([], "units lj", "unknown unit system 'lj'"),
    ([], "boundary p p", "expected 3 arguments"),
    ([], "region r block 0 INF 0 1 0 1 units box", "region bound 'INF' is not supported yet"),
    ([], "region r block 0 1 0 1 0 1 units boxx", "did you mean box?"),
    ([], "region r block 0 1 0 1 0 1 side out", "unknown region keyword 'side'"),
    ([], "region r cone z 0 0 1 0 1", "unknown region style 'cone'"),
    ([], "region r block 1 0 0 1 0 1", "block xlo 1 must be below xhi 0"),
    ([], "neigh_modify delay 0 evry 1", "did you mean every?"),
    ([], "neighbor 0.001 multy", "unknown neighbor style 'multy'"),
    ([], "neigh_modify collection/interval 2 0.001 0.002", "needs 'neighbor SKIN multi' first"),
    (["neighbor 0.001 multi"], "neigh_modify collection/interval 2 0.002 0.001", "must increase"),
    (["neighbor 0.001 multi"], "neigh_modify collection/type 2 1", "needs 2 values after N"),
    ([], "soft_particles maybe", "unknown soft_particles setting 'maybe'"),
    (BOX, "fix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad",
     "unknown mesh for wall w 'cad'"),
    (BOX, "fix w all wall/gran model hertz tangential history mesh n_meshes 2 meshes cad",
     "n_meshes 2 but 1 mesh IDs follow 'meshes'"),
    (BOX, "fix w all wall/gran model hertz tangential history primitive zplane 0.0",
     "primitive wall needs 'type T'"),
    (BOX, "fix w all wall/gran model hertz tangential history primitive type 1 zplan 0.0",
     "did you mean zplane?"),
    (BOX, "fix w all wall/gran model hertz primitive type 1 zcylinder -0.05 0 0",
     "zcylinder radius must be positive"),
    (BOX, "fix w all wall/gran model hertz primitive type 1 zcylinder 0.05 0",
     "expected 6 arguments"),
    (BOX, "fix g all gravity 9.81 vektor 0 0 -1", "did you mean vector?"),
    (BOX, "fix g nogroup gravity 9.81 vector 0 0 -1", "unknown group 'nogroup'"),
    (BOX, "fix m all property/global youngsModulus peratomtyp 1e7", "did you mean peratomtype?"),
    (BOX, "fix m all property/global youngsModulu peratomtype 1e7", "did you mean youngsModulus?"),
    (BOX, "unfix nothere", "unknown fix ID 'nothere'"),
    (BOX, "set atom 3 diameter 0.002", "no particle has id 3"),
    (BOX, "group g type 2", "atom type 2 is not one of 1..1"),
    (BOX, "velocity all create 300 4928 dist unifrm", "did you mean uniform?"),
    (BOX, "create_atoms 1 single 0.02 0.005 0.005 units box", "point x = 0.02 is outside the box"),
    (BOX, "create_atoms 1 box", "needs a lattice"),
    (BOX, "run 10 upt", "did you mean upto?"),
    (BOX, "pair_style gran/hertz/history 266000.0 NULL 500.0 NULL 0.5 1",
     "the old pair style 'gran/hertz/history' is not supported"),
])
def test_refusals(lines, line, needle):
    assert needle in failing(lines, line)


def test_unterminated_quote():
    # Simulation.command runs the script front end, whose lexer words it this way
    assert 'unterminated double quote (")' in failing([], 'region r block 0 1 0 1 0 1 units "box')
