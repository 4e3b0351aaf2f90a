"""The MPI communicator, through mpi4py: found only when the process was started by an MPI
launcher (``mpiexec -n N``), so a plain run never loads MPI.

Launchers announce themselves in the environment (MPICH/Hydra and Intel MPI: ``PMI_SIZE``;
Open MPI: ``OMPI_COMM_WORLD_SIZE``; PMIx: ``PMIX_RANK`` with ``PMI_SIZE``…; SLURM's srun:
``SLURM_NTASKS`` together with ``PMI_RANK``/``PMIX_RANK``). One rank, or none of them, is the
single-process path.
"""
from __future__ import annotations

import os

from ..core.errors import InputError

_SIZE_VARIABLES = ("PMI_SIZE", "OMPI_COMM_WORLD_SIZE", "MPI_LOCALNRANKS", "PMIX_SIZE")
EXTRA_HINT = "pip install 'jkrdem[mpi]' (mpi4py and the mpich wheel)"


def launched_ranks() -> int:
    """How many ranks the launcher started (1 when none did)."""
    for name in _SIZE_VARIABLES:
        value = os.environ.get(name, "")
        if value.isdigit() and int(value) > 1:
            return int(value)
    return 1


def world():
    """``MPI.COMM_WORLD`` when this process is one of several MPI ranks, else None."""
    if launched_ranks() <= 1:
        return None
    try:
        from mpi4py import MPI
    except ImportError:
        raise InputError("this run was started by mpiexec with several ranks, but mpi4py is "
                         f"not installed: {EXTRA_HINT}") from None
    comm = MPI.COMM_WORLD
    return comm if comm.Get_size() > 1 else None


def abort(comm, status: int = 1) -> None:
    """End every rank: one rank's error must not leave the others waiting in a collective."""
    if comm is not None:
        comm.Abort(status)
