"""The composer's cache: one kernel file per model combination, keyed by the contact sources,
so a changed model (or changed sub-model code) is never served stale compiled code."""
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from jkrdem.contact import compose


def test_each_combination_has_its_own_source():
    a = compose.kernel_source("hertz", "history")
    b = compose.kernel_source("jkr", "history")
    c = compose.kernel_source("jkr", "no_history")
    assert len({a, b, c}) == 3
    assert "jkrdem.contact.normal.jkr import" in b and "normal.hertz import" not in b
    assert "tangential.no_history import" in c


def test_hash_follows_the_contact_sources(tmp_path, monkeypatch):
    copy = tmp_path / "contact"
    shutil.copytree(Path(compose.__file__).parent, copy,
                    ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(compose, "_CONTACT_DIR", copy)
    compose._source_hash.cache_clear()
    before = compose._source_hash()
    hertz = copy / "normal" / "hertz.py"
    hertz.write_text(hertz.read_text() + "\n# an edit\n")
    compose._source_hash.cache_clear()
    try:
        assert compose._source_hash() != before
    finally:
        compose._source_hash.cache_clear()


_PROBE = textwrap.dedent("""
    import json, math, sys
    sys.path.insert(0, {tests!r})
    from helpers import JKRTheory, W, e_star, make_sim, normal_force_on_1, place_pair
    model = sys.argv[1]
    sim = make_sim(f"model {{model}} tangential history", e=1.0)
    th = JKRTheory(W, e_star(), 0.5e-3)
    place_pair(sim, 1e-3, 1e-3, gap=-1e-6 * th.delta_c)
    sim.run(0)
    kernel = sim.pair.kernels._pair_chunk
    from jkrdem.contact.drivers import pair_forces
    print(json.dumps({{"f_over_fc": normal_force_on_1(sim) / th.Fc,
                      "hits": sum(kernel.stats.cache_hits.values()),
                      "loop_misses": sum(pair_forces.stats.cache_misses.values()),
                      "file": sim.pair.kernels.__file__}}))
""")


def _probe(model, env):
    out = subprocess.run([sys.executable, "-c", _PROBE.format(tests=str(Path(__file__).parents[1])),
                          model], env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_changed_model_is_not_served_stale_code(tmp_path):
    """Fresh caches; hertz compiled and cached first, then jkr in a new process sharing the
    caches: jkr must show its adhesive jump (−(8/9)F_c at touch), not hertz's zero force; a
    third process must load jkr from the cache."""
    env = dict(os.environ, JKRDEM_CACHE_DIR=str(tmp_path / "kernels"),
               NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    hertz = _probe("hertz", env)
    jkr = _probe("jkr", env)
    again = _probe("jkr", env)
    assert abs(hertz["f_over_fc"]) < 1e-3        # a tiny Hertz overlap: almost no force
    assert jkr["f_over_fc"] == pytest.approx(-8 / 9, abs=1e-5)
    assert hertz["file"] != jkr["file"] and jkr["hits"] == 0
    assert again["f_over_fc"] == jkr["f_over_fc"] and again["hits"] >= 1
    # the parallel loop is shared by every combination: compiled with hertz, loaded for jkr
    assert hertz["loop_misses"] == 1 and jkr["loop_misses"] == 0


def test_kernel_cache_only_in_a_private_folder(tmp_path, monkeypatch):
    """Generated kernels are code this process runs: a cache folder others may write into is
    not used (a fresh private folder is), and what runs is the source generated in memory."""
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o777)
    monkeypatch.setenv("JKRDEM_CACHE_DIR", str(shared))
    chosen = compose.cache_dir()
    assert chosen != shared and compose.private_dir(chosen)
    os.chmod(shared, 0o700)
    assert compose.cache_dir() == shared and compose.private_dir(shared)
    link = tmp_path / "link"
    link.symlink_to(shared)
    assert not compose.private_dir(link)


def test_generated_file_changed_on_disk_is_not_what_runs(tmp_path, monkeypatch):
    """Someone swaps the generated file between its check and its use: what runs is still
    the source generated in this process."""
    monkeypatch.setenv("JKRDEM_CACHE_DIR", str(tmp_path / "k"))
    compose.compose.cache_clear()
    compose._cache_folder.cache_clear()
    real_replace = os.replace

    def replace_then_tamper(src, dst):
        real_replace(src, dst)
        Path(dst).write_text("raise SystemExit('tampered')\n")

    try:
        monkeypatch.setattr(compose.os, "replace", replace_then_tamper)
        module = compose.compose("hertz", "history")
        monkeypatch.setattr(compose.os, "replace", real_replace)
        assert hasattr(module, "_pair_chunk")
        assert Path(module.__file__).read_text().startswith("raise SystemExit")
    finally:
        compose.compose.cache_clear()
        compose._cache_folder.cache_clear()
