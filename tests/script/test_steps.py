"""The whole script's step count read from its text (script/steps.py): what it counts and
where it declines (None), so the one-bar progress and the ETA are never wrong."""
import pytest

from jkrdem.script.steps import script_steps


@pytest.mark.parametrize("text, total", [
    ("run 100\nrun 50\n", 150),
    ("run 100\nrun 300 upto\n", 300),
    ("run 100   # settle\n\nrun 1e3\n", 1100),
    ("reset_timestep 1000\nrun 1500 upto\nrun 10\n", 510),
    ("run 100 upto\nrun 50 upto\n", 100),            # the second is a run of 0 steps
    ("units si\nprint 'no runs'\n", 0),
    ("run 10 &\n  upto\n", 10),
])
def test_counted(text, total):
    assert script_steps(text) == total


@pytest.mark.parametrize("text", [
    "variable n equal 100\nrun ${n}\n",
    "run v_n\n",
    "label loop\nrun 10\njump SELF loop\n",
    "include more.in\nrun 10\n",
    "if \"1 > 0\" then \"run 10\"\n",
    "read_restart r.restart\nrun 100 upto\n",
    "run -5\n",
    "run 'unclosed\n",
])
def test_declined_where_the_text_does_not_decide(text):
    assert script_steps(text) is None


def test_read_restart_then_plain_runs_are_counted():
    assert script_steps("read_restart r.restart\nrun 100\nrun 20\n") == 120
