"""processors, balance and fix balance on one process, and their mistakes (no MPI needed)."""
import pytest

import jkrdem
from jkrdem.cli import parse_args, UsageError
from jkrdem.core.errors import InputError


def _sim():
    sim = jkrdem.Simulation(quiet=True)
    sim.commands_list(["units si", "region box block 0 1 0 1 0 1 units box",
                       "create_box 1 box"])
    return sim


def test_processors_and_balance_say_they_do_nothing_on_one_process():
    sim = _sim()
    sim.command("processors 2 1 *")
    assert sim.processors == (2, 1, None)
    sim.command("balance 1.1 shift z 10 1.1")
    assert any("no effect on one process" in m for m in sim.messages[-2:])
    assert "balance has no effect on one process" in sim.messages[-1]


@pytest.mark.parametrize("line, token", [
    ("balance 1.1 rcb", "rcb"),
    ("balance 0.9 shift z 10 1.1", "0.9"),
    ("balance 1.1 shift q 10 1.1", "q"),
    ("balance 1.1 x 0.5", "0.5"),
    ("fix b all balance 100 1.1 rcb 1 1 1", "rcb"),
    ("fix b all balance 100 1.1 shift zz 10 1.1", "zz"),
    ("fix b all balance 100 0.5 shift z 10 1.1", "0.5"),
    ("processors 2 0 1", "0"),
    ("fix b all balance 100 1.1 shift z 10 1.1 weight mass 0.5", "mass"),
    ("fix b all balance 100 1.1 shift z 10 1.1 weight neigh 1.5", "1.5"),
    ("fix b all balance 100 1.1 shift z 10 1.1 weight neigh", "neigh"),
    ("fix b all balance 100 1.1 shift z 10 1.1 out bal.txt", "out"),
    ("balance 1.1 shift z 10 1.1 weight time 0.5", "time"),
])
def test_balance_mistakes_name_the_token(line, token):
    with pytest.raises(InputError) as err:
        _sim().command(line)
    assert err.value.token == token


def test_fix_balance_takes_a_weight():
    sim = _sim()
    sim.command("fix b all balance 100 1.1 shift z 10 1.1 weight time 0.5")
    assert sim.fixes["b"].weight == ("time", 0.5)
    sim.command("fix c all balance 100 1.1 shift z 10 1.1 weight neigh 1")
    assert sim.fixes["c"].weight == ("neigh", 1.0)


def test_np_option():
    assert parse_args(["run", "in.x", "--np", "4"]).ranks == 4
    assert parse_args(["run", "in.x", "--np=2"]).ranks == 2
    with pytest.raises(UsageError, match="--np needs a positive integer"):
        parse_args(["run", "in.x", "--np", "0"])
