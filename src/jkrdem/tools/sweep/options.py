"""The ``jkrdem sweep`` command line, checked up front into a :class:`SweepOptions`."""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from ...core.errors import InputError, unknown

USAGE = """\
usage: jkrdem sweep IN_FILE -var NAME V1 [V2 ...] [-var ...] [--workers N] [--scheduler ADDRESS]
                    [--out DIR] [--result NAME=EXPR ...] [--retries K] [--threads T] [--fresh]
                    [--quiet] [--debug]"""

OPTIONS = ("-var", "--workers", "--scheduler", "--out", "--result", "--retries", "--threads",
           "--fresh", "--quiet", "--debug", "--help")
_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


@dataclass(frozen=True)
class ResultSpec:
    """One named result: an equal-style expression (``c_fp``, ``v_angle``, ``2*v_x``) evaluated
    after the run, or ``py:module:function`` called with the finished :class:`Simulation`."""
    name: str
    expr: str

    @staticmethod
    def parse(text: str) -> "ResultSpec":
        name, sep, expr = text.partition("=")
        name, expr = name.strip(), expr.strip()
        if not sep or not expr:
            raise InputError(f"--result takes NAME=EXPR (e.g. F=c_fp), got '{text}'", token=text)
        if not _NAME.match(name):
            raise InputError(f"--result: '{name}' is no valid column name (letters, digits, _)",
                             token=name)
        return ResultSpec(name, expr)


@dataclass
class SweepOptions:
    script: Path
    grid: dict[str, list[str]]
    workers: int = field(default_factory=lambda: max(1, min(4, os.cpu_count() or 1)))
    scheduler: str | None = None
    out: Path | None = None
    results: list[ResultSpec] = field(default_factory=list)
    retries: int = 1
    threads: int = 1
    fresh: bool = False
    quiet: bool = False
    help: bool = False

    def __post_init__(self):
        if self.out is None:
            self.out = Path(f"sweep-{self.script.stem.removeprefix('in.') or 'out'}")


def is_option(word: str) -> bool:
    return word.startswith("-") and len(word) > 1 and not _NUMBER.match(word)


def positive_int(option: str, text: str, minimum: int = 1) -> int:
    try:
        value = int(text)
    except ValueError:
        value = minimum - 1
    if value < minimum:
        raise InputError(f"{option} needs an integer >= {minimum}, got '{text}'", token=text)
    return value


def take_vars(argv: list[str], i: int, grid: dict[str, list[str]]) -> int:
    """``-var NAME V1 [V2 ...]`` at ``argv[i]`` into ``grid``; returns the next index."""
    if i + 2 >= len(argv) or is_option(argv[i + 2]):
        raise InputError(f"{argv[i]} needs a name and at least one value: -var NAME V1 [V2 ...]",
                         token=argv[i])
    name, j = argv[i + 1], i + 2
    if not _NAME.match(name):
        raise InputError(f"-var: '{name}' is no valid variable name", token=name)
    if name in grid:
        raise InputError(f"-var {name} is given twice; list all its values after one -var",
                         token=name)
    values = []
    while j < len(argv) and not is_option(argv[j]):
        values.append(argv[j])
        j += 1
    if len(set(values)) != len(values):
        raise InputError(f"-var {name} lists a value twice: {' '.join(values)}", token=name)
    grid[name] = values
    return j


def parse(argv: list[str]) -> SweepOptions:
    grid: dict[str, list[str]] = {}
    script: str | None = None
    kw: dict = {"results": []}
    i = 0
    while i < len(argv):
        a = argv[i]
        key, eq, inline = a.partition("=") if a.startswith("--") else (a, "", "")

        def value() -> str:
            if eq:
                return inline
            if i + 1 >= len(argv):
                raise InputError(f"{a} needs a value", token=a)
            return argv[i + 1]
        step = 1 if eq else 2
        if a in ("-var", "-v", "--var"):
            i = take_vars(argv, i, grid)
            continue
        if key == "--workers":
            kw["workers"] = positive_int(key, value())
        elif key == "--scheduler":
            kw["scheduler"] = value()
        elif key == "--out":
            kw["out"] = Path(value())
        elif key == "--result":
            kw["results"].append(ResultSpec.parse(value()))
        elif key == "--retries":
            kw["retries"] = positive_int(key, value(), minimum=0)
        elif key == "--threads":
            kw["threads"] = positive_int(key, value())
        elif a in ("--fresh", "--quiet", "-q", "--debug", "--help", "-h"):
            flag = {"-q": "quiet", "-h": "help"}.get(a, a[2:])
            if flag != "debug":
                kw[flag] = True
            step = 1
        elif is_option(a):
            raise unknown("sweep option", a, OPTIONS)
        elif script is not None:
            raise InputError(f"more than one input script given: '{script}' and '{a}'", token=a)
        else:
            script, step = a, 1
        i += step
    if kw.get("help"):
        return SweepOptions(Path(script or "in.script"), grid, **kw)
    if script is None:
        raise InputError(f"no input script given\n{USAGE}")
    if not os.path.isfile(script):
        raise InputError(f"cannot open input script '{script}'", token=script)
    if not grid:
        raise InputError("nothing to sweep: give at least one -var NAME V1 [V2 ...]")
    names = [r.name for r in kw["results"]]
    for name in names:
        if names.count(name) > 1 or name in grid:
            raise InputError(f"--result {name} is given twice or is also a -var name",
                             token=name)
    return SweepOptions(Path(script).resolve(), grid, **kw)
