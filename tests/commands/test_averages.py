"""``fix print`` and ``fix ave/time`` through the script layer: the LAMMPS schedule, the
averages against numpy means of the values printed at the sampled steps, the file formats,
restarts, and the refusals of bad arguments."""
from __future__ import annotations

import numpy as np
import pytest

from helpers import hertz_lines

import jkrdem
from jkrdem.script.runner import ScriptRunner

# two spheres far apart in free flight under gravity: the kinetic energy changes every step
SETUP = """
units si
atom_style granular
boundary f f f
region box block 0 0.1 0 0.1 0 0.1 units box
create_box 1 box
""" + hertz_lines() + """timestep 1e-4
create_atoms 1 single 0.02 0.05 0.08 units box
create_atoms 1 single 0.08 0.05 0.07 units box
set atom * diameter 0.004
set atom * density 2500
set atom 1 vz 0.3
set atom 2 vx -0.1
fix nve all nve/sphere
fix g all gravity 9.81 vector 0 0 -1
compute k all ke
"""


def _run(text, check=False):
    sim = jkrdem.Simulation(quiet=True)
    ScriptRunner(sim, check=check).run_text(SETUP + text, "in.test")
    return sim


def _printed(sim, tag):
    """Rows of numbers of the log lines that start with ``tag``."""
    return np.array([[float(w) for w in m.split()[1:]] for m in sim.messages
                     if m.startswith(tag + " ")])


def test_ave_time_is_the_mean_of_the_values_at_the_sampled_steps(tmp_path):
    """Nevery 10 Nrepeat 5 Nfreq 50: the steps 10..50 and 60..100. The ke printed (17
    digits) at those steps, averaged by numpy, is f_a: equal to 1e-14 (five sums in another
    order). The file is LAMMPS's: two '#' lines, then 'step value' with %g (6 digits)."""
    out = tmp_path / "ave.txt"
    sim = _run(f'fix p all print 10 "P $(step) $(c_k:%.17g)"\n'
               f"fix a all ave/time 10 5 50 c_k file {out}\n"
               'fix q all print 50 "Q $(step) $(f_a:%.17g)"\n'
               "thermo_style custom step c_k f_a\nthermo 50\nrun 100\n")
    ke = dict((int(s), v) for s, v in _printed(sim, "P"))
    assert sorted(ke) == list(range(0, 101, 10))
    assert len(set(ke.values())) == 11                    # it does change
    got = dict((int(s), v) for s, v in _printed(sim, "Q"))
    want = {50: np.mean([ke[s] for s in range(10, 51, 10)]),
            100: np.mean([ke[s] for s in range(60, 101, 10)])}
    assert got[0] == 0.0                                   # nothing averaged yet
    for step in (50, 100):
        assert got[step] == pytest.approx(want[step], rel=1e-14)
    lines = out.read_text().splitlines()
    assert lines[:2] == ["# Time-averaged data for fix a", "# TimeStep c_k"]
    assert [ln.split()[0] for ln in lines[2:]] == ["50", "100"]
    for ln, step in zip(lines[2:], (50, 100)):
        assert ln == f"{step} {want[step]:g}"
    # the thermo column shows the same average (8 digits)
    rows = [m.split() for m in sim.messages if m.split()[:1] in (["50"], ["100"])]
    assert [float(r[2]) for r in rows] == pytest.approx([want[50], want[100]], rel=1e-7)


def test_a_sample_due_at_the_set_up_is_taken_there():
    """Nrepeat 1 at step 0: LAMMPS samples at the set-up, so f_a is c_k at step 0 already."""
    sim = _run("fix a all ave/time 1 1 10 c_k\nrun 0\n")
    assert sim.fixes["a"].compute_scalar(sim) == pytest.approx(
        sim.extract_compute("k"), rel=1e-15)
    assert sim.fixes["a"].compute_scalar(sim) > 0


SQUARES = "variable s equal step*step\nvariable c equal 3*step+1\n"


@pytest.mark.parametrize("ave, window", [("one", 0), ("running", 0), ("window", 3)])
def test_ave_one_running_and_window_against_numpy(ave, window):
    """Averages of step^2 (known at every step) over Nevery 2 Nrepeat 3 Nfreq 10: per block
    the mean of (k-4)^2, (k-2)^2, k^2; running: the mean of all blocks so far; window 3: of
    the last three. Equal to round-off (1e-13; the window subtracts as LAMMPS does)."""
    setting = f"{ave} {window}" if ave == "window" else ave
    sim = _run(SQUARES + f"fix a all ave/time 2 3 10 v_s v_c ave {setting}\n"
               'fix q all print 10 "Q $(step) $(f_a[1]:%.17g) $(f_a[2]:%.17g)"\nrun 100\n')
    blocks = np.array([[np.mean([(k - d) ** 2 for d in (4, 2, 0)]),
                        np.mean([3 * (k - d) + 1 for d in (4, 2, 0)])] for k in range(10, 101, 10)])
    if ave == "running":
        want = np.cumsum(blocks, axis=0) / np.arange(1, 11)[:, None]
    elif ave == "window":
        want = np.array([blocks[max(0, i - 2):i + 1].mean(axis=0) for i in range(10)])
    else:
        want = blocks
    got = _printed(sim, "Q")
    assert got[:, 0].tolist() == list(range(0, 101, 10))
    np.testing.assert_allclose(got[1:, 1:], want, rtol=1e-13)


def test_off_start_and_format(tmp_path):
    """``off 2``: value 2 is its last sample, not averaged; ``start 25``: the first average is
    at 30 (the blocks ending before 25 are skipped); ``format %.3f`` in the file."""
    out = tmp_path / "off.txt"
    sim = _run(SQUARES + "fix a all ave/time 1 2 10 v_s v_c start 25 off 2 format %.3f "
               f"file {out}\nrun 40\n")
    values = sim.fixes["a"].compute_vector(sim)
    assert values.tolist() == [(39 ** 2 + 40 ** 2) / 2, 121.0]
    lines = out.read_text().splitlines()
    assert lines[2:] == [f"30 {(29 ** 2 + 30 ** 2) / 2:.3f} 91.000",
                         f"40 {(39 ** 2 + 40 ** 2) / 2:.3f} 121.000"]


def test_ave_time_append_goes_after_what_the_file_holds(tmp_path):
    out = tmp_path / "a.txt"
    out.write_text("old\n")
    _run(SQUARES + f"fix a all ave/time 1 1 5 v_s append {out}\nrun 10\n")
    assert out.read_text() == ("old\n# Time-averaged data for fix a\n# TimeStep v_s\n"
                               "0 0\n5 25\n10 100\n")


def test_mode_vector_averages_a_compute_reduce_vector(tmp_path):
    """mode vector of ``compute reduce sum vx vz``: f_a[1], f_a[2] are the numpy means of the
    printed sums at steps 16, 18, 20 (Nevery 2 Nrepeat 3 Nfreq 20); the file has 'step rows'
    and one line per row."""
    out = tmp_path / "vec.txt"
    sim = _run("compute r all reduce sum vx vz\n"
               'fix p all print 2 "P $(step) $(c_r[1]:%.17g) $(c_r[2]:%.17g)"\n'
               f"fix a all ave/time 2 3 20 c_r mode vector file {out} title1 '# vector'\n"
               "run 20\n")
    printed = {int(r[0]): r[1:] for r in _printed(sim, "P")}
    want = np.mean([printed[s] for s in (16, 18, 20)], axis=0)
    np.testing.assert_allclose(sim.fixes["a"].compute_vector(sim), want, rtol=1e-14)
    assert sim.get_thermo("f_a[2]") == pytest.approx(want[1], rel=1e-14)
    lines = out.read_text().splitlines()
    assert lines == ["# vector", "# TimeStep Number-of-rows", "# Row c_r", "20 2",
                     f"1 {want[0]:g}", f"2 {want[1]:g}"]


def test_ave_time_of_an_ave_time_and_thermo_norm():
    """f_ID of another ave/time is read at multiples of its Nfreq; the average of the block
    means 10..50 (Nrepeat 1, Nfreq 10) over 5 blocks is the mean of the 5 printed values."""
    sim = _run('fix p all print 10 "P $(step) $(c_k:%.17g)"\n'
               "fix a all ave/time 10 1 10 c_k\nfix b all ave/time 10 5 50 f_a\nrun 50\n")
    ke = dict((int(s), v) for s, v in _printed(sim, "P"))
    assert sim.get_thermo("f_b") == pytest.approx(np.mean([ke[s] for s in range(10, 51, 10)]),
                                                  rel=1e-14)
    assert sim.fixes["b"].extensive          # an average of the extensive ke


def test_restart_continues_the_averages(tmp_path):
    """run 35 (mid-window of Nevery 10 Nrepeat 3 Nfreq 50 and ave running); write_restart;
    a fresh simulation reads it, declares the fix again and runs 65: the same averages, bit
    for bit, as run 100 without a restart."""
    lines = "fix a all ave/time 10 3 50 c_k ave running\n"
    whole = _run(lines + "run 100\n")
    path = tmp_path / "r.restart"
    first = _run(lines + f"run 35\nwrite_restart {path}\n")
    assert first.fixes["a"]._irepeat == 1
    second = jkrdem.Simulation(quiet=True)
    ScriptRunner(second).run_text(f"read_restart {path}\npair_style gran model hertz tangential "
                                  "history\npair_coeff * *\ntimestep 1e-4\nfix nve all nve/sphere"
                                  "\nfix g all gravity 9.81 vector 0 0 -1\ncompute k all ke\n"
                                  + lines + "run 65\n", "in.restart")
    assert second.step == 100
    assert second.fixes["a"].compute_scalar(second) == whole.fixes["a"].compute_scalar(whole)
    assert second.fixes["a"]._norm == 2


def test_reset_timestep_starts_the_schedule_again():
    sim = _run(SQUARES + "fix a all ave/time 1 3 10 v_s\nrun 15\nreset_timestep 100\nrun 10\n")
    assert sim.fixes["a"].compute_scalar(sim) == (108 ** 2 + 109 ** 2 + 110 ** 2) / 3


# -- fix print -------------------------------------------------------------------------------
def test_fix_print_substitutes_at_print_time_and_writes_the_file_exactly(tmp_path):
    """The quoted text reaches the fix with its $ (the variable is defined after the fix
    line); printed at the set-up (step 0) and every 5 steps; a second run prints its set-up
    step again, as LAMMPS. screen no keeps it out of the log."""
    out = tmp_path / "p.txt"
    sim = _run(f'fix p all print 5 "step ${{t}} x2 $(2*step) k $s" file {out} screen no\n'
               "variable t equal step\nvariable s string fixed\nrun 10\nrun 5\n")
    assert out.read_text() == ("# Fix print output for fix p\n"
                               "step 0 x2 0 k fixed\nstep 5 x2 10 k fixed\n"
                               "step 10 x2 20 k fixed\nstep 10 x2 20 k fixed\n"
                               "step 15 x2 30 k fixed\n")
    assert not any(m.startswith("step ") for m in sim.messages)
    assert sim.fixes["p"].text == "step ${t} x2 $(2*step) k $s"


def test_fix_print_append_and_title(tmp_path):
    out = tmp_path / "a.txt"
    out.write_text("before\n")
    sim = _run(f'fix p all print 4 "S $(step)" append {out} title "# mine"\nrun 9\n')
    assert out.read_text() == "before\n# mine\nS 0\nS 4\nS 8\n"
    assert [m for m in sim.messages if m.startswith("S ")] == ["S 0", "S 4", "S 8"]


def test_check_mode_writes_nothing(tmp_path):
    out, ave = tmp_path / "p.txt", tmp_path / "a.txt"
    _run(f'fix p all print 1 "x" file {out}\nfix a all ave/time 1 1 1 c_k file {ave}\nrun 10\n',
         check=True)
    assert list(tmp_path.iterdir()) == []


# -- bad arguments ----------------------------------------------------------------------------
@pytest.mark.parametrize("line, words", [
    ('fix p all print 5 "x" screan no', ["unknown fix print keyword 'screan'", "screen"]),
    ('fix p all print 0 "x"', ["N must be >= 1"]),
    ('fix p all print v_n "x"', ["variable N", "not available"]),
    ('fix p all print 5 "x" file a.txt append b.txt', ["one of 'file F' and 'append F'"]),
    ('fix p all print 5 "x" screen maybe', ["screen setting 'maybe'"]),
    ("fix a all ave/time 1 1 10 c_k mdoe vector", ["unknown fix ave/time keyword 'mdoe'",
                                                   "did you mean mode?"]),
    ("fix a all ave/time 3 1 10 c_k", ["Nfreq 10 must be a multiple of Nevery 3"]),
    ("fix a all ave/time 2 6 10 c_k", ["at least Nevery*Nrepeat = 12"]),
    ("fix a all ave/time 1 1 10 ke", ["needs at least one value after Nfreq", "allowed: c_ID"]),
    ("fix a all ave/time 1 1 10 c_k ave window", ["needs the number of averages M"]),
    ("fix a all ave/time 1 1 10 c_k ave sometimes", ["ave setting 'sometimes'"]),
    ("fix a all ave/time 1 1 10 c_k off 2", ["off 2 is not one of the values 1..1"]),
    ("fix a all ave/time 1 1 10 c_k[*]", ["wildcards"]),
    ("fix a all ave/time 1 1 10 c_k[2]", ["has no global vector"]),
    ("fix a all ave/time 1 1 10 c_k mode vector", ["has no global vector"]),
    ("variable v equal 1\nfix a all ave/time 1 1 10 v_v mode vector", ["not a global vector"]),
    ("fix a all ave/time 1 1 10 f_nve", ["provides no global scalar"]),
    ("fix a all ave/time 1 1 10 c_k overwrite yes", ["'overwrite' is not available"]),
    ("fix a all ave/time 1 1 10 c_k file a.txt append b.txt", ["one of 'file F' and 'append F'"]),
    ("fix a all ave/time 1 1 10 f_a", ["cannot average its own values"]),
    ("variable z atom z\nfix a all ave/time 1 1 10 v_z", ["atom-style variable"]),
    ("fix a all ave/time 1 1 10 c_k format %d%d", ["format '%d%d'"]),
    ("fix b all ave/time 1 1 10 c_k\nfix a all ave/time 5 1 10 f_b",
     ["computes its values every 10 steps"]),
])
def test_bad_arguments_are_refused_at_their_line(line, words):
    with pytest.raises(jkrdem.InputError) as e:
        _run(line + "\n")
    text = str(e.value)
    assert f"in.test:{SETUP.count(chr(10)) + line.count(chr(10)) + 1}:" in text, text
    for word in words:
        assert word in text, text


@pytest.mark.parametrize("line, words", [
    ("fix a all ave/time 1 1 10 c_nope", ["compute 'nope'", "not defined"]),
    ("fix a all ave/time 1 1 10 v_nope", ["variable 'nope' is not defined"]),
    ("fix a all ave/time 1 1 10 f_nope", ["fix 'nope'", "not defined"]),
])
def test_what_is_not_defined_at_the_run_is_refused_there(line, words):
    """A value may be defined after the fix line (a variable of the script further down);
    what is still missing when the run starts stops it."""
    with pytest.raises(jkrdem.InputError) as e:
        _run(line + "\nrun 1\n")
    text = str(e.value)
    assert f"in.test:{SETUP.count(chr(10)) + 2}: run:" in text, text
    for word in words:
        assert word in text, text


def test_outputs_of_the_wrong_shape_say_what_to_write():
    sim = _run("compute r all reduce sum vx vz\nfix a all ave/time 1 1 1 c_k c_k\n"
               "fix b all ave/time 1 1 1 c_k\nfix c all ave/time 1 1 1 c_r c_r mode vector\n"
               "run 1\n")
    with pytest.raises(jkrdem.InputError, match=r"write f_a\[1\] .. f_a\[2\]"):
        sim.get_thermo("f_a")
    with pytest.raises(jkrdem.InputError, match="gives a global scalar: write f_b"):
        sim.get_thermo("f_b[1]")
    with pytest.raises(jkrdem.InputError, match="global array"):
        sim.get_thermo("f_c[1]")
    assert sim.fixes["c"].compute_array(sim).shape == (2, 2)


def test_a_full_disk_names_the_file_and_step_and_keeps_whole_lines(tmp_path, monkeypatch):
    """The fourth write (the print at step 2 after the title and steps 0, 1) meets ENOSPC
    after half its bytes: the run stops naming the file and the step, and the file holds the
    whole lines before it."""
    import errno
    import os

    from jkrdem.io import atomic
    out = tmp_path / "p.txt"
    real, calls = os.write, []

    def full_at_the_fourth(fd, data):
        calls.append(fd)
        if len(calls) == 4:
            real(fd, bytes(data[: len(data) // 2]))
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(fd, data)

    monkeypatch.setattr(atomic.os, "write", full_at_the_fourth)
    with pytest.raises(jkrdem.SimulationError) as e:
        _run(f'fix p all print 1 "line $(step)" append {out} screen no\nrun 5\n')
    monkeypatch.setattr(atomic.os, "write", real)
    assert f"fix p: cannot write '{out}' at step 2: No space left on device" in str(e.value)
    assert out.read_text() == "# Fix print output for fix p\nline 0\nline 1\n"
