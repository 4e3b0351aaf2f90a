"""The jkrdem command line: run, check, --version, exit statuses and what goes where."""
from __future__ import annotations

import subprocess
import sys

import pytest

import jkrdem
from jkrdem import cli

TINY = """\
# two particles, hertz
units si
atom_style granular
boundary f f f
region reg block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
create_box 1 reg
neighbor 0.0002 bin
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-7
create_atoms 1 single -0.001005 0 0
create_atoms 1 single 0.001005 0 0
set type 1 diameter 0.002 density 2500
set atom 1 vx 0.05
fix integr all nve/sphere
run 10
print "N = ${N} at step $(step)"
"""


def jkrdem_cmd(*args, cwd):
    return subprocess.run([sys.executable, "-m", "jkrdem", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


def test_version(tmp_path):
    proc = jkrdem_cmd("--version", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stdout.strip() == f"jkrdem {jkrdem.__version__}"


def test_tiny_script_runs_and_writes_the_log(tmp_path):
    (tmp_path / "in.tiny").write_text(TINY)
    proc = jkrdem_cmd("run", "in.tiny", "-var", "N", "2", "--threads", "1", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == "" and "Traceback" not in proc.stdout
    log = (tmp_path / "log.jkrdem").read_text()
    assert "N = 2 at step 10" in log.splitlines()
    assert "pair_style gran model hertz tangential history" in log      # commands echoed
    assert "N = 2 at step 10" in proc.stdout.splitlines()                # screen log


def test_quiet_lammps_style_and_log_options(tmp_path):
    (tmp_path / "in.tiny").write_text(TINY)
    proc = jkrdem_cmd("-in", "in.tiny", "-var", "N", "3", "--quiet", "--log", "mine.log",
                      cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "" and proc.stderr == ""
    assert not (tmp_path / "log.jkrdem").exists()
    assert "N = 3 at step 10" in (tmp_path / "mine.log").read_text().splitlines()
    proc = jkrdem_cmd("run", "in.tiny", "-v", "N", "4", "--quiet", "--log", "none", cwd=tmp_path)
    assert proc.returncode == 0 and not (tmp_path / "log.jkrdem").exists()


def test_malformed_script_gives_one_line_and_status_2(tmp_path):
    bad = TINY.replace("pair_style gran model hertz", "pair_style gran model hertzz")
    (tmp_path / "in.bad").write_text(bad)
    proc = jkrdem_cmd("run", "in.bad", "--quiet", cwd=tmp_path)
    assert proc.returncode == 2
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("in.bad:12: pair_style: unknown normal model 'hertzz'")
    assert lines[0].endswith("did you mean hertz?")
    assert "Traceback" not in proc.stderr + proc.stdout


def test_debug_shows_the_traceback(tmp_path):
    (tmp_path / "in.bad").write_text("units si\nbogus\n")
    proc = jkrdem_cmd("run", "in.bad", "--quiet", "--debug", cwd=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" in proc.stderr
    assert proc.stderr.splitlines()[-1].startswith("in.bad:2: unknown command 'bogus'")


def test_check_reports_every_independent_mistake(tmp_path):
    lines = TINY.splitlines()
    lines[8] = "fix m2 all property/global poissonsRatio peratomtype 0.25x"      # line 9
    lines[11] = "pair_style gran model hertz tangential history limitForse on"   # line 12
    lines[16] = "sett type 1 diameter 0.002 density 2500"                        # line 17
    lines.append("write_restart after.h5")
    (tmp_path / "in.three").write_text("\n".join(lines) + "\n")
    proc = jkrdem_cmd("check", "in.three", "-var", "N", "1", cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    out = proc.stdout.splitlines()
    assert len(out) == 4, proc.stdout
    assert out[0].startswith("in.three:9: fix: bad number '0.25x'")
    assert out[1].startswith("in.three:12: pair_style: unknown keyword 'limitForse'")
    assert out[2].startswith("in.three:17: unknown command 'sett'")
    assert out[3].startswith("3 problems found")
    assert proc.stderr == ""
    assert not (tmp_path / "log.jkrdem").exists() and not (tmp_path / "after.h5").exists()


def test_check_of_a_good_script(tmp_path):
    (tmp_path / "in.tiny").write_text(TINY + "write_restart after.h5\n")
    proc = jkrdem_cmd("check", "in.tiny", "-var", "N", "1", cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.splitlines() == ["no problems found"]
    assert not (tmp_path / "after.h5").exists()


def test_missing_script_and_usage_errors(tmp_path):
    proc = jkrdem_cmd("run", "nothere.in", cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        "jkrdem: cannot open input script 'nothere.in': No such file or directory"]
    for args in ([], ["run"], ["run", "a.in", "--threads", "0"], ["run", "a.in", "--frobnicate"],
                 ["run", "a.in", "b.in"], ["run", "a.in", "-var", "X"]):
        proc = jkrdem_cmd(*args, cwd=tmp_path)
        assert proc.returncode == 2 and proc.stderr.startswith("jkrdem: "), args
        assert "Traceback" not in proc.stderr


def test_quit_sets_the_exit_status(tmp_path):
    (tmp_path / "in.q").write_text('print "bye"\nquit 3\nbogus\n')
    proc = jkrdem_cmd("run", "in.q", "--quiet", cwd=tmp_path)
    assert proc.returncode == 3 and proc.stderr == ""


# -- in-process: what cannot be provoked from a script ------------------------------------------
def test_internal_error_is_one_line_with_status_1(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "in.x").write_text("units si\n")

    def broken(self, path):
        raise ZeroDivisionError("something deep")
    monkeypatch.setattr("jkrdem.script.ScriptRunner.run_file", broken)
    assert cli.main(["run", "in.x", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert err.splitlines() == ["jkrdem: internal error: ZeroDivisionError: something deep "
                                "(run with --debug for the traceback)"]
    assert cli.main(["run", "in.x", "--quiet", "--debug"]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_keyboard_interrupt_is_one_line_with_status_130(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "in.x").write_text("units si\n")

    def interrupted(self, path):
        raise KeyboardInterrupt
    monkeypatch.setattr("jkrdem.script.ScriptRunner.run_file", interrupted)
    assert cli.main(["run", "in.x"]) == 130
    assert capsys.readouterr().err.splitlines() == ["jkrdem: interrupted at step 0"]


def test_threads_quiet_and_variables_reach_the_simulation(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "in.x").write_text("units si\n")
    seen = {}

    def capture(self, path):
        seen.update(threads=self.sim.threads, quiet=self.sim.quiet,
                    vars=self.variables.value("A") + self.variables.value("B"),
                    log=self.sim.log_stream is not None)
    monkeypatch.setattr("jkrdem.script.ScriptRunner.run_file", capture)
    assert cli.main(["run", "in.x", "--threads", "3", "--quiet", "-var", "A", "x", "y",
                     "-var", "B", "-1"]) == 0
    assert seen == {"threads": 3, "quiet": True, "vars": "x-1", "log": True}


@pytest.mark.parametrize("argv, command", [
    (["run", "in.x"], "run"), (["-in", "in.x"], "run"), (["in.x"], "run"),
    (["check", "in.x"], "check"), (["--version"], "version"), (["-h"], "help"),
])
def test_parse_args_forms(argv, command):
    assert cli.parse_args(argv).command == command


def test_var_takes_several_values_and_negative_numbers():
    opts = cli.parse_args(["run", "in.x", "-var", "L", "1", "-2", "3e-1", "--quiet", "-v", "M",
                           "-0.5"])
    assert opts.variables == {"L": ["1", "-2", "3e-1"], "M": ["-0.5"]} and opts.quiet


def test_run_script_returns_the_simulation_and_quit_status(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    script = TINY.replace('print "N = ${N} at step $(step)"', "variable d equal 2*${D}")
    (tmp_path / "in.t").write_text(script + "quit 4\n")
    sim, status = cli.run_script(["in.t", "--quiet", "-var", "D", "3", "--log", "none"])
    assert status == 4 and sim.step == 10 and sim.extract_variable("d") == 6.0
    with pytest.raises(jkrdem.InputError, match="--threads needs a positive integer"):
        cli.run_script(["in.t", "--threads", "0"])


def test_a_tool_internal_error_is_one_line_with_status_1(monkeypatch, capsys):
    def broken(name, argv):
        raise ZeroDivisionError("deep in a tool")
    monkeypatch.setattr("jkrdem.tools.main", broken)
    assert cli.main(["sweep", "in.x"]) == 1
    assert capsys.readouterr().err.splitlines() == [
        "jkrdem sweep: internal error: ZeroDivisionError: deep in a tool (run with --debug for "
        "the traceback)"]
