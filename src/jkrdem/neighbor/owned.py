"""The list of an MPI rank: its owned rows first, ghost copies of other ranks' particles after
(``domain/ghosts.py``). A pair of two ghosts belongs to another rank's list."""
import numpy as np
from numba import njit


@njit(cache=True)
def drop_ghost_pairs(start, j, image, nlocal):
    """The half list without pairs of two ghosts (another rank computes those)."""
    n = start.shape[0] - 1
    keep = 0
    for i in range(n):
        for k in range(start[i], start[i + 1]):
            if i < nlocal or j[k] < nlocal:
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
            if i < nlocal or j[k] < nlocal:
                new_j[m] = j[k]
                new_image[m] = image[k]
                m += 1
    new_start[n] = m
    return new_start, new_j, new_image
