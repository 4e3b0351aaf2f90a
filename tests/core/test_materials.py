"""Material properties: names, shapes, symmetry, range checks and the seed's modulus limit."""
import numpy as np
import pytest

from jkrdem.core.errors import InputError, PhysicsError
from jkrdem.core.materials import ALIASES, PROPERTIES, Materials
from jkrdem.core.units import get_units


@pytest.fixture
def si() -> Materials:
    return Materials(get_units("si"))


def test_property_kinds_match_liggghts():
    assert PROPERTIES["youngsModulus"] == "peratomtype"
    assert PROPERTIES["coefficientFriction"] == "peratomtypepair"
    assert PROPERTIES["characteristicVelocity"] == "scalar"
    assert ALIASES == {"cohesionEnergySurfaceDensity": "cohesionEnergyDensity"}


def test_per_type_values_and_strings(si):
    si.set("youngsModulus", "peratomtype", ["5e6", 1e7])
    e = si.per_type("youngsModulus", 2)
    assert e.dtype == np.float64 and e.tolist() == [5e6, 1e7]


def test_per_type_returns_a_copy(si):
    si.set("poissonsRatio", "peratomtype", [0.3])
    si.per_type("poissonsRatio", 1)[0] = 0.0
    assert si.per_type("poissonsRatio", 1)[0] == 0.3


def test_flat_pair_form_without_leading_n(si):
    si.set("coefficientFriction", "peratomtypepair", [0.1, 0.2, 0.2, 0.3])
    assert si.per_pair("coefficientFriction", 2).tolist() == [[0.1, 0.2], [0.2, 0.3]]


def test_flat_pair_form_with_leading_n(si):
    si.set("coefficientFriction", "peratomtypepair", ["2", "0.1", "0.2", "0.2", "0.3"])
    assert si.per_pair("coefficientFriction", 2).tolist() == [[0.1, 0.2], [0.2, 0.3]]


def test_single_type_pair_with_leading_n(si):
    si.set("coefficientRestitution", "peratomtypepair", [1, 0.5])
    assert si.per_pair("coefficientRestitution", 1).tolist() == [[0.5]]


def test_nested_and_ndarray_pair_forms(si):
    si.set("coefficientFriction", "peratomtypepair", [[0.1, 0.2], [0.2, 0.3]])
    si.set("workOfAdhesion", "peratomtypepair", np.array([[0.1, 0.2], [0.2, 0.3]]))
    assert np.array_equal(si.per_pair("coefficientFriction", 2), si.per_pair("workOfAdhesion", 2))


def test_pair_wrong_count_and_leading_n_mismatch(si):
    with pytest.raises(InputError, match="N\\*N"):
        si.set("coefficientFriction", "peratomtypepair", [0.1, 0.2, 0.3])
    with pytest.raises(InputError, match="N\\*N"):
        si.set("coefficientFriction", "peratomtypepair", [3, 0.1, 0.2, 0.2, 0.3])


def test_pair_not_square(si):
    with pytest.raises(InputError, match="square"):
        si.set("coefficientFriction", "peratomtypepair", [[0.1, 0.2], [0.2]])


def test_asymmetric_matrix_names_the_entries(si):
    with pytest.raises(InputError) as err:
        si.set("coefficientFriction", "peratomtypepair", [2, 0.1, 0.2, 0.25, 0.3])
    assert "(1,2)" in str(err.value) and "(2,1)" in str(err.value)
    assert "0.2" in str(err.value) and "0.25" in str(err.value)


def test_symmetry_tolerates_rounding(si):
    si.set("coefficientFriction", "peratomtypepair", [[0.1, 0.3], [0.1 + 0.2, 0.3]])
    assert si.has("coefficientFriction")


def test_alias_is_stored_under_canonical_name(si):
    si.set("cohesionEnergySurfaceDensity", "peratomtypepair", [0.05])
    assert si.has("cohesionEnergyDensity") and si.has("cohesionEnergySurfaceDensity")
    assert si.per_pair("cohesionEnergyDensity", 1).tolist() == [[0.05]]
    assert si.unused() == []


def test_unknown_property_suggests(si):
    with pytest.raises(InputError) as err:
        si.set("youngModulus", "peratomtype", [1e7])
    assert "youngModulus" in str(err.value) and "did you mean youngsModulus" in str(err.value)
    assert err.value.token == "youngModulus"


def test_wrong_kind(si):
    with pytest.raises(InputError) as err:
        si.set("coefficientFriction", "peratomtype", [0.5])
    assert "peratomtypepair" in str(err.value) and err.value.token == "peratomtype"


def test_bad_number_names_the_token(si):
    with pytest.raises(InputError) as err:
        si.set("poissonsRatio", "peratomtype", ["0.3", "0,25"])
    assert "'0,25'" in str(err.value) and err.value.token == "0,25"


def test_non_finite_refused(si):
    with pytest.raises(InputError, match="finite"):
        si.set("poissonsRatio", "peratomtype", ["nan"])


def test_scalar_needs_exactly_one_value(si):
    with pytest.raises(InputError, match="exactly one"):
        si.set("characteristicVelocity", "scalar", [1.0, 2.0])
    si.set("characteristicVelocity", "scalar", ["0.5"])
    assert si.scalar("characteristicVelocity") == 0.5


def test_empty_and_nested_per_type_refused(si):
    with pytest.raises(InputError):
        si.set("poissonsRatio", "peratomtype", [])
    with pytest.raises(InputError, match="flat"):
        si.set("poissonsRatio", "peratomtype", [[0.3]])


@pytest.mark.parametrize("name, kind, values, where", [
    ("youngsModulus", "peratomtype", [1e7, -1.0], "type 2"),
    ("poissonsRatio", "peratomtype", [0.5], "type 1"),
    ("poissonsRatio", "peratomtype", [-1.0], "type 1"),
    ("coefficientRestitution", "peratomtypepair", [0.05], "type pair (1,1)"),
    ("coefficientRestitution", "peratomtypepair", [1.01], "type pair (1,1)"),
    ("coefficientFriction", "peratomtypepair", [[0.1, -0.2], [-0.2, 0.1]], "type pair (1,2)"),
    ("coefficientRollingFriction", "peratomtypepair", [-0.1], "type pair (1,1)"),
    ("cohesionEnergyDensity", "peratomtypepair", [-1.0], "type pair (1,1)"),
    ("workOfAdhesion", "peratomtypepair", [-1.0], "type pair (1,1)"),
    ("characteristicVelocity", "scalar", [0.0], "characteristicVelocity"),
])
def test_out_of_range_values(si, name, kind, values, where):
    with pytest.raises(PhysicsError) as err:
        si.set(name, kind, values)
    assert name in str(err.value) and where in str(err.value)
    assert not si.has(name)


def test_restitution_one_accepted_and_range_in_message(si):
    si.set("coefficientRestitution", "peratomtypepair", [1.0])
    with pytest.raises(PhysicsError) as err:
        si.set("coefficientRestitution", "peratomtypepair", [0.05])
    assert "> 0.05 and <= 1" in str(err.value)
    assert si.per_pair("coefficientRestitution", 1).tolist() == [[1.0]]


def test_zero_friction_and_cohesion_accepted(si):
    si.set("coefficientFriction", "peratomtypepair", [0.0])
    si.set("workOfAdhesion", "peratomtypepair", [0.0])
    assert si.per_pair("workOfAdhesion", 1).tolist() == [[0.0]]


def test_setting_twice_overwrites(si):
    si.set("poissonsRatio", "peratomtype", [0.3])
    si.set("poissonsRatio", "peratomtype", [0.2, 0.25])
    assert si.per_type("poissonsRatio", 2).tolist() == [0.2, 0.25]


def test_youngs_limit_si():
    m = Materials(get_units("si"))
    m.set("youngsModulus", "peratomtype", [5e6])
    with pytest.raises(PhysicsError) as err:
        m.set("youngsModulus", "peratomtype", [1e7, 4.9e6])
    text = str(err.value)
    assert "type 2" in text and "4.9e+06" in text and "5e+06" in text and "si" in text
    assert "soft_particles yes" in text
    assert m.per_type("youngsModulus", 1).tolist() == [5e6]   # refused value not stored


def test_youngs_limit_cgs():
    m = Materials(get_units("cgs"))
    m.set("youngsModulus", "peratomtype", [1e6])
    with pytest.raises(PhysicsError, match="soft_particles"):
        m.set("youngsModulus", "peratomtype", [4e5])


def test_soft_particles_turns_limit_into_one_warning():
    m = Materials(get_units("si"), soft_particles=True)
    m.set("youngsModulus", "peratomtype", [1e5])
    m.validate()
    assert len(m.warnings) == 1 and "type 1" in m.warnings[0] and "soft_particles" in m.warnings[0]


def test_validate_rechecks_after_soft_particles_switched_off():
    m = Materials(get_units("si"), soft_particles=True)
    m.set("youngsModulus", "peratomtype", [1e5])
    m.soft_particles = False
    with pytest.raises(PhysicsError, match="soft_particles"):
        m.validate()


def test_missing_property_with_and_without_needed_by(si):
    with pytest.raises(InputError) as err:
        si.per_pair("coefficientFriction", 2)
    assert "missing material property 'coefficientFriction'" in str(err.value)
    with pytest.raises(InputError) as err:
        si.per_pair("coefficientFriction", 2, needed_by="tangential model history")
    assert ("missing material property 'coefficientFriction' needed by tangential model history; "
            "define it with: fix ID all property/global coefficientFriction peratomtypepair N"
            in str(err.value))
    with pytest.raises(InputError, match="characteristicVelocity scalar"):
        si.scalar("characteristicVelocity", needed_by="normal model hooke")


def test_type_count_mismatch(si):
    si.set("poissonsRatio", "peratomtype", [0.3, 0.3])
    si.set("coefficientFriction", "peratomtypepair", [0.5])
    with pytest.raises(InputError, match="defined for 2 types but the box has 3"):
        si.per_type("poissonsRatio", 3)
    with pytest.raises(InputError, match="defined for 2 types but the box has 1"):
        si.per_type("poissonsRatio", 1)
    with pytest.raises(InputError, match="defined for 1 types but the box has 2"):
        si.per_pair("coefficientFriction", 2)


def test_reading_with_wrong_accessor(si):
    si.set("poissonsRatio", "peratomtype", [0.3])
    with pytest.raises(InputError, match="peratomtype"):
        si.per_pair("poissonsRatio", 1)


def test_unused_and_mark_used(si):
    si.set("youngsModulus", "peratomtype", [1e7])
    si.set("poissonsRatio", "peratomtype", [0.3])
    si.set("cohesionEnergySurfaceDensity", "peratomtypepair", [0.1])
    si.per_type("youngsModulus", 1)
    si.mark_used("cohesionEnergySurfaceDensity")
    assert si.unused() == ["poissonsRatio"]


def test_has_unknown_name_is_false(si):
    assert not si.has("notAProperty") and not si.has("youngsModulus")


def test_units_by_name():
    assert Materials("cgs").units.min_youngs_modulus == 5e5
