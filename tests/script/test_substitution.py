"""$x, ${name}, $(expr) substitution, variable styles and -var precedence (LAMMPS rules)."""
import re

import pytest

from jkrdem import InputError
from jkrdem.script import Variables


def make(*definitions, command_line=None):
    v = Variables(command_line=command_line)
    for d in definitions:
        v.define(d.split())
    return v


def test_the_three_forms():
    v = make("a index 7", "name string hello", "d equal 0.002")
    assert v.substitute("x $a ${name} $(v_d*1000) ${d}") == "x 7 hello 2 0.002"
    assert v.substitute("$(1/3:%.3f) $(2*PI:%10.4e) $(1/4)") == "0.333 6.2832e+00 0.25"
    assert v.substitute("$(1/3)") == "0.33333333333333331483"      # LAMMPS default %.20g
    assert v.substitute("$((1+2)*3)") == "9"                            # nested parentheses


def test_no_substitution_inside_quotes():
    # LAMMPS substitutes nothing between quotes on the line; print/if/include do it themselves
    v = make("a index 7")
    assert v.substitute("""print "$a" '${a}' $a \"\"\"$a\"\"\" """) == \
        """print "$a" '${a}' 7 \"\"\"$a\"\"\" """


def test_substituted_text_is_not_scanned_again():
    v = Variables()
    v.define(["s", "string", "'${x}'"])              # single quotes keep ${x} literal
    assert v.value("s") == "'${x}'"
    assert v.substitute("${s}") == "'${x}'"        # and the inserted text is not scanned


def test_string_variables_substitute_when_defined():
    v = make("eta equal 8.5e7")
    v.define(["normal", "string", "jkr 1e7 ${eta} 0.25 0.05"])
    assert v.value("normal") == "jkr 1e7 85000000 0.25 0.05"


def test_equal_format_is_15_significant_digits():
    v = make("x equal 1/3", "big equal 2^60", "i equal 3*4")
    assert v.substitute("${x} ${big} ${i}") == "0.333333333333333 1.15292150460685e+18 12"


def test_undefined_variable_suggests_a_defined_one():
    v = make("length equal 1", "width equal 2")
    with pytest.raises(InputError) as err:
        v.substitute("region box block 0 ${lenght} 0 1 0 1")
    assert str(err.value) == "undefined variable 'lenght'; did you mean length?"
    with pytest.raises(InputError, match="undefined variable 'q'$"):
        v.substitute("$q")


@pytest.mark.parametrize("text, message", [
    ("${abc", "missing '}'"), ("$(1+2", "missing ')'"), ("x $", "'$' at the end"),
    ("$ x", "not a variable reference"), ("$(1:%d)", "bad format '%d'"),
])
def test_malformed_references(text, message):
    with pytest.raises(InputError, match=re.escape(message)):
        make("abc index 1").substitute(text)


def test_index_and_loop_variables_and_next():
    v = make("i index a b c", "n loop 3", "m loop 8 10 pad")
    with pytest.raises(InputError, match="same style"):
        v.next(["i", "n"])
    seen = []
    while True:
        seen.append(v.substitute("$i $n $m"))
        if v.next(["i"]) | v.next(["n", "m"]):     # one style per next command (LAMMPS)
            break
    assert seen == ["a 1 08", "b 2 09", "c 3 10"]
    assert "i" not in v and "n" not in v and "m" not in v     # exhausted ones are deleted


def test_redefinition_rules():
    v = make("i index 1", "s string one", "e equal 1", "l loop 2")
    v.define("i index 5".split())            # an existing index variable is kept (LAMMPS)
    v.define("l loop 9".split())
    v.define("s string two".split())          # string and equal are replaced
    v.define("e equal 2".split())
    assert v.substitute("$i $l $s $e") == "1 1 two 2"
    with pytest.raises(InputError, match=r"cannot redefine variable 'i' \(index\) as equal"):
        v.define("i equal 3".split())
    v.define("i delete".split())
    v.define("i equal 3".split())
    assert v.value("i") == "3"
    v.define("nothing delete".split())       # deleting an unknown variable is no error


def test_command_line_variables_win():
    v = make("MODEL index hertz", "NSTEP equal 100", "T string x",
             command_line={"MODEL": ["jkr"], "NSTEP": ["20"], "T": ["a", "b"]})
    assert v.substitute("${MODEL} ${NSTEP} $T") == "jkr 20 a"
    assert len(v.notes) == 2 and "NSTEP" in v.notes[0] and "kept" in v.notes[0]
    assert not v.next(["T"]) and v.value("T") == "b"     # -var with values is an index list


def test_getenv(monkeypatch):
    monkeypatch.setenv("JKRDEM_TEST_VALUE", "42")
    v = make("e getenv JKRDEM_TEST_VALUE", "u getenv JKRDEM_SURELY_UNSET_XYZ")
    assert v.substitute("$e|${u}|") == "42||"


def test_atom_variables_refuse_substitution_but_keep_the_formula():
    v = make("vmag atom sqrt(vx*vx+vy*vy+vz*vz)")
    assert v.formula("vmag") == "sqrt(vx*vx+vy*vy+vz*vz)"
    with pytest.raises(InputError, match="one value per particle"):
        v.substitute("${vmag}")
    with pytest.raises(InputError, match="one value per particle"):
        v.evaluate("v_vmag*2")


@pytest.mark.parametrize("definition, message", [
    ("x", "expected at least 2 arguments"),
    ("x equal", "takes one word, got 0"),
    ("x equal 1 + 2", 'put it in quotes: variable x equal "1 + 2"'),
    ("x equals 1", "unknown variable style 'equals'"),
    ("x python f", "not supported"),
    ("x loop 0", "bad loop range"),
    ("x loop a", "bad integer 'a'"),
    ("x index", "needs at least one value"),
    ("x-y equal 1", "only letters, digits and underscores"),
    ("x equal 2*(3", "missing ')'"),             # formula syntax is checked where defined
])
def test_bad_definitions(definition, message):
    with pytest.raises(InputError) as err:
        make(definition)
    assert message in str(err.value)
