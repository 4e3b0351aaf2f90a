"""Carry contact history across a neighbour-list rebuild.

A row is carried while its contact is active or while it holds an intact bond (``cohesion
bond``: a bonded pair may be apart). Vector columns flip sign when the new list stores the pair
the other way round.

Two ways, the same result: when no particle row moved since the last build (no sort, no
insertion — most builds), the old row of a new entry (i, j) is found among the few old entries
of row i, or of row j the other way round (``restore_in_place``, parallel, no sorting). After
a reorder, rows are keyed by the pair's particle ids (lower id in the high word): ``collect``
sorts the old rows by key and ``restore`` finds each new entry's by binary search.

Across MPI ranks the rows of a build are owned particles and ghosts whose order changes at every
build, and contacts arrive in parts (this rank's, then those that came with migrants). When the
ids in the new rows span a range not much wider than their count, ``place`` puts each part's
rows straight into the new list through an id -> row table, without sorting anything; the
first copy of a contact wins.
"""
import numpy as np
from numba import njit, prange

from ..contact.history import ACTIVE, BOND
from .owned import lower_keeps, lower_keeps_array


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
    keys, rows, low_first = collect_unsorted(nl_start, nl_j, ids, hist)
    order = np.argsort(keys)
    return keys[order], rows[order], low_first[order]


@njit(cache=True)
def collect_unsorted(nl_start, nl_j, ids, hist):
    """:func:`collect` in list order (each key once: a list holds a pair once)."""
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
    return keys, rows, low_first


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


# ``place`` builds an id -> row table when the ids span at most this many times the rows
DENSE_SPAN = 8


def ids_dense(ids: np.ndarray) -> bool:
    """Whether :func:`place` may build its table for these row ids."""
    if ids.shape[0] == 0:
        return True
    return int(ids.max()) - int(ids.min()) < DENSE_SPAN * ids.shape[0] + 1024


@njit(cache=True)
def row_table(ids):
    """Row of each id, ``table[id - ids.min()]`` (-1: no row), and whether each id has one
    row (a particle seen twice, as two periodic images, needs the keyed way)."""
    lo = ids.min() if ids.shape[0] else 0
    span = (ids.max() - lo + 1) if ids.shape[0] else 1
    table = np.full(span, -1, dtype=np.int64)
    for r in range(ids.shape[0]):
        if table[ids[r] - lo] >= 0:
            return lo, table, False
        table[ids[r] - lo] = r
    return lo, table, True


def merge(parts, owned_ids: np.ndarray, width: int, keeper_owned: bool = False):
    """One sorted (keys, rows, low_first) from several, the first copy of a key winning,
    keeping the contacts of an owned particle (with ``keeper_owned``, those whose keeper is
    owned: an MPI rank's, ``neighbor/owned.py``) (the keyed way for :func:`restore`)."""
    parts = [p for p in parts if p[0].shape[0]]
    if not parts:
        return (np.zeros(0, dtype=np.int64), np.zeros((0, width)), np.zeros(0, dtype=np.bool_))
    keys = np.concatenate([p[0] for p in parts])
    rows = np.concatenate([p[1] for p in parts])
    low = np.concatenate([p[2] for p in parts])
    keys, first = np.unique(keys, return_index=True)
    rows, low = rows[first], low[first]
    low_ids, high_ids = keys >> 32, keys & 0xFFFFFFFF
    if keeper_owned:
        mine = np.isin(np.where(lower_keeps_array(low_ids, high_ids), low_ids, high_ids),
                       owned_ids)
    else:
        mine = np.isin(low_ids, owned_ids) | np.isin(high_ids, owned_ids)
    return keys[mine], rows[mine], low[mine]


@njit(cache=True, inline="always")
def _row_of(table, lo, pid):
    k = pid - lo
    if k < 0 or k >= table.shape[0]:
        return -1
    return table[k]


@njit(cache=True)
def place(nl_start, nl_j, ids, owned, lo, table, keys, rows, low_first, flip, hist, filled,
          keeper_owned):
    """Put one part's rows into the new list (rows ``< owned`` are this rank's particles; a
    contact with neither end among them is another rank's and skipped, and with
    ``keeper_owned`` one whose keeper is not, ``neighbor/owned.py``). An entry already
    ``filled`` by an earlier part keeps its row. Returns (rows that had to find a home, rows
    that found one), counting a second copy of a placed contact in neither."""
    expected = 0
    found = 0
    for c in range(keys.shape[0]):
        low_id, high_id = keys[c] >> 32, keys[c] & 0xFFFFFFFF
        ra = _row_of(table, lo, low_id)
        rb = _row_of(table, lo, high_id)
        if keeper_owned:
            keeper = ra if lower_keeps(low_id, high_id) else rb
            if not 0 <= keeper < owned:
                continue
        elif not ((0 <= ra < owned) or (0 <= rb < owned)):
            continue
        expected += 1
        if ra < 0 or rb < 0:
            continue
        slot = -1
        for k in range(nl_start[ra], nl_start[ra + 1]):
            if nl_j[k] == rb:
                slot = k
                break
        if slot < 0:
            for k in range(nl_start[rb], nl_start[rb + 1]):
                if nl_j[k] == ra:
                    slot = k
                    break
        if slot < 0:
            continue
        if filled[slot]:
            expected -= 1
            continue
        filled[slot] = True
        found += 1
        i = ra if nl_j[slot] == rb else rb
        j = nl_j[slot]
        same = (ids[i] < ids[j]) == low_first[c]
        for col in range(hist.shape[1]):
            val = rows[c, col]
            hist[slot, col] = val if (same or not flip[col]) else -val
    return expected, found
