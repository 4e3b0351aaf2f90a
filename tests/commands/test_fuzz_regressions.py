"""What tests/script/test_script_fuzz.py found in the script front end: each case was an
"internal error" (a Python exception), a hang or a silently wrong result, and is now one
InputError at the script line that caused it."""
import textwrap

import numpy as np
import pytest

from helpers import hertz_lines

from jkrdem import InputError, Simulation
from jkrdem.commands.args import split_line
from jkrdem.script import ScriptRunner

BOX = """\
units si
region reg block 0 0.01 0 0.01 0 0.01 units box
create_box 1 reg
"""
TEMPLATE = "fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 "


def error(script: str) -> str:
    sim = Simulation(quiet=True)
    with pytest.raises(InputError) as err:
        ScriptRunner(sim).run_text(textwrap.dedent(script), "in.fuzz")
    return str(err.value)


def test_next_naming_a_variable_twice():
    # was KeyError: the first 'i' ran out and was deleted, the second was looked up
    text = error("variable i loop 1\nnext i i\n")
    assert text == "in.fuzz:2: next: variable 'i' is named twice in next"


@pytest.mark.parametrize("line", ["run 9223372036854775808", "run 9223372036854775808 upto",
                                  "thermo 99999999999999999999"])
def test_integers_beyond_int64_are_refused(line):
    # 'run 2^63 upto' ran for ever; counts beyond int64 cannot reach the arrays anyway
    text = error(BOX + line)
    assert text.startswith(f"in.fuzz:4: {line.split()[0]}: integer '")
    assert "out of range" in text and "9223372036854775807" in text


def test_loop_count_beyond_int64_is_refused():
    text = error("variable i loop 9223372036854775808\n")
    assert text.startswith("in.fuzz:1: variable: bad loop range 1..9223372036854775808")
    assert "2^63" in text


def test_seed_beyond_int64_is_refused():
    text = error(BOX + TEMPLATE.replace("15485863", "1e300") + "radius constant 0.001")
    assert text.startswith("in.fuzz:4: fix: bad seed '1e300'")


def test_per_atom_compute_with_columns_needs_an_index():
    # was TypeError in compute.base.column: 'c_rad' of a two-column per-atom compute
    text = error(BOX + """\
        create_atoms 1 single 0.005 0.005 0.005
        set type 1 diameter 0.002 density 2500
        compute rad all property/atom radius radius
        variable d atom 2*c_rad
        compute dsum all reduce sum v_d
        """)
    assert text.startswith("in.fuzz:8: compute: 'c_rad': compute rad ")
    assert "c_rad[1] .. c_rad[2]" in text


@pytest.mark.parametrize("radius", ["1e300", "1e-300"])
def test_template_masses_outside_the_float_range(radius):
    # 1e300 was OverflowError in the distribution's moments; 1e-300 a zero mass, then a
    # division by zero when the distribution weights by mass
    text = error(BOX + TEMPLATE + f"radius constant {radius}\n"
                 "fix pdd all particledistribution/discrete 15485867 1 pts 1.0\n")
    assert text.startswith("in.fuzz:4: fix: 'radius constant " + radius)
    assert "outside the floating-point range" in text


def test_gravity_direction_with_huge_components():
    # the norm of (0, 1e300, -1) overflowed: gravity became silently zero, with a warning
    sim = Simulation(quiet=True)
    ScriptRunner(sim).run_text(BOX + "fix g all gravity 9.81 vector 0 -1e300 -1\n", "in.fuzz")
    with np.errstate(all="raise"):
        assert np.allclose(sim.fixes["g"].acceleration, (0.0, -9.81, 0.0))


def test_gravity_direction_zero_is_refused_at_its_line():
    text = error(BOX + "fix g all gravity 9.81 vector 0 0 -0\n")
    assert text == "in.fuzz:4: fix: the gravity direction 0 0 -0 is the zero vector"


@pytest.mark.parametrize("line", ["include mat\0.inc", "dump d all custom 1 p\0st id"])
def test_nul_character_in_a_script_line(line):
    # was ValueError (embedded null byte) from open(): an internal error without file:line
    text = error(BOX + line + "\n")
    assert text.startswith(f"in.fuzz:4: {line.split()[0]}: a NUL character (\\0) at character ")


def test_nul_character_through_the_api():
    with pytest.raises(InputError, match="NUL character"):
        split_line("dump d all custom 1 p\0st id")


@pytest.mark.parametrize("line", ["create_atoms 1 box", "create_atoms 1 region reg"])
def test_lattice_beyond_the_memory_is_refused_before_allocating(line):
    # was MemoryError (293 GiB for the grid) from numpy: an internal error
    text = error(BOX + f"lattice sc 1e-7\n{line}\n")
    assert text.startswith("in.fuzz:5: create_atoms: the lattice sc 1e-07 over ")
    assert "makes about 1e+15 particles" in text and "GiB of memory" in text


def test_lattice_of_a_huge_box_is_refused():
    # the grid's index range overflowed int64 before any size was checked
    text = error(BOX.replace("0.01 units", "1e40 units") + "lattice sc 0.001\n"
                 "create_atoms 1 box\n")
    assert text.startswith("in.fuzz:5: create_atoms: the lattice sc 0.001 over the box makes ")


def test_insert_pack_target_beyond_the_memory_is_refused_at_its_line():
    # was OverflowError in the distribution's counts at the first run
    text = error(BOX.replace("0.01 units", "9223372036854775808 units") + TEMPLATE +
                 "radius constant 0.001\n"
                 "fix pdd all particledistribution/discrete 15485867 1 pts 1.0\n"
                 "fix ins all insert/pack seed 32452843 distributiontemplate pdd "
                 "insert_every once volumefraction_region 0.2 region reg\n")
    assert text.startswith("in.fuzz:6: fix: insert/pack volumefraction_region 0.2 in region "
                           "reg makes about ")


MATERIAL = """\
""" + hertz_lines(E=5e6) + """timestep 1e-6
"""


def test_a_kilometre_box_of_a_millimetre_sphere_runs_from_a_script():
    # issue 11: the neighbour cell count overflowed and the run segfaulted
    sim = Simulation(quiet=True)
    ScriptRunner(sim).run_text(
        BOX.replace("0 0.01 0 0.01 0 0.01", "-3000 3000 -3000 3000 -3000 3000") + MATERIAL
        + "create_atoms 1 single 0 0 0 units box\nset atom 1 diameter 0.002 density 2500\n"
        "run 10\n", "in.km")
    assert sim.step == 10


def test_a_diameter_of_a_million_metres_in_a_centimetre_box_is_refused():
    text = error(BOX + MATERIAL + "create_atoms 1 single 0.005 0.005 0.005 units box\n"
                 "set atom 1 diameter 1e6 density 2500\nrun 10\n")
    assert "in.fuzz:13: run" in text and "wider than the box" in text and "check the units" in text


def test_contact_counts_before_a_run_and_after_adding_particles_do_not_read_a_stale_list():
    # found by the fuzzer: $(contacts) read a neighbour list built for fewer particles (SIGSEGV)
    sim = Simulation(quiet=True)
    ScriptRunner(sim).run_text(
        BOX + MATERIAL + "create_atoms 1 single 0.005 0.005 0.005 units box\n"
        "set atom 1 diameter 0.002 density 2500\nvariable c equal contacts\n"
        "print 'before: $(contacts)'\ncompute pl all pair/gran/local pos id force\nrun 0\n"
        "create_atoms 1 single 0.0065 0.005 0.005 units box\n"
        "set atom 2 diameter 0.002 density 2500\nprint 'after: ${c}'\n", "in.stale")
    assert sim.extract_variable("c") == 0.0
    assert len(sim.extract_compute("pl")) == 0
    sim.run(1)
    assert sim.extract_variable("c") == 1.0 and len(sim.extract_compute("pl")) == 1
