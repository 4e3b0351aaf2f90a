"""Logical lines, comments and words, as LAMMPS reads a script."""
import pytest

from jkrdem import InputError
from jkrdem.script import logical_lines, split_words, strip_comment


def texts(script):
    return [(ll.line, ll.text) for ll in logical_lines(script)]


def test_continuation_removes_the_ampersand_and_the_newline_only():
    script = ("fix ins all insert/pack seed 1 &\n"
              "\t\tregion bc &   \n"
              "   particles_in_region 10\n"
              "run 5\n")
    assert texts(script) == [(1, "fix ins all insert/pack seed 1 \t\tregion bc    particles_in_region"
                                 " 10"), (4, "run 5")]


def test_continuation_glues_words_when_the_next_line_has_no_leading_blank():
    # LAMMPS removes '&' and the line break and inserts nothing: "-1.0&" + "insertion" joins
    assert texts("vel constant 0 0 -1.0&\ninsertion_face f\n") == [
        (1, "vel constant 0 0 -1.0insertion_face f")]


def test_line_numbers_count_physical_lines_and_blank_lines():
    script = "# head\n\nunits si &\n  # a comment ending in &\n  x\natom_style sphere\n"
    lines = texts(script)
    assert lines == [(1, "# head"), (2, ""), (3, "units si   # a comment ending in   x"),
                     (6, "atom_style sphere")]
    # as in LAMMPS, '&' ends the physical line even inside a comment, which then runs on
    assert strip_comment(lines[2][1]) == "units si   "


def test_triple_quotes_span_lines():
    script = 'print """one\ntwo # not a comment\n  three"""\nrun 1\n'
    lines = texts(script)
    assert lines == [(1, 'print """one\ntwo # not a comment\n  three"""'), (4, "run 1")]
    assert split_words(strip_comment(lines[0][1])) == [
        "print", "one\ntwo # not a comment\n  three"]


def test_comments_outside_quotes_only():
    assert strip_comment("fix g all gravity 9.81 vector 0 0 -1 # down") == \
        "fix g all gravity 9.81 vector 0 0 -1 "
    assert strip_comment('print "a # b" # c') == 'print "a # b" '
    assert strip_comment("print 'it''s # here' #x") == "print 'it''s # here' "
    assert strip_comment("#only") == ""


def test_words_and_quotes():
    assert split_words('if "${a} == 1" then "print \'x y\'"  else') == [
        "if", "${a} == 1", "then", "print 'x y'", "else"]
    assert split_words("  a\tb   c  ") == ["a", "b", "c"]
    assert split_words('a"b c"') == ['a"b', 'c"']      # a quote inside a word is kept
    assert split_words("''") == [""]


@pytest.mark.parametrize("line", ['print "abc', "print 'abc", 'print """abc'])
def test_unterminated_quotes_are_errors(line):
    with pytest.raises(InputError, match="unterminated"):
        strip_comment(line)


def test_closing_quote_must_end_the_word():
    with pytest.raises(InputError, match="followed by a space"):
        split_words('print "a"b')


def test_windows_line_ends_and_form_feeds_do_not_shift_line_numbers():
    assert texts("units si &\r\n  \fx\r\nrun 1\r\n") == [(1, "units si   \fx"), (3, "run 1")]


@pytest.mark.parametrize("space", ["\u00a0", "\u202f", "\u2003", "\u200b", "\u3000"])
def test_a_unicode_space_inside_a_word_is_refused_not_split_at(space):
    # issue 11: Python's str.split() split "fix\u00a0nve" into two words silently
    with pytest.raises(InputError, match=f"U\\+{ord(space):04X}.*spaces and tabs only"):
        split_words(f"fix{space}m1 all gravity 9.81 vector 0 0 -1")


def test_a_unicode_space_inside_quotes_is_text():
    assert split_words('print "a\u00a0b"') == ["print", "a\u00a0b"]


def test_a_non_breaking_space_in_a_script_is_reported_at_its_line(tmp_path):
    from jkrdem import Simulation
    from jkrdem.script import ScriptRunner
    script = tmp_path / "in.nbsp"
    script.write_text("variable a equal 1\nfix\u00a0g all gravity 9.81 vector 0 0 -1\n")
    with pytest.raises(InputError) as err:
        ScriptRunner(Simulation(quiet=True)).run_file(str(script))
    assert "in.nbsp:2" in str(err.value) and "non-breaking space (U+00A0)" in str(err.value)


def test_a_byte_order_mark_at_the_start_of_a_file_is_not_a_word(tmp_path):
    from jkrdem import Simulation
    from jkrdem.script import ScriptRunner
    script = tmp_path / "in.bom"
    script.write_bytes(b"\xef\xbb\xbfvariable a equal 2\nprint 'a = ${a}'\n")
    sim = Simulation(quiet=True)
    runner = ScriptRunner(sim)
    runner.run_file(str(script))
    assert runner.variables.number("a") == 2.0
