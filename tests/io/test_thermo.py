"""Thermo output: columns, values against sums computed here, row schedule, norm, formats."""
import numpy as np
import pytest

import jkrdem
from helpers import make_sim
from jkrdem import InputError
from jkrdem.io.thermo import THERMO_ID, Thermo, thermo_keyword


def spheres():
    sim = make_sim("model hertz tangential history", gamma=None, boundary=("p", "p", "f"))
    rng = np.random.default_rng(5)
    x = [[-0.03, 0.0, 0.0], [0.0, 0.02, 0.01], [0.03, -0.01, -0.02]]
    sim.add_particles(x, radius=[1e-3, 2e-3, 1.5e-3], density=2500.0,
                      v=rng.normal(0, 0.5, (3, 3)), omega=rng.normal(0, 100, (3, 3)))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", 9.81))
    sim.dt = 1e-5
    return sim


def tables(sim):
    """The thermo blocks in the log: [(header words, [row words ...]), ...]."""
    blocks = []
    for line in sim.messages:
        words = line.split()
        if words and words[0] == "Step":
            blocks.append((words, []))
        elif blocks and words and len(words) == len(blocks[-1][0]) and words[0].isdigit():
            blocks[-1][1].append(words)
    return blocks


def ke_and_erot(sim):
    m, v, r, w = (sim.extract(k) for k in ("mass", "v", "radius", "omega"))
    ke = 0.5 * np.sum(m * np.sum(v * v, axis=1))
    erot = 0.5 * np.sum(0.4 * m * r * r * np.sum(w * w, axis=1))
    return ke, erot


def test_columns_and_values_against_extracted_state():
    sim = spheres()
    for line in ("compute erot all erotate/sphere", "compute k all ke",
                 "thermo_style custom step atoms ke c_erot c_k time dt vol",
                 "thermo_modify norm no lost ignore format float %.17g", "thermo 10"):
        sim.command(line)
    sim.run(25)
    (header, rows), = tables(sim)
    assert header == ["Step", "Atoms", "KinEng", "c_erot", "c_k", "Time", "Dt", "Volume"]
    assert [r[0] for r in rows] == ["0", "10", "20", "25"]
    last = [float(w) for w in rows[-1]]
    ke, erot = ke_and_erot(sim)
    assert last[1] == 3
    assert last[2] == pytest.approx(ke, rel=1e-14) and last[4] == pytest.approx(ke, rel=1e-14)
    assert last[3] == pytest.approx(erot, rel=1e-14)
    assert erot > 0 and ke > 0
    assert last[5] == pytest.approx(25 * 1e-5, rel=1e-12) and last[6] == 1e-5
    assert last[7] == pytest.approx(0.1 ** 3, rel=1e-12)


def test_row_schedule_over_runs_and_thermo_zero():
    sim = spheres()
    sim.command("thermo 10")
    sim.run(30)             # last step is a multiple of N: printed once
    sim.run(15)             # 30 (start of the run), 40, 45
    sim.command("thermo 0")
    sim.run(7)              # first and last only
    sim.run(0)              # one row
    steps = [[r[0] for r in rows] for _, rows in tables(sim)]
    assert steps == [["0", "10", "20", "30"], ["30", "40", "45"], ["45", "52"], ["52"]]
    assert tables(sim)[0][0] == ["Step", "Atoms", "KinEng"]         # jkrdem's default 'one'


def test_norm_yes_divides_extensive_values_only():
    sim = spheres()
    sim.command("compute erot all erotate/sphere")
    sim.command("compute zmax all reduce max z")
    sim.command("thermo_style custom step ke c_erot c_zmax atoms")
    sim.command("thermo_modify norm yes format float %.17g")
    sim.run(0)
    (_, rows), = tables(sim)
    ke, erot = ke_and_erot(sim)
    row = [float(w) for w in rows[0]]
    assert row[1] == pytest.approx(ke / 3, rel=1e-14)
    assert row[2] == pytest.approx(erot / 3, rel=1e-14)
    assert row[3] == pytest.approx(sim.extract("x")[:, 2].max(), rel=1e-14)   # intensive
    assert row[4] == 3


def test_default_format_is_aligned_and_short():
    sim = spheres()
    sim.command("compute rke all erotate/sphere")
    sim.command("thermo_style custom step atoms ke c_rke vol")
    sim.run(0)
    lines = [m for m in sim.messages if m.split() and m.split()[0] in ("Step", "0")]
    header, row = lines[-2:]
    assert len(header) == len(row)                    # right-aligned columns
    ke = float(row.split()[2])
    assert ke == pytest.approx(ke_and_erot(sim)[0], rel=1e-7)
    assert row.split()[2] == f"{ke_and_erot(sim)[0]:.8g}"


def test_thermo_keyword_for_variables_and_vector_compute():
    sim = spheres()
    sim.command("compute r all reduce ave vx vy vz")
    sim.run(0)
    v = sim.extract("v")
    for i in range(3):
        assert thermo_keyword(sim, f"c_r[{i + 1}]") == pytest.approx(v[:, i].mean(), rel=1e-14)
    assert thermo_keyword(sim, "step") == 0 and thermo_keyword(sim, "atoms") == 3
    assert thermo_keyword(sim, "ke", norm=True) == pytest.approx(ke_and_erot(sim)[0] / 3)
    with pytest.raises(InputError, match="has no global scalar"):
        thermo_keyword(sim, "c_r")
    with pytest.raises(InputError, match="global vector has 3 values"):
        thermo_keyword(sim, "c_r[4]")


def test_equal_variable_in_thermo():
    from jkrdem.script import ScriptRunner
    sim = spheres()
    ScriptRunner(sim).run_text("variable twice equal 2*step\n"
                               "thermo_style custom step v_twice\nthermo 5\nrun 10\n", "in.t")
    (header, rows), = tables(sim)
    assert header == ["Step", "v_twice"]
    assert [(r[0], r[1]) for r in rows] == [("0", "0"), ("5", "10"), ("10", "20")]


def test_bad_thermo_commands():
    sim = spheres()
    with pytest.raises(InputError, match="unknown thermo keyword 'kenergy'") as e:
        sim.command("thermo_style custom step kenergy")
    assert "ke" in e.value.allowed and "c_ID[i]" in e.value.allowed
    with pytest.raises(InputError, match="did you mean atoms"):
        sim.command("thermo_style custom step atom")
    with pytest.raises(InputError, match="unknown thermo style 'multi'"):
        sim.command("thermo_style multi")
    with pytest.raises(InputError, match="unknown thermo_modify keyword 'temp'") as e:
        sim.command("thermo_modify temp myTemp")
    assert "norm" in e.value.allowed
    with pytest.raises(InputError, match="thermo_modify lost setting"):
        sim.command("thermo_modify lost maybe")
    with pytest.raises(InputError, match="thermo needs N >= 0"):
        sim.command("thermo -1")
    sim.command("thermo_style custom step c_missing")
    with pytest.raises(InputError, match="compute 'missing', which is not defined"):
        sim.run(0)
    sim.command("compute s all erotate/sphere")
    with pytest.raises(InputError, match="has no global vector"):
        sim.command("thermo_style custom step c_s[1]")


def test_thermo_style_keeps_interval_and_resets_modify():
    sim = spheres()
    sim.command("thermo 7")
    sim.command("thermo_modify norm yes")
    sim.command("thermo_style custom step ke")
    th = sim.outputs[THERMO_ID]
    assert isinstance(th, Thermo) and th.every == 7 and th.norm is False


def test_huge_format_width_is_refused_before_it_is_made():
    """A 50-million-character width wrote 100 MB per thermo line (issue 11)."""
    from jkrdem.io.outputs import MAX_FORMAT_WIDTH, c_format
    with pytest.raises(jkrdem.InputError, match=f"width or precision 50000000 exceeds "
                                                f"{MAX_FORMAT_WIDTH}"):
        c_format("%50000000d", "thermo int format")
    with pytest.raises(jkrdem.InputError, match="exceeds"):
        c_format("%.9999g", "thermo float format")
    assert c_format("%20.15g", "thermo float format") == "%20.15g"
