"""Smoke tests of the issue-6 examples (examples/coarse_graining, examples/agglomerate,
examples/rolling_heap): every script passes ``jkrdem check`` from its own directory, with the
``-var`` settings its run.py uses, and writes nothing; and the measurements the drivers make
(bulk packing fraction, heap flank angles, fragments over intact bonds) are right on inputs
whose answer is known. Fast: no simulation step is run."""
from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from jkrdem.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

CHECKS = [
    ("coarse_graining", "in.pack", []),
    ("coarse_graining", "in.pack", ["-var", "l", "2"]),
    ("coarse_graining", "in.pack", ["-var", "l", "2", "-var", "scaling", "quadratic"]),
    ("coarse_graining", "in.heap2d", []),
    ("coarse_graining", "in.heap2d", ["-var", "l", "2"]),
    ("coarse_graining", "in.heap2d", ["-var", "l", "2", "-var", "scaling", "quadratic"]),
    ("agglomerate", "in.agglomerate", []),
    ("agglomerate", "in.agglomerate", ["-var", "v", "0.125"]),
    ("rolling_heap", "in.rolling_heap", []),
    ("rolling_heap", "in.rolling_heap", ["-var", "rf", "off", "-var", "mur", "0"]),
    ("rolling_heap", "in.rolling_heap", ["-var", "rf", "epsd2", "-var", "mur", "0.25"]),
]


@pytest.mark.parametrize("example, script, var", CHECKS,
                         ids=[f"{e}/{s}{' ' + ' '.join(v[1::2]) if v else ''}"
                              for e, s, v in CHECKS])
def test_script_passes_check(example, script, var, monkeypatch, capsys):
    d = EXAMPLES / example
    monkeypatch.chdir(d)
    before = set(d.rglob("*"))
    status = main(["check", script, *var])
    out, err = capsys.readouterr()
    assert status == 0, f"{example}/{script}:\n{out}\n{err}"
    assert "no problems found" in out + err
    assert set(d.rglob("*")) == before


@pytest.mark.parametrize("example, parts", [
    ("coarse_graining", ["in.pack", "in.heap2d", "analysis.py", "run.py", "README.md",
                         "coarse_graining.png"]),
    ("agglomerate", ["in.agglomerate", "agglomerate.data", "make_agglomerate.py", "run.py",
                     "plot.py", "README.md", "agglomerate.png"]),
    ("rolling_heap", ["in.rolling_heap", "run.py", "plot.py", "README.md", "rolling_heap.png"]),
])
def test_example_has_its_parts(example, parts):
    for name in parts:
        assert (EXAMPLES / example / name).exists(), f"{example}/{name}"


def _load(example: str, name: str):
    spec = importlib.util.spec_from_file_location(f"{example}_{name}",
                                                  EXAMPLES / example / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_bulk_packing_of_a_simple_cubic_bed_is_pi_over_6():
    an = _load("coarse_graining", "analysis")
    r, n, layers = 0.001, 8, 30
    g = np.stack(np.meshgrid(np.arange(n), np.arange(n), np.arange(layers), indexing="ij"),
                 axis=-1).reshape(-1, 3)
    x = (g + 0.5) * 2 * r
    p = {"x": x[:, 0], "y": x[:, 1], "z": x[:, 2], "radius": np.full(len(x), r)}
    b = an.bulk_packing(p, (n * 2 * r) ** 2)
    # the slab spans whole layers up to a part of one: within 1 % of π/6
    assert b["phi"] == pytest.approx(math.pi / 6, rel=0.01)
    assert b["lo"] == pytest.approx(6 * r) and b["surface"] == pytest.approx(60 * r, abs=r)


@pytest.mark.parametrize("example, module", [("coarse_graining", "analysis"),
                                             ("rolling_heap", "run")])
def test_heap_angles_of_a_synthetic_trapezoid(example, module):
    """Spheres filling a trapezoid with a flat top and flanks of 30° are fitted to 30° ± 1.5°
    (the profile is the highest top in one-diameter columns, which steps along the flank)."""
    mod = _load(example, module)
    r, theta, height, top = 0.001, math.radians(30.0), 0.03, 0.025
    xs, zs = [], []
    for x in np.arange(-0.1, 0.1, 2 * r):
        h = min(height, (top + height / math.tan(theta) - abs(x)) * math.tan(theta))
        for z in np.arange(r, max(h - r, r) + 1e-12, 2 * r):
            if h > 0 and z + r <= h + 1e-12:
                xs.append(x)
                zs.append(z)
    xs, zs = np.array(xs), np.array(zs)
    p = {"x": xs, "y": np.zeros_like(xs), "z": zs, "radius": np.full(len(xs), r)}
    h = mod.heap_angles(p)
    assert h["left"] == pytest.approx(30.0, abs=1.5) and h["right"] == pytest.approx(30.0, abs=1.5)


def test_fragments_are_components_over_intact_bonds():
    run = _load("agglomerate", "run")
    pairs = np.array([[1, 2], [2, 3], [4, 5]])          # 1-2-3 and 4-5; 6 alone
    d = run.describe(6, pairs)
    assert d["count"] == 3 and d["multi"] == 2 and d["sizes"] == [3, 2, 1]
    assert d["largest"] == pytest.approx(0.5)
