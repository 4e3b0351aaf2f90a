"""The study tools on top of the engine: ``jkrdem validate`` (the physics validation report),
``jkrdem sweep`` (runs of a script over a grid of variable values) and ``jkrdem calibrate``
(fitting parameters to measured targets). Each is a module with ``main(argv) -> int``, imported
only when its command is given, so ``jkrdem run`` pays nothing for them."""
from __future__ import annotations

import importlib

TOOLS = {"validate": "validate", "sweep": "sweep", "calibrate": "calibrate"}


def main(name: str, argv: list[str]) -> int:
    module = importlib.import_module(f"{__name__}.{TOOLS[name]}")
    return module.main(argv)
