"""``write_restart``, ``read_restart``, ``reset_timestep``."""
from __future__ import annotations

from ..core.errors import InputError
from .args import expect, integer


def cmd_write_restart(runner, args):
    expect(args, 1, "write_restart file")
    from ..io.restart import write_restart
    if runner.sim.check_mode or not runner.sim.writes_output:
        return          # over MPI every rank holds every particle between runs: rank 0 writes
    write_restart(runner.sim, args[0])


def cmd_read_restart(runner, args):
    expect(args, 1, "read_restart file")
    from ..io.restart import read_restart
    read_restart(runner.sim, args[0])


def cmd_reset_timestep(runner, args):
    expect(args, 1, "reset_timestep N")
    n = integer(args[0], "the new time step number")
    if n < 0:
        raise InputError(f"reset_timestep needs N >= 0, got {n}", token=args[0])
    runner.sim.reset_timestep(n)
