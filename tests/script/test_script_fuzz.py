"""Seeded fuzzing of input scripts: no mutation of a valid script may crash jkrdem.

The bases are the scripts of ``tests/scripts_corpus/valid`` (with ``materials.inc`` and the
STL meshes beside them), each first made short: every ``run`` is rewritten to a few steps
(``STEPS``; ``run N upto`` to the step a few steps on), as the fuzzing is about the front end,
not the physics, and 2000 cases must fit in 5 minutes on 2 cores. Particle counts are not
capped: the corpus creates at most 200 particles, and a mutation asking for billions must be
refused, not run. Each case applies 1 to 3 of these mutations to one base:

- ``del_token``, ``dup_token``, ``swap_tokens`` (within a line or between two lines),
  ``del_line``, ``dup_line``, ``swap_lines``;
- ``number``: a number (a whole word or inside a formula) set to NaN, inf, huge, tiny,
  negative, zero or a non-number (not scaled by moderate factors: a box 1000 times larger
  is a valid script that fills with 1000 times more particles and only takes long);
- ``truncate``: the script cut at a random byte; ``bytes``: 1 to 4 random bytes inserted
  (NUL, control characters, quotes, ``$ & #``, invalid UTF-8 included);
- ``misspell``: a keyword with a letter dropped, doubled, swapped, changed or its case changed.

Cases run in ``BATCHES`` driver processes side by side (``jkrdem.cli.main`` per case, as
tests/test_script_corpus.py does), each first running the unmutated short bases, which must
succeed and which load every kernel the corpus uses (so no case pays a compile it does not
cause itself). A case that kills its process by a signal or hangs is named and the rest go on
in a new process. A quarter of the cases run ``jkrdem check`` instead, which goes on past
each error and so reaches the later lines. A run passes when it ends in success (empty
stderr) or in exactly one ``file:line: ...`` error line with status 2; a check when every
line it prints is ``file:line: ...`` but its summary. Any traceback, "internal error",
"Exception ignored", signal, hang or unlocated error fails, printed with the seed, the case
and the mutated script (numpy's overflow warnings for values such as 1e300 are counted and
shown, as in tests/io/test_restart_fuzz.py). ``JKRDEM_SCRIPT_FUZZ_SEED`` picks another seed,
``JKRDEM_SCRIPT_FUZZ_CASES`` another count.

A script that loops for ever by ``jump`` is a valid LAMMPS script (LAMMPS loops for ever too),
so the driver ends a case after ``JUMP_LIMIT`` jumps and counts it as ``endless loop``.
"""
from __future__ import annotations

import contextlib
import difflib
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

SEED = int(os.environ.get("JKRDEM_SCRIPT_FUZZ_SEED", "20250612"))
NCASES = int(os.environ.get("JKRDEM_SCRIPT_FUZZ_CASES", "2000"))
BATCHES = 2              # driver processes side by side (the CI machine has 2 cores)
CASE_TIMEOUT = 120.0     # s; a case takes well under a second, a first compile tens
STEPS = 3                # steps of every run of a base
JUMP_LIMIT = 1000        # the corpus's loops jump at most 64 times
CHECK_SHARE = 0.25       # cases run by 'jkrdem check', which goes on after each error
CLI = ["--quiet", "--threads", "1", "--log", "none"]
VALID = Path(__file__).parents[1] / "scripts_corpus" / "valid"

# Known failures whose cause lies outside the script front end: (regex on the failure text,
# what happens, the file that must change). They pass but are printed; keep it short.
KNOWN_FAILURES: list[tuple[str, str, str]] = []      # fixed: see tests/core/test_blow_ups.py


# -- the bases ---------------------------------------------------------------------------
def shorten(text: str) -> str:
    """Every ``run`` of ``text`` made ``STEPS`` steps long (``upto`` to STEPS past the step
    the shortened runs before it reach)."""
    lines, step = [], 0
    for line in text.splitlines():
        words = line.split()
        if len(words) >= 2 and words[0] == "run":
            upto = words[2:3] == ["upto"]
            step += STEPS
            line = f"run\t\t{step} upto" if upto else f"run\t\t{STEPS}"
        lines.append(line)
    return "\n".join(lines) + "\n"


def bases() -> dict[str, str]:
    return {p.name: shorten(p.read_text()) for p in sorted(VALID.glob("*.in"))}


# -- the mutations -----------------------------------------------------------------------
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
WORD = re.compile(r"[A-Za-z_][A-Za-z_/]{2,}")
_VALUES = ("nan", "NaN", "inf", "-inf", "1e300", "-1e300", "1e309", "1e20",
           "9223372036854775808", "0", "0.0", "-0", "1e-300", "-1", "NULL", "*", "1.2.3", "")
_BYTES = b"\x00\x01\x07\t\r\x0b\x0c\x1b\x7f\x80\xa0\xc3\xe2\xff\"'$&#{}()[]*\\%;"


def _code_lines(lines: list[str]) -> list[int]:
    return [i for i, line in enumerate(lines) if line.strip() and not
            line.lstrip().startswith("#")]


def _mutate_tokens(rng, lines, op) -> str:
    code = _code_lines(lines)
    if not code:
        return f"{op}: no line left"
    i = rng.choice(code)
    words = lines[i].split()
    k = rng.randrange(len(words))
    if op == "del_token":
        del words[k]
    elif op == "dup_token":
        words.insert(k, words[k])
    else:
        j = rng.choice(code) if rng.random() < 0.4 else i
        other = words if j == i else lines[j].split()
        m = rng.randrange(len(other))
        words[k], other[m] = other[m], words[k]
        if j != i:
            lines[j] = " ".join(other)
    lines[i] = " ".join(words)
    return f"{op} on line {i + 1}"


def _mutate_lines(rng, lines, op) -> str:
    code = _code_lines(lines)
    if not code:
        return f"{op}: no line left"
    i = rng.choice(code)
    if op == "del_line":
        del lines[i]
        return f"line {i + 1} deleted"
    if op == "dup_line":
        lines.insert(rng.randrange(len(lines) + 1), lines[i])
        return f"line {i + 1} duplicated"
    j = rng.choice(code)
    lines[i], lines[j] = lines[j], lines[i]
    return f"lines {i + 1} and {j + 1} swapped"


def _mutate_number(rng, lines) -> str:
    spots = [(i, m) for i in _code_lines(lines) for m in NUMBER.finditer(lines[i])]
    if not spots:
        return "number: none left"
    i, m = rng.choice(spots)
    x = m.group(0)
    value = rng.choice(_VALUES + (f"-{x}".replace("--", ""),))
    lines[i] = lines[i][:m.start()] + value + lines[i][m.end():]
    return f"number {x} on line {i + 1} -> {value}"


def _misspell(rng, lines) -> str:
    spots = [(i, m) for i in _code_lines(lines) for m in WORD.finditer(lines[i])]
    if not spots:
        return "misspell: no word left"
    i, m = rng.choice(spots)
    w, k = m.group(0), rng.randrange(len(m.group(0)))
    op = rng.choice(("drop", "double", "swap", "change", "case"))
    if op == "drop":
        new = w[:k] + w[k + 1:]
    elif op == "double":
        new = w[:k] + w[k] + w[k:]
    elif op == "swap" and k + 1 < len(w):
        new = w[:k] + w[k + 1] + w[k] + w[k + 2:]
    elif op == "case":
        new = w.swapcase() if rng.random() < 0.5 else w.capitalize()
    else:
        new = w[:k] + rng.choice("abcdefghijklmnopqrstuvwxyz_") + w[k + 1:]
    lines[i] = lines[i][:m.start()] + new + lines[i][m.end():]
    return f"{w} on line {i + 1} -> {new}"


KINDS = ("del_token", "dup_token", "swap_tokens", "del_line", "dup_line", "swap_lines",
         "number", "number", "truncate", "bytes", "misspell", "misspell")


def mutate(rng: random.Random, text: str) -> tuple[bytes, list[str], str]:
    """(the mutated script, the kinds applied, what was done)."""
    lines = text.splitlines()
    kinds = [rng.choice(KINDS) for _ in range(rng.choice((1, 1, 1, 2, 3)))]
    done, data = [], None
    for kind in kinds:
        if kind in ("truncate", "bytes"):
            data = ("\n".join(lines) + "\n").encode()
            if kind == "truncate":
                cut = rng.randrange(len(data))
                data, what = data[:cut], f"cut at byte {cut}"
            else:
                what = []
                for _ in range(rng.randint(1, 4)):
                    k, b = rng.randrange(len(data) + 1), bytes([rng.choice(_BYTES)])
                    data = data[:k] + b + data[k:]
                    what.append(f"{b!r} at {k}")
                what = "bytes " + ", ".join(what)
            lines = data.decode("utf-8", "replace").splitlines()
            done.append(what)
            continue
        data = None
        if kind in ("del_token", "dup_token", "swap_tokens"):
            done.append(_mutate_tokens(rng, lines, kind))
        elif kind in ("del_line", "dup_line", "swap_lines"):
            done.append(_mutate_lines(rng, lines, kind))
        elif kind == "number":
            done.append(_mutate_number(rng, lines))
        else:
            done.append(_misspell(rng, lines))
    if data is None:
        data = ("\n".join(lines) + "\n").encode()
    return data, kinds, "; ".join(done)


def make_cases(seed: int, n: int) -> list[dict]:
    rng = random.Random(seed)
    texts = bases()
    names = sorted(texts)
    cases = []
    for k in range(n):
        base = rng.choice(names)
        data, kinds, what = mutate(rng, texts[base])
        mode = "check" if rng.random() < CHECK_SHARE else "run"
        cases.append({"k": k, "base": base, "kinds": kinds, "what": what, "mode": mode,
                      "script": data.decode("latin-1")})
    return cases


# -- running them --------------------------------------------------------------------------
class EndlessLoop(BaseException):
    """Raised by the driver (not by jkrdem) past JUMP_LIMIT jumps; a BaseException so that
    the CLI's error handling lets it through to the driver."""


def _prepare(folder: Path, name: str, data: bytes) -> None:
    folder.mkdir()
    (folder / name).write_bytes(data)
    shutil.copy(VALID / "materials.inc", folder)
    if b"meshes/" in data:
        shutil.copytree(VALID / "meshes", folder / "meshes")


def _drive(case_file: str) -> None:
    """Driver process: the short bases (k < 0), then every case through ``jkrdem.cli.main``,
    one JSON line each; a "START k" line before each names a case that kills the process."""
    from jkrdem.cli import main
    from jkrdem.script import runner as script_runner
    jumps = [0]
    original_jump = script_runner.ScriptRunner.jump

    def counted_jump(self, *args, **kw):
        jumps[0] += 1
        if jumps[0] > JUMP_LIMIT:
            raise EndlessLoop()
        return original_jump(self, *args, **kw)

    script_runner.ScriptRunner.jump = counted_jump
    job = json.loads(Path(case_file).read_text())
    work = Path(job["work"])
    for case in job["cases"]:
        print(f"START {case['k']}", flush=True)
        folder = work / (f"case{case['k']}" if case["k"] >= 0 else f"warm{os.getpid()}{case['k']}")
        _prepare(folder, case["base"], case["script"].encode("latin-1"))
        os.chdir(folder)
        err, out = io.StringIO(), io.StringIO()
        jumps[0] = 0
        faulthandler.dump_traceback_later(CASE_TIMEOUT, exit=True)
        start = time.perf_counter()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            try:
                status = main([case["mode"], case["base"],
                               *(CLI if case["mode"] == "run" else ["--threads", "1"])])
            except EndlessLoop:
                status = "loop"
        faulthandler.cancel_dump_traceback_later()
        os.chdir(work)
        print(json.dumps({"k": case["k"], "mode": case["mode"], "status": status,
                          "stdout": out.getvalue()[-20000:], "stderr": err.getvalue(),
                          "s": time.perf_counter() - start}), flush=True)
        shutil.rmtree(folder, ignore_errors=True)


def _start(cases: list[dict], work: Path, tag: str) -> subprocess.Popen:
    case_file = work / f"batch-{tag}.json"
    case_file.write_text(json.dumps({"work": str(work), "cases": cases}))
    env = dict(os.environ, PYTHONUNBUFFERED="1", PYTHONFAULTHANDLER="1")
    return subprocess.Popen([sys.executable, __file__, str(case_file)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, cwd=work)


def run_cases(cases: list[dict], work: Path) -> tuple[dict, dict]:
    """{k: result} of the cases that finished, {k: why} of those that killed or hung their
    driver process; the cases after such a one go on in a new process."""
    from fuzz_driver import wait_batch     # the parent only: drivers run this file alone
    warm = [{"k": -1 - i, "base": name, "script": text, "kinds": [], "what": "unmutated",
             "mode": "run"}
            for i, (name, text) in enumerate(bases().items())]
    results, dead = {}, {}
    pending = [warm + cases[i::BATCHES] for i in range(BATCHES)]
    restarts = 0
    while any(pending):
        running = [(i, todo, _start(todo, work, f"{i}-{restarts}"))
                   for i, todo in enumerate(pending) if todo]
        pending = [[] for _ in range(BATCHES)]
        for i, todo, proc in running:
            started, why = wait_batch(proc, len(todo), CASE_TIMEOUT, results, 2000)
            if started is not None:
                dead[started] = why
                pending[i] = [c for c in todo if c["k"] > started
                              or (started < 0 and c["k"] < started)]
        restarts += 1
        if len(dead) > 40:
            break
    return results, dead


LOCATED = re.compile(r"^[^\s:]+:\d+: \S")
SUMMARY = re.compile(r"^(no problems found|\d+ problems? found( \(\d+ more .*\))?)$")
# numpy's warnings (with the source line Python shows under each): values such as 1e300 are
# accepted where no limit exists and overflow in reports; counted and shown, not failures
WARNING = re.compile(r"^\S.*:\d+: \w*Warning: .*\n(  .*\n)?", re.M)


def judge(result: dict | None, dead: str | None) -> str | None:
    """None when the case ended as it must, else what went wrong."""
    if dead is not None:
        return dead
    if result is None:
        return "not run (too many crashes before it)"
    status, stderr = result["status"], WARNING.sub("", result["stderr"])
    for bad in ("Traceback", "internal error", "Exception ignored"):
        if bad in stderr or bad in result["stdout"]:
            return f"status {status}, {bad!r}: {stderr[-2000:]}{result['stdout'][-1000:]}"
    if status == "loop":
        return None if not stderr.strip() else f"endless loop with stderr: {stderr[-1500:]}"
    if result["mode"] == "check":
        lines = result["stdout"].splitlines()
        if status not in (0, 2) or stderr.strip() or not lines or not SUMMARY.match(lines[-1]) \
                or not all(LOCATED.match(line) for line in lines[:-1]):
            return f"check: status {status}, stdout: {result['stdout'][-1500:]}, stderr: {stderr}"
        return None
    if status == 0:
        return None if not stderr.strip() else f"success but stderr: {stderr[-1500:]}"
    lines = stderr.splitlines()
    if status != 2 or len(lines) != 1 or not LOCATED.match(lines[0]):
        return f"status {status}, expected one 'file:line: ' error line; stderr: {stderr[-1500:]}"
    return None


def _known(text: str) -> tuple[str, str, str] | None:
    return next((kf for kf in KNOWN_FAILURES if re.search(kf[0], text, re.S)), None)


def _show(case: dict, texts: dict) -> str:
    diff = difflib.unified_diff(texts[case["base"]].splitlines(), case["script"].splitlines(),
                                "base", "case", n=0, lineterm="")
    return "\n    ".join(list(diff)[2:40])


def _outcome(result: dict) -> str:
    if result["status"] == 0:
        return "ok"
    if result["status"] == "loop":
        return "endless loop"
    if result["mode"] == "check":
        return "check: problems found"
    return re.sub(r"^[^:]+:\d+: ", "", WARNING.sub("", result["stderr"]).strip())[:50]


def test_script_fuzz(tmp_path):
    started = time.perf_counter()
    cases = make_cases(SEED, NCASES)
    results, dead = run_cases(cases, tmp_path)
    texts = bases()
    broken = [f"{name}: {dead.get(-1 - i) or results.get(-1 - i, {}).get('stderr')}"
              for i, name in enumerate(texts)
              if -1 - i in dead or results.get(-1 - i, {}).get("status") not in (0, None)]
    assert not broken, "the shortened corpus must run:\n" + "\n".join(broken)
    failures, known, summary, kinds, warned = [], {}, {}, {}, {}
    for case in cases:
        result = results.get(case["k"])
        why = judge(result, dead.get(case["k"]))
        if result is not None:
            key = _outcome(result)
            summary[key] = summary.get(key, 0) + 1
            for source in re.findall(r"^(\S+?):\d+: \w*Warning", result["stderr"], re.M):
                warned[source] = warned.get(source, 0) + 1
        for kind in set(case["kinds"]):
            n, ok, bad = kinds.get(kind, (0, 0, 0))
            kinds[kind] = (n + 1, ok + (result is not None and result["status"] == 0),
                           bad + (why is not None))
        if why is None:
            continue
        label = (f"seed {SEED} case {case['k']} [{case['mode']} {case['base']}: "
                 f"{'+'.join(case['kinds'])}: {case['what']}]")
        kf = _known(why)
        if kf is not None:
            known.setdefault(kf, []).append(label)
            continue
        shown = (f"\n  script:\n{case['script']}" if len(failures) < 3
                 else f"\n  diff against the short base:\n    {_show(case, texts)}")
        failures.append(f"{label}: {why}{shown}")
    slow = sorted((round(r["s"], 1), k) for k, r in results.items() if k >= 0)[-3:]
    print(f"\nscript fuzz: seed {SEED}, {len(cases)} cases, {len(results)} finished, "
          f"{len(dead)} killed their process, {len(failures)} failures, "
          f"{sum(map(len, known.values()))} known failures, "
          f"{time.perf_counter() - started:.0f} s; slowest (s, case) {slow}")
    for kind, (n, ok, bad) in sorted(kinds.items()):
        print(f"  {kind:12s} {n:5d} cases, {ok:5d} ran to success, {bad:3d} failed")
    for key, count in sorted(summary.items(), key=lambda kv: -kv[1])[:20]:
        print(f"  {count:5d}  {key}")
    print("numpy warnings besides the result (cases, source):", warned or "none")
    for (_, what, where), labels in known.items():
        print(f"KNOWN FAILURE ({where}): {what}: {len(labels)} cases, e.g. {labels[:2]}")
    assert not failures, f"{len(failures)} of {len(cases)} cases failed:\n" + "\n".join(
        failures[:40])
    # the mutations must get past the first lines often, or the fuzzing proves little
    assert summary.get("ok", 0) >= len(cases) // 10, summary


if __name__ == "__main__":
    _drive(sys.argv[1])
