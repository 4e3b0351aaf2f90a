"""Smoke test of the example scripts: each ``examples/*/in.*`` passes ``jkrdem check`` (parse and
validate every command, meshes and insertion included, run nothing) from its own directory, as
``cd examples/X && jkrdem run in.X`` would read it. Fast: no step is run. That the example meshes
are what examples/geometry/make_stl.py writes is tests/walls/test_shapes.py's."""
from __future__ import annotations

from pathlib import Path

import pytest

from jkrdem.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(EXAMPLES.glob("*/in.*"))


def test_every_example_is_found():
    names = {p.parent.name for p in SCRIPTS}
    assert {"settle", "pulloff", "drum", "heap", "hopper"} <= names


@pytest.mark.parametrize("script", SCRIPTS, ids=[f"{p.parent.name}/{p.name}" for p in SCRIPTS])
def test_example_passes_check(script, monkeypatch, capsys):
    monkeypatch.chdir(script.parent)
    before = set(script.parent.rglob("*"))
    status = main(["check", script.name])
    out, err = capsys.readouterr()
    assert status == 0, f"{script.parent.name}/{script.name}:\n{out}\n{err}"
    assert "no problems found" in out + err
    assert set(script.parent.rglob("*")) == before       # check mode writes nothing


@pytest.mark.parametrize("example", ["drum", "heap", "hopper"])
def test_mesh_examples_have_their_parts(example):
    d = EXAMPLES / example
    assert (d / f"in.{example}").exists() and (d / "plot.py").exists()
    assert (d / "README.md").exists()
    text = (d / f"in.{example}").read_text()
    for mesh in [w for line in text.splitlines() if "mesh/surface" in line
                 for w in line.split() if w.endswith(".stl")]:
        assert (d / mesh).exists(), mesh
    assert "custom/vtk" in text and ("mesh/vtk" in text or "mesh/stl" in text)
