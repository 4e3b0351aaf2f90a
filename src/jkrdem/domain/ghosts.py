"""Ghost particles: copies of other ranks' particles near this rank's subdomain.

They live in the rows just past the owned ones, in the state's own buffers
(:meth:`ParticleState.with_extra_rows`), so the contact kernel reads owned and ghost rows as
one set of arrays without a copy of the owned ones. The list over that set keeps the pairs
whose keeper is owned (``neighbor.owned.drop_ghost_pairs``): each pair of an owned
and a ghost particle is computed on one of its two ranks, and the force on the ghost goes back
to its owner (LAMMPS' ``newton on`` across subdomains).
"""
from __future__ import annotations

import numpy as np

from ..neighbor import carry

# what a ghost carries at a build (the kernels read these); x, v and omega follow every step
GHOST_FIELDS = ("id", "type", "mask", "x", "v", "omega", "radius", "density", "mass")
VIEW_FIELDS = GHOST_FIELDS + ("f", "torque", "image")
FORWARD = ("x", "v", "omega")


class GhostedView:
    """Owned rows ``0..nlocal`` then ghost rows, with the attributes the neighbour list and the
    contact kernels read from a :class:`ParticleState`."""

    def __init__(self, state, nghost: int, layout_version: int):
        self.nlocal = state.n
        self.n = state.n + nghost
        for name, arr in state.with_extra_rows(nghost, VIEW_FIELDS).items():
            setattr(self, name, arr)
        self.layout_version = layout_version

    def fill_ghosts(self, data: dict[str, np.ndarray]) -> None:
        ghosts = slice(self.nlocal, self.n)
        for name in GHOST_FIELDS:
            getattr(self, name)[ghosts] = data[name]
        self.image[ghosts] = 0
        self.f[ghosts] = 0.0
        self.torque[ghosts] = 0.0


def key_ids(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two particle ids of each contact key (lower id in the high word)."""
    return keys >> 32, keys & 0xFFFFFFFF


def merge_contacts(parts, owned_ids: np.ndarray, width: int):
    """One sorted (keys, rows, low_first) from several, the first copy of a key winning (this
    rank's own before those other ranks sent), keeping the contacts of an owned particle."""
    return carry.merge(parts, owned_ids, width)


def parts_empty(width: int):
    return (np.zeros(0, dtype=np.int64), np.zeros((0, width)), np.zeros(0, dtype=np.bool_))
