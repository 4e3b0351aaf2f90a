"""I/O faults: a write that fails (a full disk, a file-size limit) stops the run with one line
naming the file and the step, leaves what was published before intact and no temporary file
behind; a single-file dump keeps its whole snapshots; killed runs' temporaries are cleaned at
the next run in that folder; a closed screen pipe (``| head``) ends without a traceback.

The faults are real ones: each CLI run of the driver below goes on under a soft
``RLIMIT_FSIZE`` just above the file that was there (the kernel then refuses the write with
EFBIG, whatever library writes: ours, meshio, h5py's buffer), and in-process tests replace
``os.write``/``os.replace`` by ones that fail with ENOSPC."""
from __future__ import annotations

import errno
import json
import os
import re
import subprocess
import sys
import time

import pytest

from jkrdem import cli
from jkrdem.io import atomic
from jkrdem.io.atomic import AtomicAppender, atomic_write

from test_confinement import BASE, DATA, WRITERS, place, write_stl_here  # noqa: F401 (fixture)

resource = pytest.importorskip("resource")
fcntl = pytest.importorskip("fcntl")

DRIVER = r"""
import contextlib, io, json, os, resource, sys
from jkrdem.cli import main
soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
results = []
for workdir, argv, limit in json.load(open(sys.argv[1])):
    os.chdir(workdir)
    err, out = io.StringIO(), io.StringIO()
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, hard))
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            status = main(argv)
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
    results.append({"status": status, "stderr": err.getvalue()})
print(json.dumps(results))
"""
LONG = "x" * 300        # a print longer than the limit
# writer -> (script lines, name in the script, the file that was there before, the limit)
CASES = {name: WRITERS[name] + (64,) for name in WRITERS
         if name not in ("dump custom", "log", "print file", "write_restart")}
CASES["print file"] = (f'print "{LONG}" file {{f}}', "p.txt", "p.txt", 64)
CASES["print append"] = (f'print "{LONG}" append {{f}}', "p.txt", "p.txt", 64)
CASES["write_restart"] = ("run 1\nwrite_restart {f}", "r.restart", "r.restart", 2048)
# the fixes' files start with their title: too long for the limit, so the first write fails
# (file: the replacement is not published; append: the lines are cut off again)
CASES["fix print file"] = (f'fix p all print 1 "x" file {{f}} title "{LONG}"\nrun 1', "fp.txt",
                           "fp.txt", 64)
CASES["fix print append"] = (f'fix p all print 1 "x" append {{f}} title "{LONG}"\nrun 1',
                             "fa.txt", "fa.txt", 64)
CASES["fix ave/time file"] = (f'fix a all ave/time 1 1 1 v_k file {{f}} title1 "{LONG}"\n'
                              "variable k equal step\nrun 1", "at.txt", "at.txt", 64)


def drive(jobs, tmp_path) -> list[dict]:
    jobs_file = tmp_path / "jobs.json"
    jobs_file.write_text(json.dumps(jobs))
    proc = subprocess.run([sys.executable, "-c", DRIVER, str(jobs_file)], capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.splitlines()[-1])


def temporaries(folder) -> list[str]:
    return [p.name for p in folder.rglob("*") if p.name.endswith(".tmp")]


def one_line(result) -> str:
    lines = result["stderr"].strip().splitlines()
    assert result["status"] == 2 and len(lines) == 1, result
    assert "Traceback" not in lines[0] and "internal error" not in lines[0]
    return lines[0]


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """Every writer's case, the single-file dump and the log in one driver process, after a
    run without a limit that compiles (and caches) the kernels."""
    base = tmp_path_factory.mktemp("full")
    jobs = []
    warm = base / "warm"
    warm.mkdir()
    write_stl_here(warm)
    for name in ("two.data", "in.x"):
        (warm / name).write_text(DATA if name == "two.data" else BASE + "run 1\n")
    jobs.append((str(warm), ["run", "in.x", "--quiet"], resource.RLIM_INFINITY))
    for name, (lines, target, before, limit) in CASES.items():
        work = base / re.sub(r"\W", "_", name)
        work.mkdir()
        write_stl_here(work)
        (work / "two.data").write_text(DATA)
        (work / "in.x").write_text(BASE + lines.format(f=target) + "\n")
        (work / before).write_text("old\n")
        jobs.append((str(work), ["run", "in.x", "--quiet", "--log", "none"], limit))
    single = base / "single"
    single.mkdir()
    write_stl_here(single)
    (single / "two.data").write_text(DATA)
    (single / "in.x").write_text(BASE + "dump d all custom 1 d.txt id x y z\nrun 20\n")
    jobs.append((str(single), ["run", "in.x", "--quiet", "--log", "none"], 800))
    log = base / "log"
    log.mkdir()
    write_stl_here(log)
    (log / "two.data").write_text(DATA)
    (log / "in.x").write_text(BASE + "thermo 1\nlog l.txt\nrun 50\n")
    jobs.append((str(log), ["run", "in.x", "--quiet", "--log", "none"], 700))
    out = drive(jobs, base)
    assert out[0]["status"] == 0, out[0]
    return base, dict(zip(list(CASES) + ["single", "log"], out[1:]))


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_failed_write_is_one_line_and_keeps_the_file_before(name, results):
    base, res = results
    lines, target, before, _ = CASES[name]
    work = base / re.sub(r"\W", "_", name)
    line = one_line(res[name])
    assert re.match(r"^in\.x:\d+: ", line), line
    assert f"cannot write {'restart file ' if name == 'write_restart' else ''}'{before}'" in line
    if name != "write_restart":        # restart.py's message, which names no step
        assert re.search(r"at step \d+", line), line
    assert (work / before).read_text() == "old\n"
    assert temporaries(work) == []


def test_a_single_file_dump_keeps_its_whole_snapshots(results):
    base, res = results
    line = one_line(res["single"])
    assert "dump d: cannot write 'd.txt' at step" in line
    lines = (base / "single" / "d.txt").read_text().splitlines()
    snapshots, k = 0, 0
    while k < len(lines):             # each: 9 item lines and as many rows as it says
        assert lines[k] == "ITEM: TIMESTEP" and lines[k + 2] == "ITEM: NUMBER OF ATOMS"
        k += 9 + int(lines[k + 3])
        snapshots += 1
    assert k == len(lines) and snapshots >= 1
    step = int(re.search(r"at step (\d+)", line).group(1))
    assert snapshots == step         # steps 0 .. step-1 were written whole
    assert temporaries(base / "single") == []


def test_a_full_log_names_the_step_and_keeps_whole_lines(results):
    base, res = results
    line = one_line(res["log"])
    assert re.search(r"log: cannot write 'l.txt' at step \d+", line), line
    text = (base / "log" / "l.txt").read_text()
    assert text.endswith("\n") and len(text) <= 700 and "Step" in text


# -- in-process, with ENOSPC ------------------------------------------------------------------
def _enospc(*args, **kw):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_failed_rename_leaves_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "f.txt"
    target.write_text("old")
    monkeypatch.setattr(atomic.os, "replace", _enospc)
    with pytest.raises(OSError) as e:
        atomic_write(target, "new")
    assert e.value.errno == errno.ENOSPC and e.value.filename == str(target)
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["f.txt"]


def test_appender_cuts_a_failed_batch_off(tmp_path, monkeypatch):
    target = tmp_path / "d.txt"
    app = AtomicAppender(target)
    app.write(b"one\n")
    real = os.write

    def half_then_full(fd, data):        # half the batch reaches the disk, then it is full
        monkeypatch.setattr(atomic.os, "write", _enospc)
        return real(fd, bytes(data[: len(data) // 2]))

    monkeypatch.setattr(atomic.os, "write", half_then_full)
    with pytest.raises(OSError, match="No space"):
        app.write(b"two two two\n")
    monkeypatch.setattr(atomic.os, "write", real)
    app.publish()
    assert target.read_text() == "one\n" and temporaries(tmp_path) == []


def test_enospc_in_a_cli_run_names_file_and_step(place, capsys, monkeypatch):
    work, _ = place
    (work / "in.x").write_text(BASE + "dump d all custom 1 post/d_*.txt id x\nrun 3\n")
    real, calls = os.write, []

    def full_at_the_third(fd, data):
        calls.append(fd)
        return _enospc() if len(calls) == 3 else real(fd, data)

    monkeypatch.setattr(atomic.os, "write", full_at_the_third)
    assert cli.main(["run", "in.x", "--quiet", "--log", "none"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"in.x:{BASE.count(chr(10)) + 2}: run: dump d: cannot write "
                   "'post/d_2.txt' at step 2: No space left on device; what was published "
                   "before is left as it was"]
    assert sorted(p.name for p in (work / "post").iterdir()) == ["d_0.txt", "d_1.txt"]


# -- stale temporaries ------------------------------------------------------------------------
def test_stale_temporaries_are_cleaned_at_the_next_run_in_that_folder(place, capsys):
    work, _ = place
    post = work / "post"
    post.mkdir()
    old = time.time() - 3600
    stale = [post / ".d_0.txt.ab12cd34.tmp", work / ".log.jkrdem.k_9x2zqa.tmp"]
    fresh = post / ".d_1.txt.q1w2e3r4.tmp"          # a write in progress that does not lock
    locked = post / ".e.txt.zzzzzzzz.tmp"           # a live writer's
    other = post / "notes.tmp"                      # not a name jkrdem gives
    for p in stale + [fresh, locked, other]:
        p.write_text("x")
    for p in stale + [locked, other]:
        os.utime(p, (old, old))
    fd = os.open(locked, os.O_RDONLY)
    fcntl.flock(fd, fcntl.LOCK_EX)
    try:
        (work / "in.x").write_text(BASE + "dump d all custom 1 post/d_*.txt id x\nrun 1\n")
        assert cli.main(["run", "in.x", "--quiet"]) == 0, capsys.readouterr().err
    finally:
        os.close(fd)
    assert not any(p.exists() for p in stale)
    assert fresh.exists() and locked.exists() and other.exists()


# -- a closed screen pipe ---------------------------------------------------------------------
@pytest.mark.parametrize("args", [["--help"], ["run", "in.x"]])
def test_a_closed_pipe_ends_without_a_traceback(args, place):
    work, _ = place
    (work / "in.x").write_text(BASE + "thermo 1\ndump d all custom 1 d.txt id x\nrun 20\n")
    read_end, write_end = os.pipe()
    os.close(read_end)                   # nobody reads: the first write fails with EPIPE
    try:
        proc = subprocess.run([sys.executable, "-m", "jkrdem", *args], cwd=work,
                              stdout=write_end, stderr=subprocess.PIPE, text=True, timeout=600)
    finally:
        os.close(write_end)
    assert proc.stderr == "" and proc.returncode == 141, proc.stderr
