"""The script corpus, through the real command line.

``scripts_corpus/malformed/*.in``: each starts with ``# expect: LINE SUBSTRING``; ``jkrdem run``
must exit 2 with exactly one line on stderr, ``<file>:<LINE>: ...`` containing SUBSTRING, and
no traceback. ``scripts_corpus/valid/*.in``: LIGGGHTS-tutorial-style scripts that must run
(exit 0); each ``# expect-log: TEXT`` line names a line its log file must contain, each
``# expect-file: PATH`` a file the run must write (relative to its working directory). The
mesh files of ``valid/meshes/`` (written by its make_meshes.py) are copied beside each run, as
LIGGGHTS scripts read them relative to the working directory.

All scripts of one corpus run in one ``python -m jkrdem``-like process (a driver calling
``jkrdem.cli.main`` per script, each in its own working directory, stderr captured per script),
so the start-up is paid once; a few are also run as their own ``python -m jkrdem`` process.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

CORPUS = Path(__file__).parent / "scripts_corpus"
MALFORMED = sorted((CORPUS / "malformed").glob("*.in"))
VALID = sorted((CORPUS / "valid").glob("*.in"))

DRIVER = r"""
import contextlib, io, json, os, sys
from jkrdem.cli import main
jobs = json.load(open(sys.argv[1]))
results = {}
for name, workdir, argv in jobs:
    os.chdir(workdir)
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        status = main(argv)
    log = open("log.jkrdem").read() if os.path.exists("log.jkrdem") else None
    files = sorted(os.path.relpath(os.path.join(d, f), workdir)
                   for d, _, names in os.walk(workdir) for f in names)
    results[name] = {"status": status, "stderr": err.getvalue(), "log": log, "files": files}
json.dump(results, open(sys.argv[2], "w"))
"""


def expectation(path: Path) -> tuple[int, str]:
    first = path.read_text().splitlines()[0]
    m = re.match(r"# expect: (\d+) (.+)$", first)
    assert m, f"{path.name}: the first line must be '# expect: LINE SUBSTRING'"
    return int(m.group(1)), m.group(2)


def log_expectations(path: Path) -> list[str]:
    return re.findall(r"^# expect-log: (.+)$", path.read_text(), flags=re.M)


def file_expectations(path: Path) -> list[str]:
    return re.findall(r"^# expect-file: (.+)$", path.read_text(), flags=re.M)


def run_driver(jobs, tmp: Path) -> dict:
    jobs_file, out_file = tmp / "jobs.json", tmp / "results.json"
    jobs_file.write_text(json.dumps(jobs))
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.run([sys.executable, "-c", DRIVER, str(jobs_file), str(out_file)],
                          capture_output=True, text=True, timeout=1800, env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr, proc.stderr[-3000:]
    return json.loads(out_file.read_text())


@pytest.fixture(scope="module")
def malformed_results(tmp_path_factory):
    base = tmp_path_factory.mktemp("malformed")
    jobs = []
    for path in MALFORMED:
        work = base / path.stem
        work.mkdir()
        shutil.copy(path, work / path.name)        # run as 'jkrdem run name.in' in its folder
        jobs.append([path.name, str(work), ["run", path.name, "--quiet"]])
    return run_driver(jobs, base)


@pytest.fixture(scope="module")
def valid_results(tmp_path_factory):
    base = tmp_path_factory.mktemp("valid")
    jobs = []
    meshes = CORPUS / "valid" / "meshes"      # STL files the mesh scripts read (cwd-relative)
    for path in VALID:
        work = base / path.stem
        work.mkdir()
        shutil.copytree(meshes, work / "meshes")
        jobs.append([path.name, str(work), ["run", str(path), "--quiet"]])
    return run_driver(jobs, base)


def test_the_corpus_is_large_enough():
    assert len(MALFORMED) >= 40 and len(VALID) >= 10


@pytest.mark.parametrize("path", MALFORMED, ids=lambda p: p.stem)
def test_malformed_script_fails_with_one_located_line(path, malformed_results):
    line, substring = expectation(path)
    result = malformed_results[path.name]
    stderr = result["stderr"]
    assert result["status"] == 2, stderr
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith(f"{path.name}:{line}: "), lines[0]
    assert substring in lines[0], lines[0]
    assert "Traceback" not in stderr


@pytest.mark.parametrize("path", VALID, ids=lambda p: p.stem)
def test_valid_script_runs(path, valid_results):
    result = valid_results[path.name]
    assert result["status"] == 0, result["stderr"]
    assert result["stderr"] == ""
    wanted = log_expectations(path)
    assert wanted, f"{path.name} has no '# expect-log:' line"
    printed = result["log"].splitlines()     # whole lines: the echoed comments do not count
    for text in wanted:
        assert text in printed, f"{text!r} is no line of the log of {path.name}"
    for name in file_expectations(path):
        assert name in result["files"], f"{path.name} did not write {name}: {result['files']}"


@pytest.mark.parametrize("name", ["unknown_command", "undefined_variable", "continued_line"])
def test_malformed_scripts_as_their_own_process(name, tmp_path):
    path = CORPUS / "malformed" / f"{name}.in"
    shutil.copy(path, tmp_path / path.name)
    line, substring = expectation(path)
    proc = subprocess.run([sys.executable, "-m", "jkrdem", "run", path.name, "--quiet"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 2
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{path.name}:{line}: ")
    assert substring in lines[0] and "Traceback" not in proc.stderr


@pytest.mark.parametrize("path", [p for p in VALID if "print" not in p.read_text()
                                  or " file " not in p.read_text()], ids=lambda p: p.stem)
def test_valid_scripts_pass_check(path, tmp_path, monkeypatch, capsys):
    """``jkrdem check`` accepts every valid script (values that need particles or a run, such
    as ``$(z[500])`` in a print, are not evaluated). Scripts that write their own input files
    with ``print ... file`` are left out: check mode writes nothing."""
    from jkrdem.cli import main
    shutil.copytree(CORPUS / "valid" / "meshes", tmp_path / "meshes")
    monkeypatch.chdir(tmp_path)
    assert main(["check", str(path)]) == 0, capsys.readouterr().err
