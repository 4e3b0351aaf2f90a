"""Restarts hold everything: run 2N == run N; write_restart; (fresh simulation) read_restart +
the same fixes; run N — every array bit for bit, including a JKR contact held in the neck."""
import h5py
import numpy as np
import pytest

import jkrdem
from helpers import W, JKRTheory, e_star

MODEL = "model jkr/general tangential history"


def _bed_commands():
    return [
        "units si", "atom_style granular", "boundary p p f",
        "region box block 0 0.012 0 0.012 0 0.03 units box", "create_box 1 box",
        # touching lattice, jittered: about half of the neighbours start in contact
        "lattice sc 0.002 origin 0.5 0.5 0.5",
        "region lat block 0 0.012 0 0.012 0 0.008 units box", "create_atoms 1 region lat",
        "set type 1 diameter 0.002 density 2500",
        "displace_atoms all random 0.00003 0.00003 0.00003 4242 units box",
        # a pair of particles high above the bed, pulled apart slowly: held in the neck
        "create_atoms 1 single 0.0066 0.0066 0.02 units box",
        "create_atoms 1 single 0.008599 0.0066 0.02 units box",
        "group pair id 145 146", "set group pair diameter 0.002 density 2500",
        "fix m1 all property/global youngsModulus peratomtype 1e7",
        "fix m2 all property/global poissonsRatio peratomtype 0.25",
        "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
        "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
        "fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 0.05",
        f"pair_style gran {MODEL}", "pair_coeff * *", "neighbor 0.0002 bin",
        "timestep 1e-5",
    ]


def _fix_commands():
    return [
        f"fix floor all wall/gran {MODEL} primitive type 1 zplane 0.0",
        "group bed id 1:144",
        "fix integrate bed nve/sphere",
        "fix g bed gravity 9.81 vector 0 0 -1",
        "fix pull pair move linear 0 0 0",
    ]


def _arrays(sim):
    s = sim.state
    out = {name: s.by_id(name) for name in s.field_names()}
    nl = sim.neighbor
    out.update(nl_hist=nl.hist.copy(), nl_j=nl.j.copy(), nl_start=nl.start.copy())
    return out


def _fresh(threads):
    sim = jkrdem.Simulation(quiet=True)
    sim.threads = threads
    return sim


@pytest.mark.parametrize("threads", [1, 2])
def test_restart_is_bit_identical(tmp_path, threads):
    n_half = 150
    continuous = _fresh(threads)
    for line in _bed_commands() + _fix_commands():
        continuous.command(line)
    continuous.run(0)
    th = JKRTheory(W, e_star(), 0.5e-3)
    continuous.run(n_half)
    # pull the pair into the neck and hold it there (a prescribed motion of zero)
    rows = continuous.state.index_of([145, 146])
    continuous.state.x[rows[1], 0] = continuous.state.x[rows[0], 0] + 2e-3 + 0.5 * th.delta_c
    continuous.run(0)
    path = tmp_path / "bed.restart"
    continuous.command(f"write_restart {path}")
    stats = continuous.contact_stats()
    assert stats["neck_contacts"] >= 1 and stats["contacts"] > 100
    continuous.run(n_half)
    expected = _arrays(continuous)

    resumed = _fresh(threads)
    resumed.command(f"read_restart {path}")
    for line in [f"pair_style gran {MODEL}", "pair_coeff * *", "timestep 1e-5",
                 "fix m1 all property/global youngsModulus peratomtype 1e7"] + _fix_commands():
        resumed.command(line)
    assert resumed.contact_stats()["neck_contacts"] >= 1      # the flag came back
    resumed.run(n_half)
    got = _arrays(resumed)
    assert set(got) == set(expected)
    for name, arr in expected.items():
        assert np.array_equal(got[name], arr), name            # exact, not approx
    assert resumed.step == continuous.step and resumed.time == continuous.time


def test_run_n_run_n_equals_run_2n():
    def build():
        sim = _fresh(1)
        for line in _bed_commands() + _fix_commands():
            sim.command(line)
        return sim
    a, b = build(), build()
    a.run(100)
    a.run(100)
    b.run(200)
    for name, arr in _arrays(a).items():
        assert np.array_equal(_arrays(b)[name], arr), name


def test_incompatible_restart_is_refused(tmp_path):
    path = tmp_path / "old.restart"
    with h5py.File(path, "w") as h:
        h.attrs["format"] = "jkrdem-restart"
        h.attrs["format_version"] = 999
        h.attrs["jkrdem_version"] = "9.9"
    sim = _fresh(1)
    with pytest.raises(jkrdem.InputError) as ei:
        sim.command(f"read_restart {path}")
    assert "incompatible version" in str(ei.value) and "999" in str(ei.value)
    (tmp_path / "junk.restart").write_text("not hdf5")
    with pytest.raises(jkrdem.InputError, match="not a jkrdem restart"):
        _fresh(1).command(f"read_restart {tmp_path / 'junk.restart'}")
    with pytest.raises(jkrdem.InputError, match="not found"):
        _fresh(1).command(f"read_restart {tmp_path / 'missing.restart'}")
