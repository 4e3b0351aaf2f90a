"""The answers that several normal models give word for word, compiled once: a model imports
the ones it shares by name (the composer imports them from the model's module, so they are
the model's own names there). A contact without a neck ends at touch; a Hertz-like one has
the contact radius sqrt(R*δ)."""
import math

from numba import njit


@njit(cache=True, inline="always")
def pulloff_distance(R, c):
    return 0.0


@njit(cache=True, inline="always")
def touching(delta, R, c, was_touching):
    return delta > 0.0


@njit(cache=True, inline="always")
def contact_radius(delta, R, c, a_prev):
    return math.sqrt(R * delta)
