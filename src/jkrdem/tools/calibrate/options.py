"""The ``jkrdem calibrate`` command line, checked up front into a :class:`CalibrateOptions`."""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from ...core.errors import InputError, unknown
from ..sweep.options import is_option, positive_int
from . import templates

USAGE = """\
usage: jkrdem calibrate (IN_FILE | --template NAME) --target NAME=VALUE [--target ...]
                        [--param NAME LO HI [--param ...]] [--response NAME=EXPR ...]
                        [--tol [NAME=]X[%]] [--max-runs N] [--seeds K]
                        [--seed-var NAME V1 [V2 ...]] [-var NAME VALUE ...] [--workers N]
                        [--scheduler ADDRESS] [--out DIR] [--threads T] [--retries K]
                        [--fresh] [--quiet]
       jkrdem calibrate --list-templates"""

OPTIONS = ("--template", "--target", "--param", "--response", "--tol", "--max-runs", "--seeds",
           "--seed-var", "-var", "--workers", "--scheduler", "--out", "--threads", "--retries",
           "--fresh", "--quiet", "--debug", "--help", "--list-templates")
_COLUMN = re.compile(r"[^A-Za-z0-9_]+")
DEFAULT_TOL = "0.5%"


@dataclass(frozen=True)
class Param:
    name: str
    lo: float
    hi: float


@dataclass(frozen=True)
class Target:
    name: str          # the response's column name
    expr: str          # what is evaluated after each run (as sweep --result)
    value: float
    tol: float         # absolute


@dataclass
class CalibrateOptions:
    script: Path
    params: list[Param]
    targets: list[Target]
    template: str | None = None
    variables: dict[str, str] = field(default_factory=dict)
    seed_var: str | None = None
    seeds: list[str] = field(default_factory=list)
    n_seeds: int = 3
    max_runs: int = 12
    workers: int = 2
    scheduler: str | None = None
    out: Path = Path("calibrate")
    threads: int = 1
    retries: int = 1
    fresh: bool = False
    quiet: bool = False
    units: dict[str, str] = field(default_factory=dict)


def _number(option: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise InputError(f"{option} needs a number, got '{text}'", token=text)
    return value


def _tolerance(text: str, target: float) -> float:
    relative = text.endswith("%")
    value = _number("--tol", text[:-1] if relative else text)
    if value <= 0:
        raise InputError(f"--tol must be > 0, got '{text}'", token=text)
    return abs(target) * value / 100 if relative else value


def _pair(option: str, text: str) -> tuple[str, str]:
    name, sep, value = text.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise InputError(f"{option} takes NAME=VALUE, got '{text}'", token=text)
    return name.strip(), value.strip()


def parse(argv: list[str]) -> CalibrateOptions | None:
    """The options, or None after --help / --list-templates (printed here)."""
    kw: dict = {}
    script = template = None
    params: list[Param] = []
    raw_targets: list[tuple[str, str]] = []
    responses: dict[str, str] = {}
    tols: dict[str | None, str] = {}
    variables: dict[str, str] = {}
    seed_var, seeds = None, []
    i = 0
    while i < len(argv):
        a = argv[i]

        def values(n: int) -> list[str]:
            if i + n >= len(argv):
                raise InputError(f"{a} needs {n} value{'s' * (n > 1)}", token=a)
            return argv[i + 1:i + 1 + n]
        step = 2
        if a == "--template":
            template = values(1)[0]
        elif a == "--target":
            raw_targets.append(_pair(a, values(1)[0]))
        elif a == "--param":
            name, lo, hi = values(3)
            lo, hi = _number(a, lo), _number(a, hi)
            if not lo < hi:
                raise InputError(f"--param {name}: needs LO < HI, got {lo:g} {hi:g}", token=name)
            params.append(Param(name, lo, hi))
            step = 4
        elif a == "--response":
            name, expr = _pair(a, values(1)[0])
            responses[name] = expr
        elif a == "--tol":
            text = values(1)[0]
            name, sep, value = text.rpartition("=")
            tols[name if sep else None] = value
        elif a in ("-var", "-v", "--var"):
            name, value = values(2)
            variables[name] = value
            step = 3
        elif a == "--seed-var":
            seed_var = values(1)[0]
            j = i + 2
            while j < len(argv) and not is_option(argv[j]):
                seeds.append(argv[j])
                j += 1
            step = j - i
        elif a in ("--max-runs", "--seeds", "--workers", "--threads", "--retries"):
            key = {"--seeds": "n_seeds"}.get(a, a[2:].replace("-", "_"))
            kw[key] = positive_int(a, values(1)[0], minimum=0 if a in ("--seeds", "--retries")
                                   else 1)
        elif a in ("--scheduler", "--out"):
            kw[a[2:]] = values(1)[0] if a == "--scheduler" else Path(values(1)[0])
        elif a in ("--fresh", "--quiet", "-q", "--debug"):
            if a != "--debug":
                kw["quiet" if a == "-q" else a[2:]] = True
            step = 1
        elif a in ("--help", "-h"):
            print(USAGE + "\n\nSee docs/calibrate.md.")
            return None
        elif a == "--list-templates":
            for t in templates.TEMPLATES.values():
                print(f"{t.name:8} {t.summary}")
            return None
        elif is_option(a):
            raise unknown("calibrate option", a, OPTIONS)
        elif script is not None:
            raise InputError(f"more than one input script given: '{script}' and '{a}'", token=a)
        else:
            script, step = a, 1
        i += step
    return _build(script, template, params, raw_targets, responses, tols, variables,
                  seed_var, seeds, kw)


def _build(script, template, params, raw_targets, responses, tols, variables, seed_var, seeds,
           kw) -> CalibrateOptions:
    if (script is None) == (template is None):
        raise InputError("give either an input script or --template NAME "
                         f"(templates: {', '.join(templates.TEMPLATES)})\n{USAGE}")
    if template is not None:
        t = templates.get(template)
        script = t.script
        params = params or [Param(n, lo, hi) for n, (lo, hi) in t.params.items()]
        responses = {**t.responses, **responses}
        tols = {**{k: v for k, v in t.tolerances.items()}, **tols}
        if seed_var is None and t.seed_var:
            seed_var, seeds = t.seed_var, list(t.seeds)
        variables = {**t.variables, **variables}
        kw["units"] = dict(t.units)
        kw.setdefault("out", Path(f"calibrate-{template}"))
    elif not os.path.isfile(script):
        raise InputError(f"cannot open input script '{script}'", token=script)
    if not params:
        raise InputError("nothing to fit: give --param NAME LO HI")
    if not raw_targets:
        raise InputError("no target: give --target NAME=VALUE (a response's name or an "
                         "equal-style expression, and the measured value)")
    if len(params) not in (1, 2) or len(raw_targets) != len(params):
        raise InputError(f"calibrate fits one or two parameters to as many targets; got "
                         f"{len(params)} --param and {len(raw_targets)} --target",
                         token=raw_targets[-1][0])
    targets = []
    for name, text in raw_targets:
        value = _number("--target", text)
        expr = responses.get(name, name)
        if template is not None and name not in responses:
            raise unknown(f"response of template '{template}'", name, responses)
        column = name if name in responses else (_COLUMN.sub("_", name).strip("_") or "r")
        tol = _tolerance(tols.get(name, tols.get(None, DEFAULT_TOL)), value)
        targets.append(Target(column, expr, value, tol))
    if seed_var is not None and not seeds:
        raise InputError(f"--seed-var {seed_var} needs its values: --seed-var {seed_var} V1 V2 "
                         "...", token=seed_var)
    clash = {p.name for p in params} & ({seed_var} | set(variables))
    if clash:
        raise InputError(f"'{sorted(clash)[0]}' is both a --param and a fixed variable",
                         token=sorted(clash)[0])
    return CalibrateOptions(Path(script).resolve(), params, targets, template, variables,
                            seed_var, seeds, **kw)
