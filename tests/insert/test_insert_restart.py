"""Insertion survives restarts bit for bit: run 2N with insert/pack, insert/rate/region and
insert/stream all active equals run N; write_restart; read_restart into a fresh simulation;
the same fixes declared again; run N — every particle array, and the fix state."""
import numpy as np

import jkrdem
from insert_helpers import MATERIALS, FaceStub, commands, square

SETUP = """
    units si
    boundary p p f
    region box block 0 0.016 0 0.016 0 0.04 units box
    create_box 2 box
""" + "\n".join(MATERIALS) + """
    pair_style gran model hertz tangential history
    pair_coeff * *
    timestep 2e-6
"""

FIXES = """
    region bed block 0 0.016 0 0.016 0 0.008 units box
    region cloud cylinder z 0.008 0.008 0.006 0.012 0.02 units box
    fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
    fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius gaussian number 0.0005 0.00005
    fix pts2 all particletemplate/sphere 15485867 atom_type 2 density constant 2500 radius lognormal number -8.0 0.1
    fix pdd all particledistribution/discrete 49979687 2 pts1 0.6 pts2 0.4
    fix pack all insert/pack seed 32452843 distributiontemplate pdd vel constant 0 0 -0.1 particles_in_region 150 region bed insert_every 80
    fix rate all insert/rate/region seed 86028121 distributiontemplate pdd nparticles 60 particlerate 30000 insert_every 40 vel uniform 0 0 -0.5 0.1 0.1 0.1 region cloud
    fix flow all insert/stream seed 15485917 distributiontemplate pdd nparticles 40 particlerate 20000 vel gaussian 0.1 0 -5 0.05 0.05 0.05 insertion_face inface extrude_length 0.003
    fix g all gravity 9.81 vector 0 0 -1
    fix nve all nve/sphere
"""


def declare(sim):
    sim.add_fix(FaceStub("inface", square(0.03, 0.002, 0.014)))
    commands(sim, FIXES)


def arrays(sim):
    s = sim.state
    return {name: s.by_id(name) for name in s.field_names()}


def test_insertion_restart_is_bit_identical(tmp_path):
    n_half = 300
    path = tmp_path / "ins.restart"
    continuous = jkrdem.Simulation(quiet=True)
    commands(continuous, SETUP)
    declare(continuous)
    continuous.run(n_half)
    continuous.command(f"write_restart {path}")
    mid = continuous.state.n
    continuous.run(n_half)
    expected = arrays(continuous)

    resumed = jkrdem.Simulation(quiet=True)
    resumed.command(f"read_restart {path}")
    declare(resumed)
    assert resumed.state.n == mid
    resumed.run(n_half)
    got = arrays(resumed)

    assert continuous.state.n > mid > 0
    assert set(got) == set(expected)
    for name in expected:
        assert np.array_equal(got[name], expected[name]), name
    for fid in ("pack", "rate", "flow", "pts1", "pts2", "pdd"):
        a, b = continuous.fixes[fid].state_dict(), resumed.fixes[fid].state_dict()
        assert a == b, fid
    # every insertion fix inserted on both sides of the restart (stream: steps 1 and 301)
    assert resumed.fixes["flow"].inserted == continuous.fixes["flow"].inserted == 24
