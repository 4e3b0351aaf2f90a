"""LIGGGHTS-PUBLIC's own tutorials (``shared/peer/liggghts-tutorials``, unchanged) through the
two front ends: ``jkrdem run`` (the CLI) and ``Simulation.file()`` (the Python API). One
implementation runs both, so every dump they write must be byte-identical (issue 12). Both
routes run with one thread, so that the thread advisor's timing-dependent choice cannot
change the order of floating-point sums between them.

Each tutorial also has to land on what LIGGGHTS printed for it for the particles at the end
(REFERENCE.md; see RUNS): DEM runs are chaotic, so bulk values are not compared here.

The tutorial that jkrdem refuses on purpose (``in.oldModels``: the pre-3.0 pair styles) ends
in one clear error line.
"""
from __future__ import annotations

import filecmp
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

# beside the checkout, as CI lays it out, or the project's shared folder
PEER = next((p / "peer" / "liggghts-tutorials" for p in (
    Path(__file__).resolve().parents[2] / "shared", Path("/work/shared"))
    if (p / "peer" / "liggghts-tutorials").is_dir()), Path("/nonexistent"))

# script -> particles at the end as LIGGGHTS printed them (REFERENCE.md). Two counts follow
# the random numbers (jkrdem's own) or the chaos of the run, and are compared within a
# tolerance: the packing's is what insert/pack draws from two templates to reach a volume
# fraction (jkrdem 337, 1 %); movingMeshGran's is what stays in the box after the bucket turns
# and spills particles out of it (thermo_modify lost ignore; jkrdem 1330, 3 %). The others
# insert a fixed number and keep them all: exact.
TOLERANCE = {"packing/in.packing": 0.01, "movingMeshGran/in.movingMeshGran": 0.03}
RUNS = {
    "packing/in.packing": 338,
    "cohesion/in.cohesion": 1000,
    "cohesion/in.noCohesion": 1000,
    "contactModels/in.newModels": 1800,
    "meshGran/in.meshGran": 500,
    "movingMeshGran/in.movingMeshGran": 1355,
    "insert_stream/in.insert_stream": 1200,
    "insert_stream/in.insert_stream_reset_timestep": 1800,
    "conveyor/in.conveyor": None,           # LIGGGHTS was not run on it: no count to compare
}
# scripts that continue another one's restart: the other runs first, by the same route
BEFORE = {"insert_stream/in.insert_stream_reset_timestep": "in.insert_stream"}
REFUSED = {"contactModels/in.oldModels": "old pair style"}

API_DRIVER = r"""
import json, os, sys
import jkrdem
os.chdir(sys.argv[1])
sim = jkrdem.Simulation()
sim.threads = 1
sim.file(sys.argv[2])
json.dump({"atoms": int(sim.state.n)}, open("api-result.json", "w"))
"""

pytestmark = pytest.mark.skipif(not PEER.is_dir(), reason="shared/peer not beside the checkout")


def _copy(script: str, where: Path) -> Path:
    folder = where / Path(script).parent.name
    shutil.copytree(PEER / Path(script).parent, folder)
    return folder


def _cli(folder: Path, name: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "jkrdem", "run", name, "--threads", "1",
                           "--quiet"], cwd=folder, capture_output=True, text=True, timeout=900)


def _api(folder: Path, name: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", API_DRIVER, str(folder), name], cwd=folder,
                          capture_output=True, text=True, timeout=900)


def _dumps(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in (folder / "post").rglob("*")
                  if p.is_file() and not p.name.endswith(".restart"))


@pytest.mark.parametrize("script", sorted(RUNS))
def test_tutorial_runs_the_same_through_the_cli_and_the_api(script, tmp_path):
    cli_dir, api_dir = _copy(script, tmp_path / "cli"), _copy(script, tmp_path / "api")
    name = Path(script).name
    names = [BEFORE[script], name] if script in BEFORE else [name]

    def route(job):
        run, folder = job
        for each in names:
            done = run(folder, each)
            if done.returncode:
                break
        return done

    with ThreadPoolExecutor(2) as pool:           # the two routes side by side on two cores
        cli, api = pool.map(route, [(_cli, cli_dir), (_api, api_dir)])
    assert cli.returncode == 0, cli.stderr
    assert api.returncode == 0, api.stderr
    assert "Traceback" not in cli.stderr + api.stderr
    dumps = _dumps(cli_dir)
    assert dumps and dumps == _dumps(api_dir)
    match, mismatch, errors = filecmp.cmpfiles(cli_dir, api_dir, dumps, shallow=False)
    assert not mismatch and not errors, mismatch + errors
    atoms = json.loads((api_dir / "api-result.json").read_text())["atoms"]
    if RUNS[script] is not None:
        assert atoms == pytest.approx(RUNS[script], rel=TOLERANCE.get(script, 0.0))
    assert atoms > 0 and f"with {atoms} particles" in (cli_dir / "log.jkrdem").read_text()


@pytest.mark.parametrize("script, message", sorted(REFUSED.items()))
def test_refused_tutorials_end_in_one_error_line(script, message, tmp_path):
    folder = _copy(script, tmp_path)
    cli = _cli(folder, Path(script).name)
    assert cli.returncode == 2
    lines = cli.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and lines[0].startswith(Path(script).name)
