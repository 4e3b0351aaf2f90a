"""Equal-style formulas: precedence as LAMMPS, functions, comparisons, and the errors."""
import math
import re

import numpy as np
import pytest

from jkrdem import InputError
from jkrdem.script import Formula, Variables


def ev(text, **vars_):
    v = Variables()
    for name, value in vars_.items():
        v.define([name, "equal", str(value)])
    return v.evaluate(text)


@pytest.mark.parametrize("text, value", [
    ("1+2*3", 7), ("(1+2)*3", 9), ("2*3^2", 18), ("10-4-3", 3), ("2^3^2", 64),   # left-assoc
    ("-2^2", 4),                       # LAMMPS: unary minus binds tighter than ^
    ("2^-1", 0.5), ("-(2^2)", -4), ("7%3", 1), ("-7%3", -1), ("8/4/2", 1),
    ("1e-5*2", 2e-5), (".5+1.", 1.5), ("2.5E+2", 250), ("PI", math.pi),
    ("1 < 2", 1), ("2 <= 1", 0), ("3 > 2 && 2 > 3", 0), ("3 > 2 || 2 > 3", 1), ("!0", 1),
    ("!5", 0), ("1 == 1.0", 1), ("1 != 1", 0), ("1+1 == 2", 1), ("0 || 0 && 1", 0),
    ("1 |^ 1", 0), ("1 |^ 0", 1), ("yes + on + true", 3),
])
def test_arithmetic_and_precedence(text, value):
    assert ev(text) == pytest.approx(value)


@pytest.mark.parametrize("text, value", [
    ("sqrt(16)", 4), ("exp(0)", 1), ("ln(exp(2))", 2), ("log(1000)", 3), ("abs(-3)", 3),
    ("sin(PI/2)", 1), ("cos(0)", 1), ("tan(0)", 0), ("asin(1)", math.pi / 2), ("acos(1)", 0),
    ("atan(1)*4", math.pi), ("atan2(1,1)", math.pi / 4), ("floor(-1.5)", -2), ("ceil(1.2)", 2),
    ("round(2.5)", 3), ("round(-2.5)", -2), ("min(3,4)", 3), ("max(3, 4)", 4),
    ("sqrt(max(9, 4)) + min(1, 2)^2", 4),
])
def test_functions(text, value):
    assert ev(text) == pytest.approx(value)


def test_variables_in_formulas_are_v_names_and_reevaluated():
    v = Variables()
    v.define(["a", "equal", "2"])
    v.define(["b", "equal", "v_a*3"])
    assert v.evaluate("v_b + 1") == 7
    v.define(["a", "equal", "5"])                 # equal variables are re-evaluated when used
    assert v.evaluate("v_b") == 15
    v.define(["n", "index", "4"])
    assert v.evaluate("v_n^2") == 16              # index values are read as numbers


@pytest.mark.parametrize("text, message", [
    ("1 +", "expected a number, a name or '(' but found the end of the formula"),
    ("(1+2", "missing ')'"),
    ("2 3", "unexpected '3'"),
    ("2 # 3", "unexpected character '#'"),
    ("sqrt(1, 2)", "sqrt() takes 1 argument, got 2"),
    ("1 ** 2", "expected a number"),
])
def test_syntax_errors(text, message):
    with pytest.raises(InputError) as err:
        Formula(text)
    assert message in str(err.value) and text in str(err.value)


def test_unknown_function_suggests_the_closest():
    with pytest.raises(InputError) as err:
        Formula("sqr(2)")
    assert "unknown function 'sqr()'" in str(err.value)
    assert str(err.value).endswith("did you mean sqrt?")


@pytest.mark.parametrize("text, message", [
    ("1/0", "divide by 0"), ("5%0", "modulo by 0"), ("sqrt(-1)", "sqrt() of a negative"),
    ("ln(0)", "ln() of a value <= 0"), ("asin(2)", "outside -1..1"), ("0^-1", "negative power"),
    ("(-8)^0.5", "not a real number"), ("exp(1000)", "not finite"),
])
def test_evaluation_errors(text, message):
    with pytest.raises(InputError, match=re.escape(message)):
        ev(text)


def test_undefined_names_suggest_defined_ones():
    v = Variables()
    v.define(["radius", "equal", "0.001"])
    with pytest.raises(InputError) as err:
        v.evaluate("2*v_radus")
    assert str(err.value) == ("undefined variable 'radus' (as 'v_radus' in a formula); "
                              "did you mean v_radius?")
    with pytest.raises(InputError) as err:     # bare variable names are not allowed (LAMMPS)
        v.evaluate("2*radius")
    assert "a variable is written v_radius there" in str(err.value)
    assert str(err.value).endswith("did you mean v_radius?")


def test_self_reference_is_an_error_not_a_recursion_crash():
    v = Variables()
    v.define(["a", "equal", "v_a+1"])
    with pytest.raises(InputError, match="refers to itself"):
        v.evaluate("v_a")


def test_a_cycle_through_others_names_the_whole_cycle():
    v = Variables()
    v.define(["a", "equal", "v_b"])
    v.define(["b", "equal", "2*v_c"])
    v.define(["c", "equal", "v_a"])
    with pytest.raises(InputError, match="refers to itself: a -> b -> c -> a"):
        v.evaluate("v_a")


def _chain(length, style="equal"):
    v = Variables()
    v.define(["v0", style, "1"])
    for i in range(1, length + 1):
        v.define([f"v{i}", style, f"v_v{i - 1}+1"])
    return v


def test_a_long_chain_of_equal_variables_is_not_a_self_reference():
    # issue 11: a chain of 39 was refused as "refers to itself"
    assert _chain(39).evaluate("v_v39") == 40.0
    assert _chain(99).evaluate("v_v99") == 100.0


def test_a_chain_beyond_the_nesting_limit_says_so_rather_than_crashing():
    with pytest.raises(InputError, match="more than 100 nested variables"):
        _chain(400).evaluate("v_v400")


def test_boolean_formulas_compare_words():
    v = Variables()
    assert v.evaluate_boolean("jkr == jkr") == 1.0
    assert v.evaluate_boolean("hertz == jkr") == 0.0
    assert v.evaluate_boolean("hertz != jkr && 2 > 1") == 1.0
    assert v.evaluate_boolean("(1 < 2) && !(3 < 2)") == 1.0
    with pytest.raises(InputError, match="compared with the number"):
        v.evaluate_boolean("jkr == 1")
    with pytest.raises(InputError, match="cannot be used with '<'"):
        v.evaluate_boolean("jkr < 2")


def test_per_atom_evaluation_with_numpy():
    f = Formula("sqrt(vx*vx + 4) > 2")
    out = f.evaluate(lambda name: np.array([0.0, 1.0, -2.0]), array=True)
    assert out.tolist() == [0.0, 1.0, 1.0]


def test_a_word_variable_in_a_formula_is_named():
    v = Variables(command_line={"MODEL": ["jkr"]})
    with pytest.raises(InputError) as err:
        v.evaluate("v_MODEL + 1")
    assert str(err.value) == "variable 'MODEL' (index) is 'jkr', which is not a number"


@pytest.mark.parametrize("text, message", [
    ("(" * 3000 + "1" + ")" * 3000, "more than 64 deep"),       # issue 11: was a RecursionError
    ("-" * 3000 + "1", "more than 64 deep"),
    ("sqrt(" * 70 + "1" + ")" * 70, "more than 64 deep"),
    ("1" + "+1" * 3000, "chains more than 256 operations"),
])
def test_a_formula_beyond_the_nesting_limits_is_an_input_error(text, message):
    with pytest.raises(InputError, match=message):
        Variables().evaluate(text)


def test_formulas_within_the_limits_evaluate():
    assert Variables().evaluate("(" * 64 + "1" + ")" * 64) == 1.0
    assert Variables().evaluate("1" + "+1" * 255) == 256.0


def test_deep_formulas_in_a_long_chain_of_variables_are_an_input_error():
    v = Variables()
    v.define(["v0", "equal", "1"])
    for i in range(1, 100):
        v.define([f"v{i}", "equal", "(" * 60 + f"v_v{i - 1}" + ")" * 60 + "+1" * 190])
    with pytest.raises(InputError, match="too many nested variables and operations"):
        v.evaluate("v_v99")
