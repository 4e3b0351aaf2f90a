"""The script runner: loops, if, include, print, log, check mode, and where errors point."""
import textwrap

import pytest

from jkrdem import InputError, Simulation
from jkrdem.script import ScriptRunner

BOX = """\
region reg block 0 1 0 1 0 1 units box
create_box 1 reg
"""


def run(script, *, check=False, variables=None, name="in.test", sim=None):
    sim = sim or Simulation(quiet=True)
    runner = ScriptRunner(sim, variables, check=check)
    runner.run_text(textwrap.dedent(script), name)
    return sim, runner


def printed(sim):
    return [m for m in sim.messages if not m.startswith(("note:", "WARNING:"))]


def test_loop_over_an_index_variable():
    sim, _ = run("""\
        variable v index a b c
        label loop
        print "value $v"
        next v
        jump SELF loop
        print "done"
        """)
    assert printed(sim) == ["value a", "value b", "value c", "done"]


def test_nested_loop_variables():
    sim, _ = run("""\
        variable a loop 2
        label outer
        variable b loop 2
        label inner
        print "$a-$b"
        next b
        jump SELF inner
        next a
        jump SELF outer
        """)
    assert printed(sim) == ["1-1", "1-2", "2-1", "2-2"]


def test_counter_loop_with_if_and_an_equal_variable():
    sim, _ = run("""\
        variable n equal 0
        label again
        variable n equal ${n}+1
        if "${n} < 4" then "jump SELF again"
        print "n = ${n} $(v_n*2:%.1f)"
        """)
    assert printed(sim) == ["n = 4 8.0"]


def test_jump_to_another_file_with_a_label(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "other.in").write_text('print "skipped"\nlabel here\nprint "in other"\n')
    sim, _ = run('print "start"\njump other.in here\nprint "never"\n')
    assert printed(sim) == ["start", "in other"]


def test_if_elif_else_and_the_bench_script_idiom():
    script = """\
        variable eta equal 8.5e7
        if "${MODEL} == jkr" then "variable normal string 'jkr 1e7 ${eta} 0.25 0.05'" &
           else "variable normal string 'hertz/material 1e7 ${eta} 0.25'"
        print "${normal}"
        if "${MODEL} == hertz" then "print H" elif "${MODEL} == jkr" "print J1" "print J2" &
           else "print other"
        if "$(2 > 1) && ${MODEL} != hooke" then "print yes"
        """
    sim, _ = run(script, variables={"MODEL": ["jkr"]})
    assert printed(sim) == ["jkr 1e7 85000000 0.25 0.05", "J1", "J2", "yes"]
    sim, _ = run(script, variables={"MODEL": ["hertz"]})
    assert printed(sim) == ["hertz/material 1e7 85000000 0.25", "H", "yes"]
    sim, _ = run(script, variables={"MODEL": ["hooke"]})
    assert printed(sim)[-1] == "other"


def test_command_line_variables_override_the_script():
    sim, _ = run('variable N index 5\nvariable E equal 7\nprint "$N ${E}"\n',
                 variables={"N": ["12"], "E": ["3"]})
    assert printed(sim) == ["12 3"]
    assert any("-var" in m and "E" in m for m in sim.messages)


def test_include_relative_to_the_cwd_first_then_to_the_including_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "main.in").write_text('include part.in\ninclude both.in\nprint "back in main"\n')
    (sub / "part.in").write_text('variable x string from_sub\nprint "part: $x"\n')
    (sub / "both.in").write_text('print "both from sub"\n')
    (tmp_path / "both.in").write_text('print "both from cwd"\n')
    sim = Simulation(quiet=True)
    ScriptRunner(sim).run_file("sub/main.in")
    assert printed(sim) == ["part: from_sub", "both from cwd", "back in main"]


def test_error_in_an_included_file_names_that_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "inc.in").write_text("# first\nunits si\nbogus_command 1\n")
    (tmp_path / "in.main").write_text('print "a"\ninclude inc.in\n')
    with pytest.raises(InputError) as err:
        ScriptRunner(Simulation(quiet=True)).run_file("in.main")
    assert str(err.value).startswith("inc.in:3: unknown command 'bogus_command'")


def test_include_of_a_missing_file():
    with pytest.raises(InputError) as err:
        run("units si\ninclude nowhere_to_be_found.in\n")
    assert str(err.value).startswith("in.test:2: include: cannot open the included file "
                                     "'nowhere_to_be_found.in'")


def test_print_keywords(tmp_path):
    out = tmp_path / "out.txt"
    sim, _ = run(f"""\
        variable a index 1
        print "one $a" file {out}
        print 'two ${{a}}' append {out} screen no
        print \"\"\"three
        lines\"\"\"
        """)
    assert out.read_text() == "one 1\ntwo 1\n"
    assert printed(sim) == ["one 1", "three\nlines"]


def test_first_error_stops_the_script_and_carries_the_location():
    with pytest.raises(InputError) as err:
        run('print "a"\nunits si\n\nvariable x equal ${y}\nprint "not reached"\n')
    assert str(err.value) == "in.test:4: variable: undefined variable 'y'"


def test_unknown_command_suggests_a_script_command_too():
    with pytest.raises(InputError) as err:
        run("varable a equal 1\n")
    text = str(err.value)
    assert text.startswith("in.test:1: unknown command 'varable'; allowed: ")
    assert text.endswith("did you mean variable?")


@pytest.mark.parametrize("line, message", [
    ("clear", "'clear' is not supported"),
    ("shell mkdir post", "'shell' is not supported"),
    ('print "abc', "unterminated double quote"),
    ("jump SELF nowhere", "label 'nowhere' not found in this file"),
    ("next q", "undefined variable 'q'"),
    ("echo loud", "unknown echo style 'loud'"),
    ('if "1 > 0" "print x"', "expected 'then' after the condition"),
    ('if "1 > 0" then "print x" else', "'else' has no command"),
    ("label", "expected 1 argument"),
])
def test_script_command_errors(line, message):
    with pytest.raises(InputError) as err:
        run("units si\n" + line + "\n")
    assert str(err.value).startswith("in.test:2: ") and message in str(err.value)


def test_quit_stops_with_a_status():
    sim, runner = run('print "a"\nquit 3\nprint "b"\n')
    assert printed(sim) == ["a"] and runner.quit_status == 3


def test_log_switches_the_log_stream_and_echo_controls_the_commands(tmp_path):
    first = tmp_path / "first.log"
    second = tmp_path / "second.log"
    sim = Simulation(quiet=True)
    sim.log_stream = open(first, "w")
    ScriptRunner(sim).run_text(f'print "to first"\nlog {second}\necho none\nprint "to second"\n'
                               f'log {first} append\necho log\nprint "again"\n')
    sim.log_stream.close()
    assert first.read_text() == (f'print "to first"\nto first\nlog {second}\n'
                                 'print "again"\nagain\n')
    assert second.read_text() == "echo none\nto second\n"


def test_values_from_the_simulation_in_formulas():
    sim, _ = run(BOX + """\
        create_atoms 1 single 0.25 0.5 0.75 units box
        create_atoms 1 single 0.5 0.5 0.5 units box
        variable xp atom x+1
        print "$(atoms) $(x[1]) $(z[1]+y[2]) $(step) $(dt:%.0e)"
        """)
    assert printed(sim) == ["2 0.25 1.25 0 1e-08"]
    assert sim.variables.evaluate_atom("xp").tolist() == [1.25, 1.5]
    with pytest.raises(InputError, match="no particle has id 7"):
        sim.variables.evaluate("x[7]")


def test_check_mode_collects_independent_errors_and_goes_on():
    sim, runner = run(BOX + """\
        fix g all gravty 9.81 vector 0 0 -1
        print "still running"
        bogus 1 2
        timestep abc
        variable ok equal 2
        print "ok = ${ok}"
        """, check=True)
    assert len(runner.errors) == 3
    where = [str(e).split(" ", 1)[0] for e in runner.errors]
    assert where == ["in.test:3:", "in.test:5:", "in.test:6:"]
    assert "did you mean gravity?" in str(runner.errors[0])
    assert "unknown command 'bogus'" in str(runner.errors[1])
    assert "bad number 'abc'" in str(runner.errors[2])
    assert printed(sim) == ["still running", "ok = 2"] and sim.check_mode


def test_check_mode_does_not_repeat_errors_that_follow_from_one():
    _, runner = run("""\
        region reg block 0 1 0 1 0 one units box
        create_box 1 reg
        create_atoms 1 single 0.5 0.5 0.5 units box
        fix m1 all property/global youngsModulus peratomtype abc
        variable d equal 2*(3
        print "${d}"
        units lj
        """, check=True)
    assert [str(e).split(":")[1] for e in runner.errors] == ["1", "4", "5", "7"]
    assert runner.cascaded == 3


def test_check_mode_stops_following_a_loop_that_never_ends():
    sim, runner = run("""\
        label top
        if "$(step) < 100" then "jump SELF top"
        print "after"
        """, check=True)
    assert printed(sim) == ["after"] and runner.errors == []
    assert any("not following it further" in m for m in sim.messages)
