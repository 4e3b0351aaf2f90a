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


def test_the_readme_parameter_study_finds_the_jkr_pull_off_force(tmp_path):
    """examples/pulloff/study.py, the README's Python example: for each surface energy the
    largest tension equals F_c = 1.5 pi w R*. The force is read every 100 steps of a pull of
    27000; near its maximum the JKR curve is flat, so the sampled peak is within 1e-3."""
    import subprocess
    import sys
    study = EXAMPLES / "pulloff" / "study.py"
    out = subprocess.run([sys.executable, str(study)], cwd=tmp_path, capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    rows = [line.split() for line in out.stdout.splitlines()[1:]]
    assert [float(r[0]) for r in rows] == [0.02, 0.05, 0.1]
    for row in rows:
        assert float(row[3]) == pytest.approx(1.0, abs=1e-3)
    assert not list(tmp_path.iterdir())            # the API writes no log of its own
