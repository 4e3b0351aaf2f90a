"""A parameter study through the Python API: the pull-off of two JKR spheres for several
surface energies, from the same input script (in.pulloff) the CLI runs.

    python examples/pulloff/study.py

For each surface energy gamma, ``variable gamma index ...`` is given before the script is read
(an index variable is defined once, so the script's own default does not replace it: what
``jkrdem run -var gamma ...`` does); ``steps 0`` makes the script set everything up without
running, and the pull is then run in chunks from Python, reading the force each time. The
largest tension is compared with the JKR pull-off force F_c = 1.5 pi w R* (w = 2 gamma,
R* = R/2 for two equal spheres)."""
import math
from pathlib import Path

import jkrdem

SCRIPT = Path(__file__).with_name("in.pulloff")
R = 0.001                      # sphere radius in in.pulloff (d = 2 mm)

print(f"{'gamma J/m^2':>12} {'max tension N':>14} {'1.5 pi w R* N':>14} {'ratio':>7}")
for gamma in (0.02, 0.05, 0.1):
    sim = jkrdem.Simulation(quiet=True)
    sim.command(f"variable gamma index {gamma}")
    sim.command("variable steps index 0")
    sim.file(SCRIPT)
    tension = 0.0
    for _ in range(270):
        sim.command("run 100")
        tension = max(tension, -sim.extract_compute("fp"))
    theory = 1.5 * math.pi * (2 * gamma) * (R / 2)
    print(f"{gamma:12.3g} {tension:14.5g} {theory:14.5g} {tension / theory:7.4f}")
