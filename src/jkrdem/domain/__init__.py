"""Running over several MPI ranks: ``mpiexec -n N jkrdem run in.script`` (docs/parallel.md).

``comm.world()`` finds the ranks (None on one process: nothing here is loaded then),
``grid`` says which rank owns which brick of space, ``ghosts`` holds other ranks' particles
next to a rank's own, and ``Domain`` moves particles, ghosts and contact history between
ranks at every neighbour-list build.
"""
from .comm import launched_ranks, world
from .grid import Grid, choose_shape

__all__ = ["Grid", "choose_shape", "launched_ranks", "world"]
