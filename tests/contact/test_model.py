"""The model grammar: parsing, defaults, round trip and every refusal."""
import dataclasses

import pytest

from jkrdem.contact.model import NORMAL_MODELS, ContactModel, parse_model
from jkrdem.core.errors import InputError
from jkrdem.core.materials import PROPERTIES


def err_text(tokens) -> tuple[InputError, str]:
    with pytest.raises(InputError) as err:
        parse_model(tokens)
    return err.value, str(err.value)


def test_settings_word_optional_and_order_free():
    a = parse_model("model jkr/general tangential history settings tangential_damping off "
                    "breakAt pulloff frictionLimit hertz")
    b = parse_model("model jkr/general frictionLimit hertz tangential_damping off breakAt pulloff")
    c = parse_model(["model", "jkr/general", "tangential", "history", "breakAt", "pulloff",
                     "frictionLimit", "hertz", "tangential_damping", "off"])
    assert a == b == c
    assert (a.tangential_damping, a.break_at, a.friction_limit) == (False, "pulloff", "hertz")


def test_model_types_in_any_order():
    a = parse_model("model hertz tangential no_history cohesion off rolling_friction off "
                    "surface default limitForce on")
    b = parse_model("model hertz surface default rolling_friction off cohesion off "
                    "tangential no_history settings limitForce on")
    assert a == b and a.tangential == "no_history" and a.limit_force


@pytest.mark.parametrize("normal, friction", [
    ("hooke", "hertz"), ("hertz", "hertz"), ("jkr", "hertz"), ("jkr/general", "thornton")])
def test_defaults(normal, friction):
    m = parse_model(f"model {normal}")
    assert m == ContactModel(normal)
    assert (m.tangential, m.tangential_damping, m.limit_force, m.friction_limit, m.break_at,
            m.disable_normal_when_bonded) == ("history", True, False, friction, "critical", False)
    assert m.is_jkr == (normal in ("jkr", "jkr/general"))


def test_explicit_default_equals_implicit():
    assert parse_model("model jkr/general frictionLimit thornton") == parse_model("model jkr/general")


def test_model_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        parse_model("model hertz").normal = "jkr"


def test_describe():
    assert parse_model("model jkr/general").describe() == (
        "model jkr/general tangential history settings tangential_damping on frictionLimit "
        "thornton breakAt critical disableNormalWhenBonded off")
    assert parse_model("model hertz limitForce on").describe() == (
        "model hertz tangential history settings tangential_damping on limitForce on "
        "disableNormalWhenBonded off")


@pytest.mark.parametrize("text", [
    "model hooke", "model hertz tangential no_history limitForce on tangential_damping off",
    "model jkr frictionLimit thornton", "model jkr/general breakAt pulloff frictionLimit hertz"])
def test_describe_round_trips(text):
    m = parse_model(text)
    assert parse_model(m.describe()) == m


def test_required_properties():
    assert parse_model("model hertz").required_properties() == [
        ("youngsModulus", "normal model hertz"), ("poissonsRatio", "normal model hertz"),
        ("coefficientRestitution", "normal model hertz"),
        ("coefficientFriction", "tangential model history")]
    hooke = dict(parse_model("model hooke tangential no_history").required_properties())
    assert hooke["characteristicVelocity"] == "normal model hooke"
    assert hooke["coefficientFriction"] == "tangential model no_history"
    jkr = [p for p, _ in parse_model("model jkr").required_properties()]
    assert "cohesionEnergyDensity" not in jkr and "workOfAdhesion" not in jkr


def test_required_names_are_material_properties():
    for normal in NORMAL_MODELS:
        m = parse_model(f"model {normal}")
        for name in [p for p, _ in m.required_properties()] + list(m.adhesion_property_names()):
            assert name in PROPERTIES


def test_adhesion_property_names():
    assert parse_model("model jkr").adhesion_property_names() == (
        "cohesionEnergyDensity", "workOfAdhesion")
    assert parse_model("model jkr/general").adhesion_property_names() == (
        "cohesionEnergyDensity", "workOfAdhesion")
    assert parse_model("model hertz").adhesion_property_names() == ()


def test_missing_model_word():
    err, text = err_text("hertz tangential history")
    assert err.token == "hertz" and "'model'" in text
    err, text = err_text("")
    assert "'model'" in text


def test_missing_normal_name():
    err, text = err_text("model")
    assert err.token == "model" and "jkr/general" in text


def test_unknown_normal_model_is_case_sensitive_but_suggests():
    err, text = err_text("model Hertz")
    assert err.token == "Hertz" and "unknown normal model 'Hertz'" in text
    assert "did you mean hertz" in text


def test_unknown_tangential_model():
    err, text = err_text("model hertz tangential histroy")
    assert err.token == "histroy" and "did you mean history" in text


def test_unknown_other_model_types():
    err, text = err_text("model hertz cohesion sjrk")
    assert err.token == "sjrk" and "unknown cohesion model 'sjrk'" in text
    assert "did you mean sjkr" in text
    err, text = err_text("model hertz surface rough")
    assert err.token == "rough" and "allowed: default" in text


def test_model_type_twice():
    err, text = err_text("model hertz tangential history tangential no_history")
    assert err.token == "tangential" and "twice" in text


def test_model_type_without_name():
    err, text = err_text("model hertz tangential")
    assert err.token == "tangential" and "needs a model name" in text


def test_model_type_after_settings():
    err, text = err_text("model hertz settings limitForce on tangential history")
    assert err.token == "tangential" and "before the settings" in text


def test_settings_twice_and_second_normal_model():
    err, _ = err_text("model hertz settings limitForce on settings tangential_damping off")
    assert err.token == "settings"
    err, text = err_text("model hertz jkr")
    assert err.token == "jkr" and "second normal model" in text


def test_unknown_keyword_suggests_case_insensitively():
    err, text = err_text("model jkr/general settings breakat pulloff")
    assert err.token == "breakat"
    assert "unknown keyword 'breakat' for model jkr/general" in text
    assert "did you mean breakAt" in text
    assert ("allowed: breakAt, disableNormalWhenBonded, disableTangentialWhenBonded, "
            "frictionLimit, tangential_damping") in text


def test_limit_force_refused_for_jkr():
    for normal in ("jkr", "jkr/general"):
        err, text = err_text(f"model {normal} limitForce on")
        assert err.token == "limitForce" and "adhesive" in text
        assert "frictionLimit" in err.allowed and "limitForce" not in err.allowed


@pytest.mark.parametrize("text, token, model", [
    ("model hertz frictionLimit thornton", "frictionLimit", "hertz"),
    ("model hooke breakAt pulloff", "breakAt", "hooke"),
    ("model jkr breakAt pulloff", "breakAt", "jkr"),
])
def test_keyword_of_another_model(text, token, model):
    err, message = err_text(text)
    assert err.token == token and f"model {model}" in message and token not in err.allowed


def test_disable_normal_when_bonded():
    assert parse_model("model jkr disableNormalWhenBonded off") == parse_model("model jkr")
    err, text = err_text("model hertz disableNormalWhenBonded on")
    assert err.token == "disableNormalWhenBonded" and "cohesion bond" in text


def test_bad_value_lists_allowed():
    err, text = err_text("model hertz tangential_damping yes")
    assert err.token == "yes" and "allowed: off, on" in text
    err, text = err_text("model jkr/general breakAt Pulloff")
    assert err.token == "Pulloff" and "allowed: critical, pulloff" in text
    assert "did you mean pulloff" in text


def test_keyword_without_value():
    err, text = err_text("model jkr frictionLimit")
    assert err.token == "frictionLimit" and "needs a value" in text


def test_keyword_twice():
    err, text = err_text("model hertz limitForce on limitForce off")
    assert err.token == "limitForce" and "twice" in text


def test_direct_construction_is_validated():
    with pytest.raises(InputError, match="adhesive"):
        ContactModel("jkr", limit_force=True)
    with pytest.raises(InputError):
        ContactModel("hertz", friction_limit="thornton")
    with pytest.raises(InputError):
        ContactModel("jkr", break_at="pulloff")
    with pytest.raises(InputError, match="did you mean hertz"):
        ContactModel("hretz")
