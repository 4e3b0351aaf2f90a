"""Carry contact history across a neighbour-list rebuild.

A row is carried while its contact is active or while it holds an intact bond (``cohesion
bond``: a bonded pair may be apart). Vector columns flip sign when the new list stores the pair
the other way round.

Two ways, the same result: when no particle row moved since the last build (no sort, no
insertion — most builds), the old row of a new entry (i, j) is found among the few old entries
of row i, or of row j the other way round (``restore_in_place``, parallel, no sorting). After
a reorder, rows are keyed by the pair's particle ids (lower id in the high word): ``collect``
sorts the old rows by key and ``restore`` finds each new entry's by binary search.
"""
import numpy as np
from numba import njit, prange

from ..contact.history import ACTIVE, BOND


@njit(cache=True, inline="always")
def _kept(hist, k, bonds):
    return hist[k, ACTIVE] != 0.0 or (bonds and hist[k, BOND] != 0.0)


@njit(cache=True, inline="always")
def _key(a, b):
    if a < b:
        return (a << 32) | b
    return (b << 32) | a


@njit(cache=True)
def collect(nl_start, nl_j, ids, hist):
    """Sorted keys, rows and orientation (owner has the lower id) of the active contacts and
    intact bonds."""
    n = nl_start.shape[0] - 1
    bonds = hist.shape[1] > BOND
    count = 0
    for k in range(nl_start[n]):
        if _kept(hist, k, bonds):
            count += 1
    keys = np.empty(count, dtype=np.int64)
    rows = np.empty((count, hist.shape[1]), dtype=hist.dtype)
    low_first = np.empty(count, dtype=np.bool_)
    m = 0
    for i in range(n):
        for k in range(nl_start[i], nl_start[i + 1]):
            if _kept(hist, k, bonds):
                j = nl_j[k]
                keys[m] = _key(ids[i], ids[j])
                rows[m] = hist[k]
                low_first[m] = ids[i] < ids[j]
                m += 1
    order = np.argsort(keys)
    return keys[order], rows[order], low_first[order]


@njit(cache=True, parallel=True)
def restore(nl_start, nl_j, ids, keys, rows, low_first, flip, hist):
    """Fill the new list's history from the collected rows (unmatched entries stay zero).
    Returns how many rows found a home, so a caller can check nothing was lost."""
    n = nl_start.shape[0] - 1
    found = np.zeros(n, dtype=np.int64)
    if keys.shape[0] == 0:
        return 0
    for i in prange(n):
        for k in range(nl_start[i], nl_start[i + 1]):
            j = nl_j[k]
            key = _key(ids[i], ids[j])
            p = np.searchsorted(keys, key)
            if p < keys.shape[0] and keys[p] == key:
                same = (ids[i] < ids[j]) == low_first[p]
                for col in range(hist.shape[1]):
                    val = rows[p, col]
                    hist[k, col] = val if (same or not flip[col]) else -val
                found[i] += 1
    return found.sum()


@njit(cache=True)
def kept_count(nl_start, hist):
    """How many rows of a list must find a home in the next one."""
    bonds = hist.shape[1] > BOND
    count = 0
    for k in range(nl_start[nl_start.shape[0] - 1]):
        if _kept(hist, k, bonds):
            count += 1
    return count


@njit(cache=True, parallel=True)
def restore_in_place(old_start, old_j, old_hist, nl_start, nl_j, flip, hist):
    """Fill the new list's history from the old list of the same particle rows: entry (i, j)
    takes the old row stored as (i, j), or the one stored as (j, i) with its vector columns
    flipped. Returns how many old rows found a home."""
    n = nl_start.shape[0] - 1
    bonds = old_hist.shape[1] > BOND
    found = np.zeros(n, dtype=np.int64)
    for i in prange(n):
        for k in range(nl_start[i], nl_start[i + 1]):
            j = nl_j[k]
            src = -1
            same = True
            for m in range(old_start[i], old_start[i + 1]):
                if old_j[m] == j:
                    src = m
                    break
            if src < 0:
                same = False
                for m in range(old_start[j], old_start[j + 1]):
                    if old_j[m] == i:
                        src = m
                        break
            if src < 0 or not _kept(old_hist, src, bonds):
                continue
            for col in range(min(hist.shape[1], old_hist.shape[1])):
                val = old_hist[src, col]
                hist[k, col] = val if (same or not flip[col]) else -val
            found[i] += 1
    return found.sum()
