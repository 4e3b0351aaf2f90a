"""Blow-ups and absurd sizes end in one located error line, never a signal or 'internal error'
(the four cases the script fuzzer found outside the front end; issue 11). Each runs a corpus
script through the CLI in a subprocess, so that a regression fails this test instead of
killing the test run."""
import re
import shutil
import subprocess
import sys
from pathlib import Path


VALID = Path(__file__).parents[1] / "scripts_corpus" / "valid"


def _run(tmp_path, name: str, old: str, new: str):
    text = (VALID / name).read_text()
    assert old in text
    for extra in VALID.iterdir():          # includes and meshes the script reads
        if extra.name != name:
            target = tmp_path / extra.name
            if extra.is_dir():
                shutil.copytree(extra, target)
            else:
                target.write_bytes(extra.read_bytes())
    (tmp_path / name).write_text(text.replace(old, new, 1))
    return subprocess.run([sys.executable, "-m", "jkrdem", "run", name, "--quiet"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=600)


def _one_error_line(out, pattern: str):
    err = out.stderr.strip()
    assert out.returncode == 2, (out.returncode, err)
    assert "Traceback" not in err and "internal error" not in err and "SystemError" not in err
    lines = [line for line in err.splitlines() if "Warning" not in line and line.strip()]
    assert len(lines) == 1 and re.search(pattern, lines[0]), err


def test_insertion_region_of_1e20_metres(tmp_path):
    out = _run(tmp_path, "insert_pack_and_rate.in", "region		bed block 0 0.02",
               "region		bed block 0 1e20")
    _one_error_line(out, r"insert_pack_and_rate\.in:\d+: .*(beyond ±1e100|outside|box)")


def test_huge_gravity_stops_with_the_step_and_particle(tmp_path):
    """Gravity 1e300: velocities overflow within a step; the division by zero inside the pair
    kernel (SystemError) is now inf/nan, and the state check names the step and particle."""
    out = _run(tmp_path, "sjkr_cohesion.in", "gravi all gravity 9.81", "gravi all gravity -1e300")
    _one_error_line(out, r"step \d+: .*(non-finite|left the fixed boundary|flew off|grown)")


def test_huge_time_step_in_a_shrink_wrapped_box(tmp_path):
    """Particles thrown to ~1e300 m in an ``m m m`` box: the neighbour grid no longer
    coarsens for ever (a hang), the run stops naming the cause."""
    out = _run(tmp_path, "label_jump_loop.in", "timestep	0.00001", "timestep	1e300")
    _one_error_line(out, r"(step \d+|label_jump_loop\.in:\d+): ")


def test_mesh_turned_about_a_far_point(tmp_path):
    """A triangle search over a mesh 1e20 m away divided by zero inside its parallel loop."""
    out = _run(tmp_path, "mesh_cup_lift.in", "rotate origin 0. 0. 0.", "rotate origin 1e20 0. 0.")
    assert out.returncode in (0, 2), out.stderr
    assert "Traceback" not in out.stderr and "internal error" not in out.stderr
    assert "SystemError" not in out.stderr
