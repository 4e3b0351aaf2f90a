"""Issue 13 acceptance, reduced: wet spheres (cohesion easo/capillary/viscous) collapse from a
column into a steeper, higher and narrower heap than dry ones — examples/column_collapse at a
third of its size, measured by the example's own `heap_angle` (imported from its run.py).

The runs are in.column_collapse as the example runs it (`run.jkrdem_args`), smaller: 1000
spheres (radius 0.9-1.1 mm, rho = 2500, E = 5 MPa, mu = 0.5, rolling friction cdt 0.1) in a
tube of 11 mm radius (the example: 3000 in 15 mm), settled for 0.15 s into a column 22-23 mm
high, twice its radius (the example: 2.3 times), released, 0.4 s of collapse. Dry: `cohesion off`
(liquid 0); wet: liquid content 0.005 of water (sigma = 0.072 N/m, capillary force at contact
3.8 x a sphere's weight). 20-40 s on one core with the kernels cached (on the shared 2-core
machine, as busy as it was); a cold numba cache adds the compilation of both models.

Measured (insertion seed 32452843, the one asserted; two other seeds in brackets):
dry 5.2 deg (7.5, 6.2), wet 19.9 deg (15.8, 15.3); heap height 6.1 mm against 11.2 mm (dry
6.4, 6.2; wet 11.4, 10.2); run-out 72 mm against 21 mm (62, 62; 23, 23).

Why the margins are robust: the two heaps differ in kind, not by a few degrees. Dry spheres
are stopped only by rolling resistance and spread into a mound three spheres high that runs
out three times as far; wet ones are held by bridges four times their weight and keep a mesa
almost twice as high. Over the three seeds the wet-minus-dry gap is 8.3-14.7 deg (mean 10.7);
the asserted 5 deg is below the smallest, so a change of the engine that only reshuffles the
realisation (another rounding, another insertion order) keeps it, while losing the capillary
force (wet spheres that roll out like dry ones) fails it. The height and run-out ratios
asserted (1.4, 0.5) lie as far outside the measured ones (1.65-1.84, 0.30-0.36). The small
heap's wet angle is the least certain number (its sectors range from 13 deg to 43 deg); the
example's heaps of 3000 spheres (README.md) give the trend with the content at full size.
The runs are deterministic (fixed seeds, one thread).
"""
from __future__ import annotations

import importlib.util
import math
import os
from pathlib import Path

import pytest

from jkrdem.cli import main

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "column_collapse"
REDUCED = ("-var", "N", "1000", "-var", "Rc", "0.011", "-var", "H", "0.055",
           "-var", "tsettle", "7500", "-var", "tcollapse", "20000", "-var", "seed", "32452843")
WET = "0.005"


def _example():
    spec = importlib.util.spec_from_file_location("column_collapse_run", EXAMPLE / "run.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def heaps(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("column_collapse")
    ex = _example()
    old = os.getcwd()
    os.chdir(tmp)
    try:
        out = {}
        for liquid in ("0", WET):
            log = tmp / f"log_{liquid}.txt"
            assert main(ex.jkrdem_args(liquid, REDUCED, log=str(log))) == 0
            out[liquid] = ex.heap_angle(ex.read_dump(tmp / f"collapse_{liquid}.txt"))
            out[liquid]["log"] = log.read_text()
    finally:
        os.chdir(old)
    return out


def test_dry_runs_without_and_wet_with_liquid_bridges(heaps):
    dry, wet = (next(line for line in heaps[k]["log"].splitlines()
                     if line.startswith("contact model:")) for k in ("0", WET))
    assert "cohesion" not in dry                         # cohesion off
    assert "cohesion easo/capillary/viscous" in wet
    assert "cohesion easo/capillary/viscous: sigma = 0.072" in heaps[WET]["log"]
    for h in heaps.values():
        assert h["particles"] == 1000                    # none lost


def test_wet_heap_is_steeper_than_the_dry_one_by_a_clear_margin(heaps):
    dry, wet = heaps["0"]["angle"], heaps[WET]["angle"]
    assert math.isfinite(dry) and math.isfinite(wet)
    assert 2.0 < dry < 12.0                              # a real, low dry heap (measured 5.2)
    assert wet > dry + 5.0, f"dry {dry:.1f} deg, wet {wet:.1f} deg"


def test_wet_heap_is_higher_and_runs_out_less(heaps):
    dry, wet = heaps["0"], heaps[WET]
    assert wet["height"] > 1.4 * dry["height"]
    assert wet["runout"] < 0.5 * dry["runout"]
