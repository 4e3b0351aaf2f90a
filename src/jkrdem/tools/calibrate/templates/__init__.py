"""The calibration templates of ``jkrdem calibrate --template NAME``: a script (NAME.in, package
data next to this file) and its description: the parameter it fits with its bounds, the
responses with their expressions, the tolerance a fit must reach, the seed variable whose
values give the seed-to-seed scatter."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ....core.errors import unknown

HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class Template:
    name: str
    params: dict[str, tuple[float, float]]        # name -> (lo, hi)
    responses: dict[str, str]                     # name -> expression (as --result)
    tolerances: dict[str, str]                    # response -> "0.5" absolute or "0.1%"
    seed_var: str | None = None
    seeds: tuple[str, ...] = ()
    summary: str = ""
    variables: dict[str, str] = field(default_factory=dict)   # fixed -var of every run
    units: dict[str, str] = field(default_factory=dict)       # parameter/response -> unit

    @property
    def script(self) -> Path:
        return HERE / f"{self.name}.in"


_RESPONSE = "py:jkrdem.tools.calibrate.templates.responses:"
# primes: the insertion commands take LIGGGHTS seeds (primes > 10000)
_SEEDS = ("32452843", "15485863", "49979687", "86028121", "104395301")

TEMPLATES = {t.name: t for t in (
    Template("pulloff", {"gamma": (0.005, 0.5)}, {"F": "v_F"}, {"F": "0.1%"},
             units={"gamma": "J/m^2", "F": "N"},
             summary="two equal JKR spheres pulled apart: F, the pull-off force (N), against "
                     "gamma, the surface energy (J/m^2); F_c = 3 pi gamma R*, R* = 0.5 mm"),
    Template("heap", {"mur": (0.02, 0.6)}, {"angle": _RESPONSE + "heap_angle"},
             {"angle": "0.5"}, seed_var="seed", seeds=_SEEDS,
             units={"mur": "-", "angle": "degrees"},
             summary="a quasi-2D heap of ~1200 JKR spheres (r = 0.9-1.1 mm) collapsing from a "
                     "column: angle, the static angle of repose (degrees), against mur, the "
                     "rolling friction coefficient"),
    Template("drum", {"mur": (0.01, 0.5)}, {"angle": _RESPONSE + "drum_angle"},
             {"angle": "1"}, seed_var="seed", seeds=_SEEDS,
             units={"mur": "-", "angle": "degrees"},
             summary="a rotating drum (r = 50 mm, a 20 mm slice periodic along its axis) a "
                     "quarter full of JKR spheres: angle, the dynamic angle of repose (degrees) "
                     "of the rolling bed, against mur, the rolling friction coefficient",
             variables={"mesh": str(HERE / "drum.stl")}),
)}


def get(name: str) -> Template:
    if name not in TEMPLATES:
        raise unknown("calibration template", name, TEMPLATES)
    return TEMPLATES[name]
