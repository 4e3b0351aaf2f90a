"""The list of an MPI rank: its owned rows first, ghost copies of other ranks' particles after
(``domain/ghosts.py``). Each pair is computed on one rank only (LAMMPS' ``newton on``): the
rank that owns its particle of the lower id; the force on a ghost goes back to its owner
(``Domain.reverse``)."""
import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _computed_here(i, jj, ids, nlocal):
    return (i if ids[i] < ids[jj] else jj) < nlocal


@njit(cache=True)
def drop_ghost_pairs(start, j, image, nlocal, ids):
    """The half list of the pairs whose lower-id particle is owned (the other pairs are
    another rank's: two ghosts, or an owned particle with a ghost of a lower id)."""
    n = start.shape[0] - 1
    keep = 0
    for i in range(n):
        for k in range(start[i], start[i + 1]):
            if _computed_here(i, j[k], ids, nlocal):
                keep += 1
    if keep == start[n]:
        return start, j, image
    new_start = np.empty_like(start)
    new_j = np.empty(keep, dtype=j.dtype)
    new_image = np.empty(keep, dtype=image.dtype)
    m = 0
    for i in range(n):
        new_start[i] = m
        for k in range(start[i], start[i + 1]):
            if _computed_here(i, j[k], ids, nlocal):
                new_j[m] = j[k]
                new_image[m] = image[k]
                m += 1
    new_start[n] = m
    return new_start, new_j, new_image
