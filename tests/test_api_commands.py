"""``Simulation.command`` runs any line ``jkrdem run`` runs (one script front end for both), and
the LAMMPS Python module's ``file``, ``commands_list``, ``commands_string``,
``extract_variable``, ``extract_compute`` and ``get_thermo`` work with its semantics (issue 12)."""
import numpy as np
import pytest

import jkrdem

SETUP = """
units si
atom_style sphere
boundary f f f
region box block 0 0.02 0 0.02 0 0.02 units box
create_box 1 box
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
"""


def _sim():
    sim = jkrdem.Simulation(quiet=True)
    sim.commands_string(SETUP)
    return sim


def test_script_commands_run_through_command():
    sim = _sim()
    sim.command("variable d equal 2e-3")
    sim.command("variable n loop 3")
    sim.command("create_atoms 1 single 0.01 0.01 $(0.005*v_n) units box")
    sim.command("set atom 1 diameter ${d} density 2500")
    sim.command("print 'diameter ${d}'")
    sim.command("if '${n} == 1' then 'variable ok equal 1' else 'variable ok equal 0'")
    assert sim.extract_variable("ok") == 1.0
    assert sim.extract("radius")[0] == pytest.approx(1e-3)
    assert sim.extract("x")[0, 2] == pytest.approx(0.005)
    with pytest.raises(jkrdem.InputError, match=r"^unknown command 'crate_atoms'"):
        sim.command("crate_atoms 1 single 0 0 0")


def test_commands_list_with_continuation_and_include(tmp_path):
    (tmp_path / "more.in").write_text("variable z equal 0.015\n")
    sim = _sim()
    sim.commands_list([f"include {tmp_path / 'more.in'}",
                       "create_atoms 1 single 0.01 0.01 ${z} &",
                       "    units box"])
    assert sim.state.n == 1 and sim.extract("x")[0, 2] == pytest.approx(0.015)
    with pytest.raises(jkrdem.InputError, match=r"^<commands_list>:2: unknown command 'sett'"):
        sim.commands_list(["variable a equal 1", "sett atom 1 diameter 0.002"])


def test_file_runs_a_script_and_labels_loop(tmp_path):
    script = tmp_path / "in.loop"
    script.write_text(SETUP + "\n".join([
        "variable i loop 3",
        "label again",
        "create_atoms 1 single $(0.004*v_i) 0.01 0.01 units box",
        "next i",
        "jump SELF again",
        "variable count equal atoms",
    ]) + "\n")
    sim = jkrdem.Simulation(quiet=True)
    sim.file(str(script))
    assert sim.state.n == 3
    assert sim.extract_variable("count") == 3.0


def test_extract_variable_compute_and_thermo():
    sim = _sim()
    sim.commands_string("""
        create_atoms 1 single 0.005 0.01 0.01 units box
        create_atoms 1 single 0.015 0.01 0.01 units box
        set atom * diameter 0.002 density 2500
        velocity all set 0.1 0 0
        variable name string glass
        variable vx atom vx*2
        variable half equal 1/3
        compute k all ke
        compute r all property/atom radius
        fix nve all nve/sphere
        timestep 1e-7
        run 0
    """)
    assert sim.extract_variable("name") == "glass"
    assert sim.extract_variable("half") == 1.0 / 3.0          # full precision, not %.15g
    np.testing.assert_allclose(sim.extract_variable("vx"), [0.2, 0.2])
    m = 2500 * 4 / 3 * np.pi * 1e-9
    assert sim.extract_compute("k") == pytest.approx(2 * 0.5 * m * 0.01)
    np.testing.assert_allclose(sim.extract_compute("r"), [1e-3, 1e-3])
    assert sim.get_thermo("atoms") == 2.0 and sim.get_thermo("step") == 0.0
    with pytest.raises(jkrdem.InputError, match="unknown variable 'nam'"):
        sim.extract_variable("nam")
    with pytest.raises(jkrdem.InputError, match="unknown compute 'kk'"):
        sim.extract_compute("kk")


def test_api_stays_quiet_without_thermo():
    """The script layer adds a default thermo output for ``jkrdem run``; the API does not."""
    sim = _sim()
    sim.command("create_atoms 1 single 0.01 0.01 0.01 units box")
    sim.command("set atom 1 diameter 0.002 density 2500")
    sim.command("fix nve all nve/sphere")
    sim.command("run 3")
    assert sim.step == 3 and not sim.outputs


def test_include_with_a_relative_name_from_command(tmp_path, monkeypatch):
    (tmp_path / "m.in").write_text("variable q equal 7\n")
    monkeypatch.chdir(tmp_path)
    sim = _sim()
    sim.command("include m.in")
    assert sim.extract_variable("q") == 7.0
