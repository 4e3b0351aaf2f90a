"""The LIGGGHTS/LAMMPS input-script front end: lexer, variables and formulas, and the script
runner that hands every simulation command to :class:`jkrdem.commands.CommandRunner`.

>>> from jkrdem.script import Variables
>>> v = Variables()
>>> v.define(["a", "equal", "2^3+1"])
>>> v.substitute("x ${a} $(v_a/2:%.2f)")
'x 9 4.50'
"""
from .formula import Formula
from .lexer import LogicalLine, logical_lines, split_words, strip_comment
from .runner import SCRIPT_COMMANDS, Quit, ScriptRunner
from .variables import Variables

__all__ = ["ScriptRunner", "Variables", "Formula", "Quit", "SCRIPT_COMMANDS", "LogicalLine",
           "logical_lines", "split_words", "strip_comment"]
