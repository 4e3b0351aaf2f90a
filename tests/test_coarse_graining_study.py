"""Coarse-graining acceptance (issue 6, contact-models.md §8), the packing half of
examples/coarse_graining: a JKR bed with ℓ = 2 reproduces the ℓ = 1 bed's bulk packing
fraction within 2 %, and the log states the scalings.

The bed is examples/coarse_graining/in.pack as the study runs it: JKR spheres (mean radius
1 mm, uniform ±10 %, E = 5 MPa, e = 0.5, μ = 0.5, γ = 1 J/m²: granular Bond number
F_c/mg = 46; no rolling friction) poured by insert/pack (solid fraction 0.3 in a block 12 cm
high) into a periodic 24 mm × 24 mm box with a floor, 0.3 s: 4820 spheres at ℓ = 1, about 603
at ℓ = 2, where the script says only `coarsegraining 2` (the default rule, w × ℓ) — same script,
same box. Measured: the solid fraction of the slab from 3 diameters above the floor to 3 below
the free surface (exact sphere–slab volumes; examples/coarse_graining/analysis.py). The sample:
ℓ = 1 with the study's first seed, ℓ = 2 with its first four (about 50 s on one core).

What is asserted and why the bound is honest:
- |φ(ℓ = 2, mean of 4 seeds) / φ(ℓ = 1) − 1| < 2 %, the acceptance bound itself. Measured
  here: 0.5498 against 0.5509, 0.5583, 0.5553, 0.5536 (mean 0.5545): +0.86 %. The seed-to-seed
  spread of one bed is 0.45 % (ℓ = 1) and 0.55 % (ℓ = 2), so this sample's statistical error
  is ≈ 0.5 %, and the bound holds by more than twice that. The study (run.py: 2 seeds at
  ℓ = 1, 6 at ℓ = 2) gives +0.63 % ± 0.39 %.
- The bound is not a trivial one: adhesion loosens the bed (φ < 0.575 asserted; without
  adhesion the same pour packs to 0.599), a change of about 8 %, four times the bound, and the
  other rule (w × ℓ², `adhesion_scaling quadratic`) misses it in the study (−3.6 % ± 0.5 %).
The runs are deterministic (fixed seeds, one thread), so the test does not flicker.
The angle-of-repose half of the acceptance (±2°) is measured by examples/coarse_graining/run.py
(about 5 min of ℓ = 1 heaps: too long for this suite) and reported in its README.
"""
from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import numpy as np
import pytest

from jkrdem.cli import main

STUDY = Path(__file__).resolve().parents[1] / "examples" / "coarse_graining"
SEEDS = [(32452843, 15485863), (32452867, 15485917), (32452883, 15485927),
         (32452909, 15485933)]          # the first seeds of run.py
SIDE = 0.024                            # in.pack's box side


def _analysis():
    spec = importlib.util.spec_from_file_location("cg_analysis", STUDY / "analysis.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _run(tmp: Path, l: int, seed: tuple[int, int]) -> tuple[Path, Path]:
    log = tmp / f"log_l{l}_s{seed[0]}.txt"
    argv = ["run", "in.pack", "-var", "l", str(l), "-var", "seed", str(seed[0]),
            "-var", "tseed", str(seed[1]), "--threads", "1", "--quiet", "--log", str(log)]
    assert main(argv) == 0
    return tmp / f"final_l{l}_linear_s{seed[0]}.txt", log


@pytest.fixture(scope="module")
def beds(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cg_study")
    shutil.copy(STUDY / "in.pack", tmp / "in.pack")
    an = _analysis()
    import os
    old = os.getcwd()
    os.chdir(tmp)
    try:
        fine, fine_log = _run(tmp, 1, SEEDS[0])
        coarse = [_run(tmp, 2, s) for s in SEEDS]
    finally:
        os.chdir(old)
    phi1 = an.bulk_packing(an.read_dump(fine), SIDE ** 2)
    phi2 = [an.bulk_packing(an.read_dump(d), SIDE ** 2) for d, _ in coarse]
    return {"fine": phi1, "coarse": phi2, "fine_log": fine_log.read_text(),
            "coarse_log": coarse[0][1].read_text()}


def test_coarse_bed_has_one_eighth_of_the_particles_in_the_same_box(beds):
    n1 = beds["fine"]["n"]
    for b in beds["coarse"]:
        assert b["n"] == pytest.approx(n1 / 8, rel=0.05)
        assert b["diameter"] == pytest.approx(2 * beds["fine"]["diameter"], rel=0.02)
    # the slab is bulk: at least 5 coarse diameters thick
    assert all(b["hi"] - b["lo"] > 5 * b["diameter"] for b in beds["coarse"])


def test_bulk_packing_fraction_within_two_percent(beds):
    phi1 = beds["fine"]["phi"]
    phi2 = float(np.mean([b["phi"] for b in beds["coarse"]]))
    assert phi1 < 0.575                      # adhesion loosens the bed (0.599 without it)
    assert abs(phi2 / phi1 - 1.0) < 0.02, (phi1, [b["phi"] for b in beds["coarse"]])


def test_log_states_the_scalings(beds):
    text = beds["coarse_log"]
    assert "coarsegraining 2: radii of inserted particles x 2" in text
    assert "coarsegraining 2: neighbour skin" in text
    assert "neighbor: skin 0.0002 x coarsegraining 2 = 0.0004" in text
    assert "coarsegraining 2: JKR work of adhesion w x 2" in text
    assert "w = 4;" in text                  # 2 gamma x l
    assert "w = 2;" in beds["fine_log"]
