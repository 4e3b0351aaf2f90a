"""Two MPI ranks against one (issue 14's acceptance): the same physics up to the order of
summation, and bit for bit between two runs on two ranks.

Each case (tests/domain/mpi_cases.py) runs as a script of its own under ``mpiexec -n 2`` (the
mpich wheel of the ``mpi`` extra) and on one process, 200 steps from a state with contacts.
Tolerance: 1e-10 of the box size. The runs start from the same numbers and differ only in the
order in which the contact forces on a particle are summed (rows are ordered otherwise on two
ranks), a relative 1e-16 per step; over 200 steps of a dense packing that grows to ~1e-17 m
(measured: bed 8e-17 m, neck pair 5e-15 m over 15,600 steps, agglomerate 2e-18 m). A slip in
migration, a lost history row or a missing ghost shows at 1e-6 m or more.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
CASES = HERE / "mpi_cases.py"
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "bench"))
import workloads  # noqa: E402
from helpers import hertz_lines  # noqa: E402

MPIEXEC = shutil.which("mpiexec", path=os.path.dirname(sys.executable)) or shutil.which("mpiexec")
TOL = 1e-10


def _run(case: str, out: Path, ranks: int, cwd: Path, env: dict | None = None) -> dict:
    cmd = [sys.executable, str(CASES), case, str(out)]
    if ranks > 1:
        assert MPIEXEC, "mpiexec not found: pip install '.[mpi]' (the test extra has it)"
        cmd = [MPIEXEC, "-n", str(ranks)] + cmd
    full_env = {**os.environ, "JKRDEM_CASE_DIR": str(cwd), **(env or {})}
    full_env.pop("PMI_SIZE", None)
    proc = subprocess.run(cmd, cwd=cwd, env=full_env, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    with np.load(out) as f:
        return {k: f[k] for k in f.files}


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("mpi")
    for f in (HERE / "scripts").iterdir():
        shutil.copy(f, d)
    return d


def _compare(case: str, workdir: Path, env=None):
    one = _run(case, workdir / f"{case}-1.npz", 1, workdir, env)
    two = _run(case, workdir / f"{case}-2a.npz", 2, workdir, env)
    again = _run(case, workdir / f"{case}-2b.npz", 2, workdir, env)
    assert int(two["ranks"]) == 2 and int(one["ranks"]) == 1
    assert np.array_equal(one["ids"], two["ids"])
    size = float(np.max(one["box"][1] - one["box"][0]))
    length = one["box"][1] - one["box"][0]
    unwrap = [r["x"] + r["image"] * length for r in (one, two, again)]
    assert np.abs(unwrap[0] - unwrap[1]).max() <= TOL * size
    for name in ("x", "v", "omega", "image"):
        assert np.array_equal(two[name], again[name]), f"{name} differs between 2-rank runs"
    return one, two


@pytest.mark.parametrize("balance", ["", "command", "fix", "fix-neigh", "command-neigh"])
def test_jkr_bed_10k(workdir, balance):
    """The settled bed, on the default 1 x 1 x 2 grid (the bed fills the lower part of its box:
    1.74 times the mean count on one rank), after ``balance ... shift xyz`` and with
    ``fix balance 50 1.05 shift z``, each of which moves the cut to halve the particles; with
    ``weight neigh 0.8`` and 400 spheres apart above the bed (no pairs, 0.2 of the mean
    weight) the cut halves the weight instead, lower down, the same on every 2-rank run."""
    if not workloads.SHIPPED_10K.exists():
        pytest.fail(f"the benchmark bed {workloads.SHIPPED_10K} is missing")
    env = {"BALANCE": balance, "CLOUD": "1" if balance.endswith("neigh") else ""}
    one, two = _compare("bed", workdir, env)
    if balance == "fix":
        # balanced once at the set-up; at the later checks the counts are within 1.05
        assert int(two["balances"]) == 1 and float(two["imbalance"]) < 1.05
        assert int(one["balances"]) == 0
    if balance == "fix-neigh":
        # by count at the set-up (no list yet), by weight at step 50, then within 1.01
        assert int(two["balances"]) >= 2 and float(two["imbalance"]) < 1.01
    if balance.endswith("neigh"):
        by_count = _run("bed", workdir / "bed-count.npz", 2, workdir,
                        {**env, "BALANCE": balance.replace("-neigh", "")})
        # by count the cloud lifts the cut by 200 bed particles' worth; by weight it counts
        # 0.2 each, so the cut is some 160 particles, 0.6 mm, 0.01 of the box lower (measured
        # 0.289 against 0.299; a bin of the histogram is 1/4096)
        assert float(by_count["cut"]) - float(two["cut"]) > 5e-3


def test_group_functions_and_compute_reduce_in_a_run_see_every_rank(workdir):
    """A fix's variable evaluated in a run (each rank holding its own particles) reduces over
    the ranks: count, mass, ke, xcm, vcm, fcm, gyration, bound, a region and compute reduce
    max/ave/sum, every step, as on one process (1e-9 relative: the sums' order differs; the
    forces' summation differs by 1e-16 relative; ``fcm`` is a sum of forces that cancel to 1e-5
    of one particle's weight, so it gets 1e-9 of the largest |fz| sum's scale)."""
    env = {"REDUCE": "1"}
    one = _run("bed", workdir / "reduce-1.npz", 1, workdir, env)["reduced"]
    two = _run("bed", workdir / "reduce-2.npz", 2, workdir, env)["reduced"]
    assert one.shape == two.shape == (200, 13)
    scale = np.maximum(np.abs(one).max(axis=0), 1e-300)
    assert np.all(np.abs(one - two) <= 1e-9 * scale)
    assert np.all(one[:, 0] == 10000) and np.all(one[:, 9] > 0) and np.all(one[:, 9] < 10000)


def test_ranks_by_threads(workdir):
    """2 ranks x 2 threads each (``--threads`` per rank) against 1 process of 2 threads."""
    if not workloads.SHIPPED_10K.exists():
        pytest.fail(f"the benchmark bed {workloads.SHIPPED_10K} is missing")
    one, two = _compare("bed", workdir, {"THREADS": "2", "NUMBA_NUM_THREADS": "2"})
    assert int(two["threads"]) == 2


def test_neck_pair_crosses_subdomain_boundaries_1000_times(workdir):
    one, two = _compare("neck", workdir)
    for r in (one, two):
        assert int(r["crossings"]) >= 1000
        assert int(r["contacts"]) == 1 and int(r["neck"]) == 1    # held, δ < 0
        assert 0.0 < float(r["gap"])


def test_bonded_agglomerate_moves_across_boundaries(workdir):
    _compare("agglomerate", workdir)


def test_rotating_drum_with_moving_mesh(workdir):
    """Also what fix print writes during the run: the mesh force (summed over the ranks), ke,
    atoms, a reduce compute (evaluated over every particle) and the contact count."""
    _run("drum_settle", workdir / "settle.npz", 1, workdir)
    one, two = _compare("drum", workdir)
    assert one["printed"].shape == two["printed"].shape == (5, 5)      # steps 0, 50 ... 200
    assert np.all(one["printed"][:, 4] > 100)                            # contacts
    assert np.all(one["printed"][:, 2] == 400)
    np.testing.assert_allclose(two["printed"], one["printed"], rtol=1e-8, atol=1e-14)


@pytest.mark.parametrize("case", ["pack", "stream"])
def test_insertion_is_independent_of_the_rank_count(workdir, case):
    one, two = _compare(case, workdir)
    assert int(one["n"]) == int(two["n"]) > 0


def test_outlet_deletes_the_same_particles_on_any_rank_count(workdir):
    """Particles that fall through a massflow/mesh outlet are deleted (with their contacts, on
    every rank that held them) and counted: the total, read after the run, is the ranks' sum."""
    one, two = _compare("outlet", workdir)
    assert int(one["n"]) == int(two["n"])
    assert float(one["deleted"]) == float(two["deleted"]) > 10


@pytest.mark.parametrize("writers", [2, 4])
def test_restart_written_on_n_ranks_continues_on_one_and_two(workdir, writers):
    """One restart file whatever the rank count: written on 2 (or 4, a 2 x 2 grid) ranks from
    a settled pack with contacts, read on 1 and on 2: 100 more steps agree with the writers'
    own 100 (contact history, wall history and the insertion's schedule came through)."""
    cont = _run("restart_write", workdir / "rw.npz", writers, workdir)   # writes pack.restart
    cont1 = _run("restart_read", workdir / "rr1.npz", 1, workdir)
    cont2 = _run("restart_read", workdir / "rr2.npz", 2, workdir)
    size = float(np.max(cont["box"][1] - cont["box"][0]))
    assert int(cont["step"]) == int(cont1["step"]) == int(cont2["step"]) == 2800
    assert np.array_equal(cont["ids"], cont1["ids"]) and np.array_equal(cont["ids"], cont2["ids"])
    assert np.abs(cont["x"] - cont1["x"]).max() <= TOL * size
    assert np.abs(cont2["x"] - cont1["x"]).max() <= TOL * size
    assert int(cont1["contacts"]) > 100


def _jkrdem_on_two_ranks(script: str, cwd: Path) -> subprocess.CompletedProcess:
    path = cwd / "in.error_case"
    path.write_text(script)
    env = {k: v for k, v in os.environ.items() if k != "PMI_SIZE"}
    return subprocess.run([MPIEXEC, "-n", "2", sys.executable, "-m", "jkrdem", "run", str(path),
                           "--log", "none"], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=300)


_BOX = ("units si\nboundary f f f\nregion box block 0 0.01 0 0.01 0 0.01 units box\n"
        "create_box 1 box\n" + hertz_lines() + "fix integrate all nve/sphere\ntimestep 1e-6\n")


def test_a_script_mistake_stops_every_rank_with_one_message(workdir):
    proc = _jkrdem_on_two_ranks("processors 3 1 1\n" + _BOX + "run 10\n", workdir)
    assert proc.returncode == 2
    assert proc.stderr.count("no grid of that shape has 2 ranks") == 1
    assert "Traceback" not in proc.stderr


def test_a_particle_leaving_the_box_on_one_rank_stops_them_all(workdir):
    script = (_BOX + "create_atoms 1 single 0.002 0.005 0.005 units box\n"
              "create_atoms 1 single 0.008 0.005 0.005 units box\n"
              "set atom 2 diameter 0.001 density 2500 vx 500\n"
              "set atom 1 diameter 0.001 density 2500\nrun 100\n")
    proc = _jkrdem_on_two_ranks(script, workdir)
    assert proc.returncode != 0
    assert "particle 2 left the fixed boundary along x" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_dumps_gathered_in_one_file_or_one_per_rank(workdir):
    """``pack_*.txt``: one file per snapshot with every particle sorted by id, the same on 1
    and 2 ranks; ``pack_%_*.txt``: each rank writes its own particles (% → rank), which
    together are the same particles."""
    from jkrdem.io.dump_read import read_dump
    for f in workdir.glob("pack_*.txt"):
        f.unlink()
    _run("pack", workdir / "p1.npz", 1, workdir)
    one = read_dump(workdir / "pack_200.txt")
    assert not (workdir / "pack_1_200.txt").exists()
    (workdir / "pack_200.txt").rename(workdir / "pack_200_one.txt")
    _run("pack", workdir / "p2.npz", 2, workdir)
    two = read_dump(workdir / "pack_200.txt")
    assert np.array_equal(one.columns["id"], np.sort(one.columns["id"]))
    assert np.array_equal(one.columns["id"], two.columns["id"])
    np.testing.assert_allclose(two.columns["x"], one.columns["x"], rtol=0, atol=1e-12)
    parts = [read_dump(workdir / f"pack_{r}_200.txt") for r in (0, 1)]
    ids = np.sort(np.concatenate([p.columns["id"] for p in parts]))
    assert np.array_equal(ids, two.columns["id"]) and all(p.columns["id"].size for p in parts)


def test_np_option_starts_mpiexec(workdir):
    """``jkrdem run --np 2``: the same command under the mpich wheel's mpiexec; the summary
    names the ranks, as LAMMPS does."""
    path = workdir / "in.np"
    path.write_text(_BOX + "create_atoms 1 single 0.002 0.005 0.005 units box\n"
                    "create_atoms 1 single 0.008 0.005 0.005 units box\n"
                    "set atom * diameter 0.001 density 2500\nrun 20\n")
    env = {k: v for k, v in os.environ.items() if k != "PMI_SIZE"}
    proc = subprocess.run([sys.executable, "-m", "jkrdem", "run", "--np", "2", str(path),
                           "--log", "none"], cwd=workdir, env=env, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "Loop time of" in proc.stdout and "on 2 ranks x 1 thread(s) for 20 steps" in proc.stdout
    assert proc.stdout.count("Loop time of") == 1          # rank 0 speaks for both
