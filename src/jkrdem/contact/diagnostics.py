"""Contact statistics over the neighbour list (coordination, contacts held in the JKR neck)."""
import numpy as np
from numba import njit

from .history import ACTIVE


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
            s = nl_image[k]
            d2 = 0.0
            for d in range(3):
                dd = x[i, d] - x[j, d] + shifts[s, d]
                d2 += dd * dd
            per[i] += 1
            per[j] += 1
            if np.sqrt(d2) > radius[i] + radius[j]:
                neck += 1
    return per, neck
