"""The command front end: one LIGGGHTS/LAMMPS command line at a time onto the Python API."""
from __future__ import annotations

from ..core.errors import JkrdemError, SourceLocation, unknown
from . import fixes, lattice, output, pair, particles, restart, setup
from .args import split_line

# name -> translator(runner, args). The script layer (variables, include, loops) reuses these.
COMMANDS = {
    "units": setup.cmd_units,
    "atom_style": setup.cmd_atom_style,
    "atom_modify": setup.cmd_atom_modify,
    "newton": setup.cmd_newton,
    "communicate": setup.cmd_communicate,
    "comm_modify": setup.cmd_comm_modify,
    "processors": setup.cmd_processors,
    "balance": setup.cmd_balance,
    "neigh_modify": setup.cmd_neigh_modify,
    "boundary": setup.cmd_boundary,
    "region": setup.cmd_region,
    "create_box": setup.cmd_create_box,
    "neighbor": setup.cmd_neighbor,
    "soft_particles": setup.cmd_soft_particles,
    "coarsegraining": setup.cmd_coarsegraining,
    "timestep": setup.cmd_timestep,
    "run": setup.cmd_run,
    "create_atoms": particles.cmd_create_atoms,
    "group": particles.cmd_group,
    "set": particles.cmd_set,
    "velocity": particles.cmd_velocity,
    "delete_atoms": particles.cmd_delete_atoms,
    "fix": fixes.cmd_fix,
    "unfix": fixes.cmd_unfix,
    "pair_style": pair.cmd_pair_style,
    "pair_coeff": pair.cmd_pair_coeff,
    "lattice": lattice.cmd_lattice,
    "displace_atoms": lattice.cmd_displace_atoms,
    "read_data": lattice.cmd_read_data,
    "write_restart": restart.cmd_write_restart,
    "read_restart": restart.cmd_read_restart,
    "reset_timestep": restart.cmd_reset_timestep,
    "thermo": output.cmd_thermo,
    "thermo_style": output.cmd_thermo_style,
    "thermo_modify": output.cmd_thermo_modify,
    "compute": output.cmd_compute,
    "uncompute": output.cmd_uncompute,
    "dump": output.cmd_dump,
    "dump_modify": output.cmd_dump_modify,
    "undump": output.cmd_undump,
    "write_dump": output.cmd_write_dump,
}


class CommandRunner:
    """Runs command lines on a :class:`~jkrdem.Simulation`, as the LAMMPS module's ``command``.

    ``notes`` remembers which compatibility notes were logged already (each is said once);
    ``property_fixes`` maps the IDs of ``fix property/global`` to the property they set.
    """

    def __init__(self, sim):
        self.sim = sim
        self.notes: set[str] = set()
        self.property_fixes: dict[str, str] = {}

    def note(self, key: str, text: str) -> None:
        if key not in self.notes:
            self.notes.add(key)
            self.sim.log(text)

    def execute(self, line: str, location: SourceLocation | None = None) -> None:
        """One command line (no variables, no script commands: those are the script
        front end's, :class:`jkrdem.script.ScriptRunner`)."""
        try:
            words = split_line(line)
        except JkrdemError as err:
            raise err.located(location) from None
        self.execute_words(words, location)

    def execute_words(self, words: list[str], location: SourceLocation | None = None) -> None:
        """A command already split into words (the script front end splits once)."""
        if not words:
            return
        name, args = words[0], words[1:]
        translator = COMMANDS.get(name)
        if translator is None:
            raise unknown("command", name, COMMANDS).located(location)
        try:
            translator(self, args)
        except JkrdemError as err:
            raise err.located(location, command=name)
