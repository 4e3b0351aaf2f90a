"""Responses of the templates that need the particles themselves (``--result
angle=py:jkrdem.tools.calibrate.templates.responses:heap_angle``): each takes the finished
:class:`jkrdem.Simulation` and returns a number."""
from __future__ import annotations

import math

import numpy as np

LOW, HIGH = 0.2, 0.8     # the part of a flank that is fitted, as fractions of the height


def surface_profile(x: np.ndarray, top: np.ndarray, width: float) -> np.ndarray:
    """(centre, highest top) of columns ``width`` wide along x (rows with particles only)."""
    k = np.floor(x / width).astype(int)
    cols = np.unique(k)
    return np.array([((c + 0.5) * width, top[k == c].max()) for c in cols])


def flank_angles(prof: np.ndarray, centre: float, height: float) -> list[float]:
    """The two flanks' angles (degrees): from the top outward, a line fitted where the profile
    lies between LOW and HIGH of ``height`` (the rounded top and the foot are left out)."""
    angles = []
    for side in (-1, 1):
        s = prof[(prof[:, 0] - centre) * side > 0]
        s = s[np.argsort(side * s[:, 0])]
        inner = np.flatnonzero(s[:, 1] > HIGH * height)
        s = s[inner[-1] + 1 if len(inner) else 0:]
        f = s[(s[:, 1] >= LOW * height) & (s[:, 1] <= HIGH * height)]
        if len(f) < 3:
            angles.append(math.nan)
            continue
        slope = np.polyfit(f[:, 0], f[:, 1], 1)[0]
        angles.append(math.degrees(math.atan(abs(slope))))
    return angles


def heap_angle(sim) -> float:
    """Static angle of repose of the quasi-2D heap of heap.in: columns one mean diameter wide
    over the periodic depth; the heap's height is the highest column (the tip of the heap, at
    its centre of mass in x); the mean of the two flanks' angles."""
    x, r = sim.extract("x"), sim.extract("radius")
    d = 2.0 * float(r.mean())
    centre = float(np.median(x[:, 0]))
    prof = surface_profile(x[:, 0] - centre, x[:, 2] + r, d)
    near = prof[np.abs(prof[:, 0]) < 3 * d]
    height = float(near[:, 1].max()) if len(near) else float(prof[:, 1].max())
    return float(np.nanmean(flank_angles(prof, 0.0, height)))


def free_surface_angle(x: np.ndarray, z: np.ndarray, r: np.ndarray, radius: float,
                       margin: float) -> float:
    """The bed's free surface in a drum of ``radius`` (axis y through the origin): the highest
    particle tops in columns two diameters wide, a line fitted to those at least ``margin``
    inside the wall; the angle of its slope (degrees, positive when it rises towards -x)."""
    d = 2.0 * float(r.mean())
    prof = surface_profile(x, z + r, 2 * d)
    inside = np.sqrt(prof[:, 0] ** 2 + prof[:, 1] ** 2) < radius - margin
    inside &= np.abs(prof[:, 0]) < radius - margin
    prof = prof[inside]
    if len(prof) < 3:
        return math.nan
    return math.degrees(math.atan(-np.polyfit(prof[:, 0], prof[:, 1], 1)[0]))


def drum_angle(sim) -> float:
    """Dynamic angle of repose of drum.in: the drum goes on turning for ``samples`` x
    ``every`` steps (the script's variables), the free surface is fitted after each, the mean
    angle is the response (one snapshot of a rolling bed is noisy)."""
    samples = int(sim.extract_variable("samples"))
    every = int(sim.extract_variable("every"))
    angles = []
    for _ in range(samples):
        sim.command(f"run {every}")
        x, r = sim.extract("x"), sim.extract("radius")
        angles.append(free_surface_angle(x[:, 0], x[:, 2], r, 0.05, 0.01))
    return float(np.nanmean(angles))
