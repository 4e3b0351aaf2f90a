"""Find the LAMMPS of the optional ``bench`` extra (``pip install '.[bench]'``: the ``lammps``
and ``mpich`` wheels). The lammps wheel links against mpich's libmpi.so.12, which lives in the
environment's lib/ directory, outside the loader's path: we load it globally before LAMMPS."""
from __future__ import annotations

import ctypes
import os
import shutil
import sys
from pathlib import Path

MISSING = ("LAMMPS is not installed: pip install '.[bench]' (wheels 'lammps' and 'mpich') to "
           "compare against it")


def mpi_lib_dir() -> Path:
    return Path(sys.prefix) / "lib"


def import_lammps():
    """The ``lammps`` class, or ImportError saying what to install."""
    lib = mpi_lib_dir() / "libmpi.so.12"
    try:
        if lib.exists():
            ctypes.CDLL(str(lib), mode=ctypes.RTLD_GLOBAL)
        from lammps import lammps
    except (ImportError, OSError) as exc:
        raise ImportError(f"{MISSING} ({exc})") from None
    return lammps


def lmp_command(ranks: int) -> list[str]:
    """Command line that starts the LAMMPS executable on ``ranks`` MPI ranks."""
    bindir = Path(sys.prefix) / "bin"
    lmp = shutil.which("lmp", path=str(bindir)) or shutil.which("lmp")
    if lmp is None:
        raise FileNotFoundError(MISSING)
    if ranks == 1:
        return [lmp]
    mpirun = shutil.which("mpirun", path=str(bindir)) or shutil.which("mpirun")
    if mpirun is None:
        raise FileNotFoundError(MISSING + " (mpirun not found)")
    return [mpirun, "-np", str(ranks), lmp]


def lmp_env() -> dict:
    env = dict(os.environ)
    env["LD_LIBRARY_PATH"] = f"{mpi_lib_dir()}:{env.get('LD_LIBRARY_PATH', '')}"
    env["OMP_NUM_THREADS"] = "1"
    return env
