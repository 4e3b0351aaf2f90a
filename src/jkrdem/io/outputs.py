"""Base class of the outputs the run loop drives (thermo, dumps).

:meth:`Simulation.run` calls ``start_run(sim)`` on every output after the set-up (forces of the
first step known), ``write(sim)`` after every step with ``sim.step % every == 0`` and
``end_run(sim)`` after the last step; :meth:`Simulation.remove_output` calls ``close()``.
``check(sim)`` validates references (computes, variables, groups) without writing anything.
"""
from __future__ import annotations

# `every` of an output that only writes at the start and end of a run (thermo 0): the step loop
# computes step % every, so this must be a positive integer that no step reaches
NEVER = 1 << 62


class Output:
    every: int = NEVER

    def check(self, sim) -> None:
        """Raise InputError if something the output refers to is missing."""

    def start_run(self, sim) -> None:
        pass

    def write(self, sim) -> None:
        pass

    def end_run(self, sim) -> None:
        pass

    def close(self) -> None:
        pass
