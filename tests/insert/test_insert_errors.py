"""Every mistake in an insertion command is one InputError line naming the token, with the
allowed words and a suggestion where one is close."""
import pytest

from insert_helpers import FaceStub, box_sim, commands, square
from jkrdem import InputError

PTS = ("fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 "
       "radius constant 0.0005")
PDD = "fix pdd all particledistribution/discrete 15485867 1 pts1 1.0"
PACK = "fix ins all insert/pack seed 32452843 distributiontemplate pdd region box "
STREAM = ("fix ins all insert/stream seed 32452843 distributiontemplate pdd vel constant 0 0 -1 "
          "extrude_length 0.004 ")


def error(*lines):
    sim = box_sim()
    sim.add_fix(FaceStub("inface", square(0.03)))
    *ok, bad = lines
    commands(sim, "\n".join(ok))
    with pytest.raises(InputError) as err:
        sim.command(bad)
    return str(err.value)


def test_unknown_keyword_lists_the_allowed_ones_and_suggests():
    text = error(PTS, PDD, PACK + "overlapchek yes particles_in_region 10")
    assert text.startswith("fix: unknown insert/pack keyword 'overlapchek'; allowed: all_in, ")
    assert "particles_in_region" in text and text.endswith("did you mean overlapcheck?")


def test_missing_template():
    text = error(PTS, "fix pdd all particledistribution/discrete 15485867 1 pts2 1.0")
    assert text == ("fix: unknown particle template ID 'pts2'; allowed: pts1; did you mean pts1?")


def test_template_count_must_match():
    text = error(PTS, "fix pdd all particledistribution/discrete 15485867 2 pts1 1.0")
    assert "N = 2 needs 2 template/weight pairs, got 2 values" in text


def test_missing_distribution():
    text = error(PTS, PDD, "fix ins all insert/pack seed 32452843 distributiontemplate pd "
                           "region box particles_in_region 10")
    assert text == "fix: unknown distributiontemplate 'pd'; allowed: pdd; did you mean pdd?"


def test_missing_region():
    text = error(PTS, PDD, "fix ins all insert/pack seed 32452843 distributiontemplate pdd "
                           "region bx particles_in_region 10")
    assert text == "fix: unknown region ID 'bx'; allowed: box; did you mean box?"


def test_missing_face():
    text = error(PTS, PDD, STREAM + "nparticles 10 particlerate 100 insertion_face inface2")
    assert text == ("fix: unknown insertion_face mesh ID 'inface2'; allowed: inface; did you "
                    "mean inface?")


def test_face_that_is_no_mesh():
    text = error(PTS, PDD, STREAM + "nparticles 10 particlerate 100 insertion_face pdd")
    assert "insertion_face 'pdd' is not a mesh fix" in text


@pytest.mark.parametrize("bad, token", [
    (PACK + "particles_in_region 10 volumefraction_region 0.3", "'volumefraction_region'"),
    (PACK + "mass_in_region 0.1 particles_in_region 10", "'particles_in_region'"),
    (STREAM + "nparticles 10 mass 0.1 particlerate 100 insertion_face inface", "'mass'"),
    (STREAM + "nparticles 10 particlerate 100 massrate 0.1 insertion_face inface", "'massrate'"),
])
def test_conflicting_targets(bad, token):
    text = error(PTS, PDD, bad)
    assert "conflicting targets" in text and token in text


def test_pack_needs_a_target():
    assert "insert/pack needs a target" in error(PTS, PDD, PACK)


def test_keyword_given_twice():
    text = error(PTS, PDD, PACK + "all_in yes all_in no particles_in_region 10")
    assert "keyword 'all_in' is given twice" in text


def test_seed_comes_first():
    text = error(PTS, PDD, "fix ins all insert/pack distributiontemplate pdd region box")
    assert "insert/pack needs 'seed S' first, got 'distributiontemplate'" in text


def test_radius_style_suggestion():
    text = error("fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 "
                 "radius gausian 0.0005 0.00005")
    assert text.startswith("fix: unknown radius style 'gausian'; allowed: constant, gaussian, ")
    assert text.endswith("did you mean gaussian?")


def test_gaussian_too_wide():
    text = error("fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 "
                 "radius gaussian number 0.0005 0.0002")
    assert "mu - 3*sigma" in text


def test_mass_based_gaussian_refused():
    text = error("fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 "
                 "radius gaussian mass 0.0005 0.0001")
    assert "mass-based gaussian distribution is not implemented" in text


def test_template_needs_radius_and_density():
    text = error("fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500")
    assert "particletemplate/sphere needs 'radius'" in text


def test_template_type_must_exist():
    text = error("fix pts1 all particletemplate/sphere 15485863 atom_type 3 density constant 2500 "
                 "radius constant 0.001")
    assert "atom_type 3 is not one of the box's types 1..2" in text


def test_non_prime_seed_warns_once():
    sim = box_sim()
    commands(sim, PTS.replace("15485863", "1.") + "\n" + PDD.replace("15485867", "12"))
    warnings = [m for m in sim.messages if "not a prime" in m]
    assert len(warnings) == 1 and "seed 1." in warnings[0]


def test_region_beyond_a_fixed_face_is_refused_at_run():
    sim = box_sim(boundary="f f f")
    commands(sim, f"region big block -0.01 0.02 0 0.02 0 0.02 units box\n{PTS}\n{PDD}\n"
                  "fix ins all insert/pack seed 32452843 distributiontemplate pdd region big "
                  "particles_in_region 10")
    with pytest.raises(InputError, match="extends outside the box along x, a fixed boundary"):
        sim.run(1)
