"""Contact statistics over the neighbour list (coordination, contacts held in the JKR neck)."""
import numpy as np
from numba import njit

from .history import ACTIVE


@njit(cache=True, inline="always")
def _distance_sq(x, i, j, shift):
    d2 = 0.0
    for d in range(3):
        dd = x[i, d] - x[j, d] + shift[d]
        d2 += dd * dd
    return d2


@njit(cache=True)
def contact_counts(x, radius, nl_start, nl_j, nl_image, shifts, hist):
    """Per-particle number of active contacts, and how many of all contacts are in the neck
    (active with negative overlap)."""
    n = x.shape[0]
    per = np.zeros(n, dtype=np.int64)
    neck = 0
    for i in range(n):
        for k in range(nl_start[i], nl_start[i + 1]):
            if hist[k, ACTIVE] == 0.0:
                continue
            j = nl_j[k]
            d2 = _distance_sq(x, i, j, shifts[nl_image[k]])
            per[i] += 1
            per[j] += 1
            if np.sqrt(d2) > radius[i] + radius[j]:
                neck += 1
    return per, neck


@njit(cache=True)
def owned_contact_counts(x, radius, nl_start, nl_j, nl_image, shifts, hist, nlocal):
    """``contact_counts`` over an MPI rank's list (owned rows first, then ghosts): twice its
    active contacts and twice its neck contacts (each pair is in one rank's list only,
    ``neighbor/owned.py``; twice, for the ends, as the ranks' sum is halved)."""
    contacts = 0
    neck2 = 0
    for i in range(nl_start.shape[0] - 1):
        for k in range(nl_start[i], nl_start[i + 1]):
            if hist[k, ACTIVE] == 0.0:
                continue
            j = nl_j[k]
            share = 2
            contacts += share
            d2 = _distance_sq(x, i, j, shifts[nl_image[k]])
            if np.sqrt(d2) > radius[i] + radius[j]:
                neck2 += share
    return contacts, neck2


# an overlap this deep is no settled contact (a JKR or Hertz bed rests at well under 1 % of
# the radius): the run starts with a burst of elastic energy
DEEP_OVERLAP = 0.1


@njit(cache=True)
def start_overlaps(x, radius, nl_start, nl_j, nl_image, shifts):
    """(pairs overlapping by more than ``DEEP_OVERLAP`` of the smaller radius, the largest
    overlap as a fraction of the smaller radius, pairs with both centres at one point) over the
    list: called once at a run's set-up."""
    deep = 0
    same = 0
    largest = 0.0
    for i in range(x.shape[0]):
        for k in range(nl_start[i], nl_start[i + 1]):
            j = nl_j[k]
            d2 = _distance_sq(x, i, j, shifts[nl_image[k]])
            r = np.sqrt(d2)
            frac = (radius[i] + radius[j] - r) / min(radius[i], radius[j])
            deep += frac > DEEP_OVERLAP
            largest = max(largest, frac)
            same += r == 0.0
    return deep, largest, same
