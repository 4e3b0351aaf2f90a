"""LIGGGHTS/LAMMPS-style commands (``Simulation.command(line)``), translated onto the Python API."""
from .args import integer, number, split_line
from .runner import COMMANDS, CommandRunner

__all__ = ["CommandRunner", "COMMANDS", "split_line", "number", "integer"]
