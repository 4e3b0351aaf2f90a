"""What one contact (or bond) hands back to the kernels, by name instead of by position:
``acting`` (did it act at all), the force on i (``fx, fy, fz``; j gets the opposite) and the
torques on i and on j. A namedtuple is a plain tuple to numba, so naming costs nothing."""
from collections import namedtuple

from numba import njit

Contact = namedtuple("Contact", ("acting", "fx", "fy", "fz", "tix", "tiy", "tiz",
                                 "tjx", "tjy", "tjz"))


@njit(cache=True, inline="always")
def no_contact():
    return Contact(False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True, inline="always")
def with_bond(res, b):
    """A contact and its pair's intact bond acting together."""
    return Contact(True, res.fx + b.fx, res.fy + b.fy, res.fz + b.fz, res.tix + b.tix,
                   res.tiy + b.tiy, res.tiz + b.tiz, res.tjx + b.tjx, res.tjy + b.tjy,
                   res.tjz + b.tjz)
