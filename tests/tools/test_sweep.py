"""jkrdem sweep: the grid, the table, failures and kills, resume, a dask cluster. Every run is
the two-sphere script in.tiny (one model combination: numba compiles it once, on disk)."""
import csv
import shutil
from pathlib import Path

import pytest

from jkrdem.core.errors import InputError
from jkrdem.tools import sweep as sweep_tool
from jkrdem.tools.sweep.options import parse
from jkrdem.tools.sweep.worker import TEST_KILL

TINY = Path(__file__).with_name("in.tiny")
GRID = ["-var", "gamma", "0.02", "0.05", "0.1", "-var", "steps", "200", "400"]
RESULTS = ["--result", "sep=v_separation", "--result", "F=c_fp"]


def rows(out):
    with open(out / "results.csv") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sweep")
    script = tmp / "in.tiny"
    shutil.copy(TINY, script)
    out = tmp / "out"
    argv = [str(script), *GRID, *RESULTS, "--workers", "2", "--out", str(out), "--quiet"]
    outcome = sweep_tool.sweep(parse(argv))
    return script, out, argv, outcome


def test_grid_of_six_runs_gives_six_rows(local):
    script, out, argv, outcome = local
    assert outcome.launched == 6
    table = rows(out)
    assert [(r["gamma"], r["steps"]) for r in table] == [
        (g, s) for g in ("0.02", "0.05", "0.1") for s in ("200", "400")]
    for r in table:
        assert r["status"] == "ok", r["error"]
        # the puller moves 1e-4 m/s for steps x 1e-6 s from 1.5 um overlap
        assert float(r["sep"]) == pytest.approx(-1.5e-6 + 1e-10 * int(r["steps"]), rel=1e-6)
        assert (out / r["log"]).is_file()
    forces = [float(r["F"]) for r in table if r["steps"] == "200"]
    assert forces[0] > forces[1] > forces[2]    # more adhesion pulls the puller back harder
    assert (out / "results.parquet").is_file() and (out / "results.png").is_file()


def test_rerun_resumes(local):
    script, out, argv, first = local
    again = sweep_tool.sweep(parse(argv))
    assert again.launched == 0 and again.rows == first.rows
    (out / "runs" / "gamma=0.05_steps=400" / "result.json").unlink()
    once_more = sweep_tool.sweep(parse(argv))
    assert once_more.launched == 1
    assert [r["F"] for r in once_more.rows] == pytest.approx([r["F"] for r in first.rows])


def test_changed_script_is_refused(local, tmp_path):
    script, out, argv, _ = local
    changed = tmp_path / "in.tiny"
    changed.write_text(script.read_text() + "\n# changed\n")
    argv = [str(changed)] + argv[1:]
    with pytest.raises(InputError, match="another version of the script"):
        sweep_tool.sweep(parse(argv))


def test_dask_cluster_gives_the_same_table(local, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    script, out, argv, first = local
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                  dashboard_address=None) as cluster:
        argv = [str(script), *GRID, *RESULTS, "--scheduler", cluster.scheduler_address,
                "--out", str(tmp_path / "dask"), "--quiet"]
        outcome = sweep_tool.sweep(parse(argv))
    assert outcome.launched == 6
    strip = lambda rs: [{k: v for k, v in r.items() if k != "seconds"} for r in rs]
    assert strip(outcome.rows) == strip(first.rows)


def test_killed_run_is_retried_then_reported(tmp_path, monkeypatch):
    monkeypatch.setenv(TEST_KILL, "gamma=0.02_steps=100:1,gamma=0.05_steps=100:9")
    argv = [str(TINY), "-var", "gamma", "0.02", "0.05", "oops", "0.1", "-var", "steps", "100",
            "--result", "F=c_fp", "--workers", "2", "--retries", "1",
            "--out", str(tmp_path / "out"), "--quiet"]
    status = sweep_tool.main(argv)
    assert status == 3
    table = {r["gamma"]: r for r in rows(tmp_path / "out")}
    assert table["0.02"]["status"] == "ok" and table["0.02"]["attempts"] == "2"
    assert table["0.05"]["status"] == "killed" and table["0.05"]["attempts"] == "2"
    assert "signal 9" in table["0.05"]["error"]
    assert table["oops"]["status"] == "failed" and "oops" in table["oops"]["error"]
    assert table["0.1"]["status"] == "ok" and table["0.1"]["attempts"] == "1"


def test_bad_command_lines():
    with pytest.raises(InputError, match="did you mean --workers"):
        parse([str(TINY), "-var", "a", "1", "--worker", "2"])
    with pytest.raises(InputError, match="nothing to sweep"):
        parse([str(TINY)])
    with pytest.raises(InputError, match="NAME=EXPR"):
        parse([str(TINY), "-var", "a", "1", "--result", "c_fp"])
    with pytest.raises(InputError, match="cannot open"):
        parse(["nope.in", "-var", "a", "1"])


def test_scheduler_without_dask_names_the_extra(monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "dask.distributed", None)     # import fails
    from jkrdem.tools.sweep.backends import make_backend
    with pytest.raises(InputError, match=r"jkrdem\[dask\]"):
        make_backend(2, "tcp://127.0.0.1:8786")
