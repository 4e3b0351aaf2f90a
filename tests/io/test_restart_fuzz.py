"""Seeded fuzzing of restart files: no corrupted or crafted restart may crash jkrdem.

Two valid restarts are written by the real command line (a JKR bed in contact on a floor wall,
with a per-atom wall history; a two-type bed being filled by insert/rate/region, whose fixes
keep random streams and counters). From them come the cases:

- ``flip``: 1 to 4 bytes anywhere in a checksummed restart changed; every one must be refused
  as corrupted (the checksum covers every byte);
- ``cut``: a checksummed restart truncated; refused as truncated;
- ``oldflip``: the same byte flips in a restart without checksum (as written before it
  existed), where the HDF5 library meets the damage itself;
- ``craft``: one field of a restart without checksum rewritten with h5py: values set to
  NaN/inf/huge/negative/out-of-range indices, shapes and dtypes changed, datasets, attributes
  and groups deleted, JSON attributes broken; ``sealed``: the same with a valid checksum
  recomputed, so only the validation stands between the file and the kernels.

Every case runs ``jkrdem run`` on a script doing ``read_restart``, declaring the fixes again
and ``run 10``. The cases run in a few driver processes (``jkrdem.cli.main`` per case, its
stderr captured, as tests/test_script_corpus.py does) so that the start-up is paid once per
process; a case that kills its process by a signal or hangs is named, and the rest go on in a
new process. A case passes when it ends in success or in exactly one error line of the CLI,
with no traceback and no "internal error". The seed is printed with every failure;
``JKRDEM_RESTART_FUZZ_SEED`` picks another.
"""
from __future__ import annotations

import contextlib
import faulthandler
import io
import json
import os
import random
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

SEED = int(os.environ.get("JKRDEM_RESTART_FUZZ_SEED", "20250611"))
COUNTS = {"flip": 100, "cut": 30, "oldflip": 40, "craft": 40, "sealed": 250}
BATCHES = 2              # driver processes run side by side (the machine has 2 cores)
CASE_TIMEOUT = 120.0     # s; a case normally takes well under a second
CLI = ["--quiet", "--threads", "1", "--log", "none"]

BED = """
units si
atom_style granular
boundary p p f
region box block 0 0.012 0 0.012 0 0.03 units box
create_box 1 box
lattice sc 0.002 origin 0.5 0.5 0.5
region lat block 0 0.012 0 0.012 0 0.008 units box
create_atoms 1 region lat
set type 1 diameter 0.002 density 2500
displace_atoms all random 0.00003 0.00003 0.00003 4242 units box
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 0.05
pair_style gran model jkr/general tangential history
pair_coeff * *
neighbor 0.0002 bin
timestep 1e-5
"""
BED_FIXES = """
fix floor all wall/gran model jkr/general tangential history primitive type 1 zplane 0.0
fix integrate all nve/sphere
fix g all gravity 9.81 vector 0 0 -1
"""
FILL = """
units si
atom_style granular
boundary p p f
region reg block 0 0.01 0 0.01 0 0.02 units box
create_box 2 reg
neighbor 0.0003 bin
fix m1 all property/global youngsModulus peratomtype 5e6 5e6
fix m2 all property/global poissonsRatio peratomtype 0.45 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.3 0.3 0.3 0.3
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
"""
FILL_FIXES = """
region bed block 0 0.01 0 0.01 0 0.008 units box
fix g all gravity 9.81 vector 0 0 -1
fix zwall all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0005
fix pts2 all particletemplate/sphere 1 atom_type 2 density constant 2500 radius constant 0.0004
fix pdd1 all particledistribution/discrete 1. 2 pts1 0.7 pts2 0.3
fix ins all insert/rate/region seed 86028121 distributiontemplate pdd1 nparticles 200 particlerate 100000 insert_every 5 overlapcheck yes vel constant 0 0 -0.5 region bed
fix integrate all nve/sphere
"""
BASES = {"bed": (BED + BED_FIXES + "run 50\n", BED_FIXES),
         "fill": (FILL + FILL_FIXES + "run 100\n", FILL_FIXES)}
READER = "read_restart case.h5\n{fixes}run 10\n"
ONE_ERROR_LINE = re.compile(r"^(in\.read:\d+: |jkrdem: )")


# -- the cases ---------------------------------------------------------------------------
def _write_bases(tmp: Path) -> dict[str, Path]:
    paths = {}
    for name, (script, _) in BASES.items():
        (tmp / f"in.{name}").write_text(script + f"write_restart {name}.h5\n")
        out = subprocess.run([sys.executable, "-m", "jkrdem", "run", f"in.{name}", *CLI],
                             cwd=tmp, capture_output=True, text=True, timeout=600)
        assert out.returncode == 0, out.stderr
        paths[name] = tmp / f"{name}.h5"
    return paths


def _without_checksum(src: Path, dst: Path) -> None:
    """The restart as jkrdem wrote it before checksums: the same groups, datasets and
    attributes in a plain HDF5 file."""
    import h5py
    with h5py.File(src, "r") as a, h5py.File(dst, "w") as b:
        for key, value in a.attrs.items():
            b.attrs[key] = value
        for key in a:
            a.copy(a[key], b, name=key)


def _seal(path: Path) -> None:
    """Recompute the checksum of a restart rewritten with h5py (what a careful forger does)."""
    from jkrdem.io import restart
    restart.seal_restart(path)


def _targets(path: Path) -> tuple[list, list]:
    """(datasets, attributes) of a restart: [(path, fields-name)], [(group, attribute)]."""
    import h5py
    datasets, attrs = [], []
    with h5py.File(path, "r") as h:
        names = json.loads(h["particles"].attrs["fields"])

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                label = name
                if name.startswith("particles/f"):
                    label = f"{name} ({names[int(name.rsplit('f', 1)[1])]})"
                datasets.append((name, label))
            for key in obj.attrs:
                attrs.append((name, key))
        attrs.extend(("/", key) for key in h.attrs)
        h.visititems(visit)
    return datasets, attrs


_FLOATS = (np.nan, np.inf, -np.inf, 1e300, -1e300, 0.0, -1e-3, 1e-300)
_INTS = (-1, 0, 1, 2, 10 ** 9, 2 ** 31 - 1, -2 ** 31, 2 ** 62)
_TEXTS = ("", "[", "{", "null", "[]", "{}", "1e999", '"x"', "[1, 2]", "[[1], [2]]", "\u00ff\u00fe",
          "NaN", '{"all": 3}', '["bin", "type", [], [[7]]]', "model nonsense", "lj", "ppq",
          '[0.0, -1.0, 3, "never"]', '{"rng": 5}', '{"all": 1, "g": 1}')


def _craft(rng: random.Random, path: Path, datasets: list, attrs: list) -> str:
    """Rewrite one field of the restart at ``path``; returns what was done."""
    import h5py
    with h5py.File(path, "r+") as h:
        what = rng.random()
        if what < 0.55:
            name, label = rng.choice(datasets)
            data = h[name][()]
            op = rng.choice(("value", "value", "value", "all", "shape", "dtype", "delete",
                             "shuffle"))
            if op == "delete":
                del h[name]
                return f"dataset {label} deleted"
            if op == "shape":
                variants = [data[:-1], np.concatenate([data, data[:1]]) if data.ndim else data,
                            data.reshape(-1), data[..., :-1] if data.ndim > 1 else data[None],
                            np.zeros(()), data[:0]]
                k = rng.randrange(len(variants))
                new = variants[k]
                del h[name]
                h[name] = new
                return f"dataset {label} reshaped {data.shape} -> {new.shape}"
            if op == "dtype":
                kinds = (np.float32, np.int64, np.int8, np.bool_, "S3")
                kind = rng.choice(kinds)
                new = (np.full(data.shape, b"abc", dtype="S3") if kind == "S3"
                       else data.astype(kind))
                del h[name]
                h[name] = new
                return f"dataset {label} as {np.dtype(kind)}"
            if op == "shuffle":
                if data.ndim == 0 or data.shape[0] < 2:
                    return "nothing (dataset too small to shuffle)"
                order = list(range(data.shape[0]))
                rng.shuffle(order)
                h[name][...] = data[order]
                return f"dataset {label} rows shuffled"
            if data.size == 0:
                return f"nothing ({label} is empty)"
            flat = data.reshape(-1).copy()
            if data.dtype.kind == "f":
                value = rng.choice(_FLOATS)
            elif data.dtype.kind in "iu":
                info = np.iinfo(data.dtype)
                choice = rng.choice(_INTS + (int(flat.max()) + 1, -int(flat.max())))
                value = int(min(max(choice, info.min), info.max))
            else:
                value = not bool(flat[0])
            if op == "all":
                flat[:] = value
                h[name][...] = flat.reshape(data.shape)
                return f"dataset {label} all := {value!r}"
            k = rng.randrange(flat.size)
            flat[k] = value
            h[name][...] = flat.reshape(data.shape)
            return f"dataset {label} element {k} := {value!r}"
        if what < 0.95:
            group, key = rng.choice(attrs)
            target = h[group].attrs
            old = target[key]
            op = rng.random()
            if op < 0.15:
                del target[key]
                return f"attribute {group}:{key} deleted"
            if isinstance(old, str):
                if op < 0.45 and old:
                    cut = rng.randrange(len(old))
                    target[key] = old[:cut]
                    return f"attribute {group}:{key} cut at {cut}"
                if op < 0.6:
                    value = rng.choice(_INTS + _FLOATS)
                    target[key] = value
                    return f"attribute {group}:{key} := {value!r}"
                value = rng.choice(_TEXTS)
                target[key] = value
                return f"attribute {group}:{key} := {value!r}"
            if op < 0.3:
                value = rng.choice(_TEXTS)
            else:
                value = rng.choice(_FLOATS + _INTS)
            target[key] = value
            return f"attribute {group}:{key} := {value!r}"
        group = rng.choice(("box", "particles", "materials", "neighbor", "fixes",
                            *[f"fixes/{k}" for k in h.get("fixes", {})]))
        if group in h:
            del h[group]
        return f"group {group} deleted"


def _flip(rng: random.Random, data: bytes) -> tuple[bytes, str]:
    buf = bytearray(data)
    done = []
    for _ in range(rng.randint(1, 4)):
        k = rng.randrange(len(buf))
        mask = rng.randrange(1, 256)
        buf[k] ^= mask
        done.append(f"byte {k} ^= {mask:#04x}")
    return bytes(buf), ", ".join(done)


def make_cases(seed: int, bases: dict[str, Path], work: Path) -> list[dict]:
    """Each case: a folder with ``in.read`` and ``case.h5``; returns their descriptions."""
    rng = random.Random(seed)
    plain, targets = {}, {}
    for name, path in bases.items():
        plain[name] = work / f"{name}.plain.h5"
        _without_checksum(path, plain[name])
        targets[name] = _targets(plain[name])
    cases = []
    for kind, count in COUNTS.items():
        for _ in range(count):
            base = rng.choice(sorted(bases))
            folder = work / f"case{len(cases):03d}"
            folder.mkdir()
            target = folder / "case.h5"
            if kind in ("flip", "oldflip"):
                source = bases[base] if kind == "flip" else plain[base]
                data, what = _flip(rng, source.read_bytes())
                target.write_bytes(data)
            elif kind == "cut":
                data = bases[base].read_bytes()
                size = rng.randrange(len(data))
                target.write_bytes(data[:size])
                what = f"cut to {size} of {len(data)} bytes"
            else:
                shutil.copy(plain[base], target)
                what = _craft(rng, target, *targets[base])
                if kind == "sealed":
                    _seal(target)
            (folder / "in.read").write_text(READER.format(fixes=BASES[base][1]))
            cases.append({"k": len(cases), "kind": kind, "base": base, "what": what,
                          "dir": str(folder)})
    return cases


# -- running them --------------------------------------------------------------------------
def _drive(case_file: str) -> None:
    """Driver process: every case through ``jkrdem.cli.main``, one JSON line each. A
    "START k" line goes out before each, so a case that kills the process can be named."""
    from jkrdem.cli import main
    for case in json.loads(Path(case_file).read_text()):
        print(f"START {case['k']}", flush=True)
        os.chdir(case["dir"])
        err, out = io.StringIO(), io.StringIO()
        faulthandler.dump_traceback_later(CASE_TIMEOUT, exit=True)
        start = time.perf_counter()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            status = main(["run", "in.read", *CLI])
        faulthandler.cancel_dump_traceback_later()
        print(json.dumps({"k": case["k"], "status": status, "stderr": err.getvalue(),
                          "stdout": out.getvalue(), "s": time.perf_counter() - start}),
              flush=True)


def _start(cases: list[dict], work: Path, tag: str) -> tuple[subprocess.Popen, Path]:
    case_file = work / f"batch-{tag}.json"
    case_file.write_text(json.dumps(cases))
    env = dict(os.environ, PYTHONUNBUFFERED="1", PYTHONFAULTHANDLER="1")
    proc = subprocess.Popen([sys.executable, __file__, str(case_file)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, cwd=work)
    return proc, case_file


def run_cases(cases: list[dict], work: Path) -> tuple[dict, dict]:
    """{k: result} of the cases that finished and {k: why} of those that killed or hung
    their driver process; the cases after such one go on in a new process."""
    from fuzz_driver import wait_batch     # the parent only: drivers run this file alone
    results, dead = {}, {}
    pending = [cases[i::BATCHES] for i in range(BATCHES)]
    restarts = 0
    while any(pending):
        running = []
        for i, todo in enumerate(pending):
            if todo:
                running.append((i, todo) + _start(todo, work, f"{i}-{restarts}"))
        pending = [[] for _ in range(BATCHES)]
        for i, todo, proc, _ in running:
            started, why = wait_batch(proc, len(todo), CASE_TIMEOUT, results, 1500)
            if started is not None:
                dead[started] = why
                pending[i] = [c for c in todo if c["k"] > started]
        restarts += 1
        if len(dead) > 40:
            break
    return results, dead


# numpy's warnings (with the source line Python shows under each): absurd but accepted values
# (a Young's modulus of 1e300 is refused neither by a script nor here) overflow in reports
WARNING = re.compile(r"^\S.*:\d+: \w*Warning: .*\n(  .*\n)?", re.M)


def judge(case: dict, result: dict | None, dead: str | None) -> str | None:
    """None when the case ended as it must, else what went wrong."""
    if dead is not None:
        return dead
    if result is None:
        return "not run (too many crashes before it)"
    status, stderr = result["status"], WARNING.sub("", result["stderr"])
    lines = stderr.splitlines()
    if "Traceback" in stderr or "internal error" in stderr or "Exception ignored" in stderr:
        return f"status {status}, stderr: {stderr[-1500:]}"
    if status == 0:
        if case["kind"] in ("flip", "cut"):
            return "a damaged checksummed restart was read without complaint"
        return None if not stderr.strip() else f"success but stderr: {stderr[-1500:]}"
    if status != 2 or len(lines) != 1 or not ONE_ERROR_LINE.match(lines[0]):
        return f"status {status}, expected one error line; stderr: {stderr[-1500:]}"
    if case["kind"] == "flip" and "corrupted" not in lines[0]:
        return f"not refused as corrupted: {lines[0]}"
    if case["kind"] == "cut" and "truncated" not in lines[0]:
        return f"not refused as truncated: {lines[0]}"
    return None


def test_restart_fuzz(tmp_path):
    started = time.perf_counter()
    bases = _write_bases(tmp_path)
    cases = make_cases(SEED, bases, tmp_path)
    assert len(cases) >= 200
    results, dead = run_cases(cases, tmp_path)
    failures = []
    for case in cases:
        why = judge(case, results.get(case["k"]), dead.get(case["k"]))
        if why is not None:
            failures.append(f"seed {SEED} case {case['k']} [{case['kind']} of {case['base']}: "
                            f"{case['what']}]: {why}")
    warned = [f"case {c['k']} [{c['what']}]: {WARNING.search(results[c['k']]['stderr'])[0]}"
              for c in cases if c["k"] in results and WARNING.search(results[c["k"]]["stderr"])]
    summary = {}
    for result in results.values():
        line = result["stderr"].strip()
        key = "ok" if result["status"] == 0 else re.sub(r"^in\.read:\d+: ", "", line)[:40]
        summary[key] = summary.get(key, 0) + 1
    print(f"restart fuzz: seed {SEED}, {len(cases)} cases, {len(results)} finished, "
          f"{len(dead)} killed their process, {len(failures)} failures, "
          f"{time.perf_counter() - started:.0f} s")
    for key, count in sorted(summary.items(), key=lambda kv: -kv[1])[:25]:
        print(f"  {count:4d}  {key}")
    print(f"{len(warned)} cases printed a numpy warning besides their result:", *warned,
          sep="\n  ")
    assert not failures, f"{len(failures)} of {len(cases)} cases failed:\n" + "\n".join(
        failures[:40])
    # the crafted cases must reach the kernels too, or the fuzzing proves little
    ran = sum(1 for c in cases if c["kind"] in ("craft", "sealed")
              and results[c["k"]]["status"] == 0)
    assert ran >= 10, f"only {ran} crafted cases were read and run"


if __name__ == "__main__":
    _drive(sys.argv[1])
