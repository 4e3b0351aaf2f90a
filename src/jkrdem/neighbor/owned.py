"""The list of an MPI rank: its owned rows first, ghost copies of other ranks' particles after
(``domain/ghosts.py``). Each pair is computed on one rank only (LAMMPS' ``newton on``): the
rank that owns the pair's *keeper*, one of its two particles picked by a fixed hash of their
ids (:func:`lower_keeps`); the force on a ghost goes back to its owner (``Domain.reverse``),
and the keeper's rank alone holds the pair's history.

Why a hash and not the lower id: ids usually follow space (a lattice, a data file written
layer by layer, insertion in order), so every pair across a boundary would have its lower id
on the same side and one rank would compute them all (measured: a 2 x 50k bed split in y
spent 1.6 s of its 28 s more on one rank, and the other waited for it). The hash gives each
side about half, whatever the numbering, and is the same on every rank and rank count."""
import numpy as np
from numba import njit

# odd 64-bit multipliers (Fibonacci hashing): the top bit of the product of an id and one of
# them changes with every bit of the id
_MIX_LOW = np.uint64(0x9E3779B97F4A7C15)
_MIX_HIGH = np.uint64(0xC2B2AE3D27D4EB4F)
_TOP = np.uint64(63)


@njit(cache=True, inline="always")
def lower_keeps(low, high):
    """Whether the lower id ``low`` is the keeper of the pair (``low`` < ``high``)."""
    h = (np.uint64(low) * _MIX_LOW) ^ (np.uint64(high) * _MIX_HIGH)
    return (h >> _TOP) == np.uint64(0)


@njit(cache=True)
def lower_keeps_array(low, high):
    """:func:`lower_keeps` for arrays of id pairs."""
    out = np.empty(low.shape[0], dtype=np.bool_)
    for k in range(low.shape[0]):
        out[k] = lower_keeps(low[k], high[k])
    return out


@njit(cache=True, inline="always")
def keeper_row(a, b, ids):
    """Of rows ``a`` and ``b``, the one holding the pair's keeper."""
    if ids[a] < ids[b]:
        return a if lower_keeps(ids[a], ids[b]) else b
    return b if lower_keeps(ids[b], ids[a]) else a


@njit(cache=True)
def drop_ghost_pairs(start, j, image, nlocal, ids):
    """The half list of the pairs whose keeper is owned (the other pairs are another rank's:
    two ghosts, or an owned particle with a ghost that keeps the pair). One pass, compacting
    ``start``, ``j`` and ``image`` in place (the list build's fresh arrays); returns them cut
    to the pairs kept."""
    n = start.shape[0] - 1
    m = 0
    row_end = start[0]
    for i in range(n):
        k0, row_end = row_end, start[i + 1]     # start[i + 1] is overwritten below
        start[i] = m
        for k in range(k0, row_end):
            if keeper_row(i, j[k], ids) < nlocal:
                j[m] = j[k]
                image[m] = image[k]
                m += 1
    start[n] = m
    return start, j[:m], image[:m]
