"""Runs LIGGGHTS/LAMMPS input scripts: lines, variables, loops, includes; every other command
goes to the :class:`~jkrdem.commands.CommandRunner` (one translator per command).

Each logical line is handled as LAMMPS does: the ``#`` comment is cut (outside quotes), ``$``
references are substituted outside quotes, the line is split into words, and the first word
names the command. ``print``, ``if`` and ``include`` substitute their quoted arguments themselves
(so ``print "x = $x"`` and ``if "${a} > 1" then ...`` work); the commands of an ``if`` are run
like lines of the script.

Normal mode stops at the first error (a :class:`~jkrdem.JkrdemError` carrying ``file:line``).
Check mode (``check=True``, ``jkrdem check``) runs every command in ``sim.check_mode``, keeps each
error in :attr:`ScriptRunner.errors` and goes on with the next line. Errors that only follow
from an earlier one (a region whose definition failed, the box that could not be created, a
material property whose ``fix property/global`` failed, a variable whose definition failed) are
counted in :attr:`ScriptRunner.cascaded` and not reported again.
"""
from __future__ import annotations

import os
import sys
from dataclasses import dataclass, field

from ..core.errors import InputError, JkrdemError, SourceLocation, unknown
from ..io.atomic import append_bytes, atomic_write
from ..io.confine import policy_of, write_error
from ..io.logfile import LogFile
from ..report import ScriptProgress
from .lexer import LogicalLine, first_word, logical_lines, split_words, strip_comment
from .steps import script_steps
from .variables import Variables

_MAX_NESTING = 16
# commands that write a file: the index of the file name among the words, what it is
_TARGET_WORD = {"write_restart": (1, "restart file"), "dump": (5, "dump file"),
                "write_dump": (3, "dump file")}
_CHECK_LOOP_LIMIT = 1000     # check mode: times one jump is followed before it is ignored
ECHO_STYLES = ("none", "screen", "log", "both")


class Quit(Exception):
    """The ``quit`` command: stop the script with an exit status."""

    def __init__(self, status: int = 0):
        super().__init__(status)
        self.status = status


@dataclass
class _Frame:
    name: str                        # the file name as shown in messages
    lines: list[LogicalLine]
    pos: int = 0
    jumps: dict = field(default_factory=dict)   # check mode: how often each jump was followed


class ScriptRunner:
    """Runs input scripts on ``sim``.

    ``variables`` are the command-line ``-var NAME v1 v2 ...`` (index variables the script's
    own definitions do not override). ``check=True``: the ``jkrdem check`` mode described above.
    """

    def __init__(self, sim, variables: dict[str, list[str]] | None = None, *,
                 check: bool = False, thermo: bool = True):
        self.sim = sim
        self.variables = Variables(sim, variables)
        sim.variables = self.variables
        self.commands = sim.command_runner()
        sim.use_script_runner(self)     # the first one runs Simulation.command()'s lines too
        # scripts print thermo at the start and end of every run even without a thermo
        # command, as LAMMPS does (the Python API, ``thermo=False``, stays quiet unless asked)
        if thermo:
            from ..io.thermo import ensure_thermo
            ensure_thermo(sim)
        self.check = check
        if check:
            sim.check_mode = True
        self.errors: list[JkrdemError] = []
        self.cascaded = 0
        self.quit_status: int | None = None
        self.echo_screen = False
        self.echo_log = True
        self._frames: list[_Frame] = []
        self._jump_skip = False
        self._failed: set[str] = set()

    # -- entry points ---------------------------------------------------------------------
    def run_file(self, path: str | os.PathLike) -> None:
        path = str(path)
        self._run(path, self._read(path))

    def _read(self, path: str, what: str = "input script") -> str:
        """Read a script file, and keep every writer off it from now on."""
        text = _read(path, what)
        policy_of(self.sim).protect(path, "the running script" if what == "input script"
                                    else f"a file the script reads ({what})")
        return text

    def run_text(self, text: str, filename: str | None = "<string>") -> None:
        """Lines of script text; ``filename`` names them in messages (None: no location)."""
        self._run(filename, text)

    def _run(self, name: str, text: str) -> None:
        self._frames = [_Frame(name, logical_lines(text))]
        progress = self._script_progress(name, text)
        try:
            self._drive(0)
        except Quit as q:
            self.quit_status = q.status
        finally:
            self._frames = []
            if progress is not None:
                progress.close()
                self.sim.script_progress = None

    def _script_progress(self, name: str | None, text: str):
        """A whole-script progress (one bar, the script's ETA) for a script or text whose run
        lengths its text decides; single API commands (no name) and check mode get none."""
        if name is None or self.check or self.sim.script_progress is not None:
            return None
        total = script_steps(text)
        if not total:
            return None
        self.sim.script_progress = ScriptProgress(total)
        return self.sim.script_progress

    def _drive(self, base: int) -> None:
        """Run lines until the frame stack is back to ``base`` frames."""
        while len(self._frames) > base:
            frame = self._frames[-1]
            if frame.pos >= len(frame.lines):
                self._frames.pop()
                continue
            line = frame.lines[frame.pos]
            frame.pos += 1
            # a single API command (no name) is its own location, as the LAMMPS module's
            self.line(line.text, SourceLocation(frame.name, line.line)
                      if frame.name is not None else None)

    # -- one line -------------------------------------------------------------------------
    def line(self, text: str, location: SourceLocation | None = None) -> None:
        """Run one logical line (as read from a script or given to ``if``)."""
        if not text.strip():
            return
        name = first_word(text)
        words: list[str] = []
        try:
            self._echo(text)         # a full disk under the log stops at this line
            text = strip_comment(text)
            text = self.variables.substitute(text)
            words = split_words(text)
            if not words:
                return
            name = words[0]
            handler = SCRIPT_COMMANDS.get(name)
            if handler is not None:
                handler(self, words[1:], location)
            elif name in self.commands_table():
                self._check_target(words)
                self.commands.execute_words(words, location)
            else:
                err = unknown("command", name, set(self.commands_table()) | set(SCRIPT_COMMANDS))
                err.command = ""          # the message names it already
                raise err
        except JkrdemError as err:
            err.located(location, command=name)
            if not self.check:
                raise
            self._collect(err, name, words)
        finally:
            for note in self.variables.notes:
                self.sim.log(note)
            self.variables.notes.clear()

    def _check_target(self, words: list[str]) -> None:
        """A file command refused at its own line (the dumps are checked again at every
        snapshot; the restart writer, io/restart.py, knows no policy: only this check)."""
        where = _TARGET_WORD.get(words[0])
        if where is not None and len(words) > where[0]:
            policy = policy_of(self.sim)
            (policy.check if self.check else policy.prepare)(words[where[0]], where[1])

    @staticmethod
    def commands_table():
        from ..commands import COMMANDS
        return COMMANDS

    def _echo(self, text: str) -> None:
        stream = self.sim.log_stream
        if self.echo_log and stream is not None:
            stream.write(text + "\n")
        if self.echo_screen and not self.sim.quiet:
            print(text, flush=True)

    # -- check mode -----------------------------------------------------------------------
    def _collect(self, err: JkrdemError, name: str | None, words: list[str]) -> None:
        if self._is_cascade(err, name):
            self.cascaded += 1
        elif err not in self.errors:
            self.errors.append(err)
        # what this command would have defined is missing now: later errors about it follow
        args = words[1:]
        if name in ("region", "fix", "compute", "group", "variable", "dump") and args:
            self._failed.add(args[0])
        if name == "fix" and len(args) > 3 and args[2] == "property/global":
            self._failed.add(args[3])
            try:
                from ..core.materials import canonical_name
                self._failed.add(canonical_name(args[3]))
            except JkrdemError:
                pass
        if name in ("create_box", "pair_style", "read_data", "read_restart"):
            self._failed.add(name)
        if name == "create_atoms":
            self._failed.add("create_atoms")

    def _is_cascade(self, err: JkrdemError, name: str | None) -> bool:
        if err.token is not None and err.token in self._failed:
            return True
        box_gone = {"create_box", "read_data", "read_restart"} & self._failed
        if box_gone and self.sim.box is None and "box" in err.message:
            return True
        if name == "pair_coeff" and "pair_style" in self._failed:
            return True
        if "create_atoms" in self._failed and err.message.startswith("no particle has id"):
            return True
        return False

    # -- helpers for the script commands ---------------------------------------------------
    def resolve_path(self, name: str) -> str:
        """A file named in the script: relative to the working directory (as LAMMPS), else
        relative to the directory of the current script file."""
        if os.path.exists(name) or os.path.isabs(name):
            return name
        if self._frames and self._frames[-1].name:
            here = os.path.dirname(self._frames[-1].name)
            if here:
                candidate = os.path.join(here, name)
                if os.path.exists(candidate):
                    return candidate
        return name

    def include(self, path: str) -> None:
        if len(self._frames) >= _MAX_NESTING:
            raise InputError(f"include nested more than {_MAX_NESTING} levels deep", token=path)
        found = self.resolve_path(path)
        lines = logical_lines(self._read(found, "the included file"))
        self._frames.append(_Frame(found, lines))
        self._drive(len(self._frames) - 1)

    def jump(self, target: str, label: str | None, location) -> None:
        frame = self._frames[-1] if self._frames else None
        if frame is None:
            raise InputError("jump outside a script file", token="jump")
        if target == "SELF":
            name, lines = frame.name, frame.lines
        else:
            name = self.resolve_path(target)
            lines = logical_lines(self._read(name, "the file to jump to"))
        pos = 0
        if label is not None:
            pos = _find_label(lines, label)
            if pos is None:
                where = "this file" if target == "SELF" else f"'{name}'"
                raise InputError(f"label '{label}' not found in {where}", token=label)
        if self.check:
            key = (location.line if location else 0, target, label)
            frame.jumps[key] = frame.jumps.get(key, 0) + 1
            if frame.jumps[key] > _CHECK_LOOP_LIMIT:
                if frame.jumps[key] == _CHECK_LOOP_LIMIT + 1:
                    self.sim.log(f"note: check: the jump at {location} was followed "
                                 f"{_CHECK_LOOP_LIMIT} times; not following it further")
                return
        frame.name, frame.lines, frame.pos = name, lines, pos


def _find_label(lines: list[LogicalLine], label: str) -> int | None:
    """Index of the line after ``label <label>`` (first occurrence), as LAMMPS scans for it:
    without substitution, only the ``label`` commands count."""
    for k, line in enumerate(lines):
        try:
            words = split_words(strip_comment(line.text))
        except JkrdemError:
            continue
        if len(words) == 2 and words[0] == "label" and words[1] == label:
            return k + 1
    return None


def _read(path: str, what: str = "input script") -> str:
    try:
        # utf-8-sig: editors on Windows start files with a byte-order mark, which is no word
        with open(path, encoding="utf-8-sig", errors="replace") as f:
            return f.read()
    except OSError as exc:
        raise InputError(f"cannot open {what} '{path}': {exc.strerror or exc}", token=path) \
            from None


# -- the commands of the script layer --------------------------------------------------------
def _cmd_variable(runner: ScriptRunner, args, location):
    runner.variables.define(args)


def _cmd_next(runner: ScriptRunner, args, location):
    if runner.variables.next(args):
        runner._jump_skip = True


def _cmd_jump(runner: ScriptRunner, args, location):
    if not 1 <= len(args) <= 2:
        raise InputError(f"expected 1 or 2 arguments (jump SELF|file [label]), got {len(args)}",
                         token=args[-1] if args else "jump")
    if runner._jump_skip:             # the index variable of the loop ran out: leave the loop
        runner._jump_skip = False
        return
    target = runner.variables.substitute(args[0]) if args[0] != "SELF" else "SELF"
    runner.jump(target, args[1] if len(args) == 2 else None, location)


def _cmd_label(runner: ScriptRunner, args, location):
    if len(args) != 1:
        raise InputError(f"expected 1 argument (label ID), got {len(args)}",
                         token=args[-1] if args else "label")


def _cmd_include(runner: ScriptRunner, args, location):
    if len(args) != 1:
        raise InputError(f"expected 1 argument (include file), got {len(args)}",
                         token=args[-1] if args else "include")
    runner.include(runner.variables.substitute(args[0]))


def _cmd_print(runner: ScriptRunner, args, location):
    if not args:
        raise InputError('print needs the text: print "text" [screen yes|no] [file F] '
                         "[append F]", token="print")
    text = runner.variables.substitute(args[0])
    screen, path, mode = True, None, "w"
    i = 1
    while i < len(args):
        key = args[i]
        if key not in ("screen", "file", "append", "universe"):
            raise unknown("print keyword", key, ("append", "file", "screen", "universe"))
        if i + 1 >= len(args):
            raise InputError(f"print keyword '{key}' needs a value", token=key)
        value = args[i + 1]
        if key in ("screen", "universe"):
            if value not in ("yes", "no"):
                raise unknown(f"print {key} setting", value, ("yes", "no"))
            if key == "screen":
                screen = value == "yes"
        else:
            path, mode = value, "w" if key == "file" else "a"
        i += 2
    if screen:
        runner.sim.log(text)
    if path is not None:
        policy = policy_of(runner.sim)
        if runner.check:
            policy.check(path, "print file")
            return
        if not runner.sim.writes_output:
            return
        policy.prepare(path, "print file")
        data = (text + "\n").encode("utf-8")
        try:
            if mode == "a":
                append_bytes(path, data)
            else:
                atomic_write(path, data)
        except OSError as exc:
            raise write_error(None, path, runner.sim.step, exc) from None


def _cmd_if(runner: ScriptRunner, args, location):
    usage = 'if "condition" then "command" ... [elif "condition" "command" ...] [else "command" ...]'
    if len(args) >= 2 and args[1] != "then":
        raise InputError(f"expected 'then' after the condition, got '{args[1]}' ({usage})",
                         token=args[1], suggestion="then" if args[1].lower() == "then" else None)
    if len(args) < 3:
        raise InputError(f"expected at least 3 arguments ({usage}), got {len(args)}",
                         token=args[-1] if args else "if")
    branches: list[tuple[str | None, list[str]]] = []
    cond: str | None = args[0]
    commands: list[str] = []
    i = 2
    while i < len(args):
        word = args[i]
        if word in ("elif", "else"):
            branches.append((cond, commands))
            if word == "elif":
                if i + 1 >= len(args):
                    raise InputError(f"'elif' needs a condition ({usage})", token="elif")
                cond, i = args[i + 1], i + 2
            else:
                cond, i = None, i + 1
            commands = []
            continue
        if not word.strip():
            raise InputError("a command of 'if' is empty", token=word)
        commands.append(word)
        i += 1
    branches.append((cond, commands))
    for k, (cond, commands) in enumerate(branches):
        if not commands:
            part = "then" if k == 0 else ("else" if cond is None else "elif")
            raise InputError(f"'{part}' has no command to run ({usage})", token=part)
        if cond is None and k != len(branches) - 1:
            raise InputError(f"'else' must be the last part of 'if' ({usage})", token="else")
    for cond, commands in branches:
        if cond is None or runner.variables.evaluate_boolean(
                runner.variables.substitute(cond)) != 0.0:
            for command in commands:
                runner.line(command, location)
            return


def _cmd_log(runner: ScriptRunner, args, location):
    if not 1 <= len(args) <= 2:
        raise InputError(f"expected 1 or 2 arguments (log file [append]), got {len(args)}",
                         token=args[-1] if args else "log")
    append = len(args) == 2
    if append and args[1] != "append":
        raise unknown("log keyword", args[1], ("append",))
    sim = runner.sim
    if args[0] != "none":
        policy_of(sim).check(args[0], "log file")
    if runner.check:
        return
    old = sim.log_stream
    new = None
    if args[0] != "none":
        policy_of(sim).prepare(args[0], "log file")
        try:
            new = LogFile(args[0], append=append, step=lambda: sim.step)
        except OSError as exc:
            raise InputError(f"cannot open the log file '{args[0]}': {exc.strerror}",
                             token=args[0]) from None
    if old is not None and old not in (sys.stdout, sys.stderr):
        old.close()
    sim.log_stream = new


def _cmd_echo(runner: ScriptRunner, args, location):
    if len(args) != 1:
        raise InputError(f"expected 1 argument (echo none|screen|log|both), got {len(args)}",
                         token=args[-1] if args else "echo")
    if args[0] not in ECHO_STYLES:
        raise unknown("echo style", args[0], ECHO_STYLES)
    runner.echo_screen = args[0] in ("screen", "both")
    runner.echo_log = args[0] in ("log", "both")


def _cmd_clear(runner: ScriptRunner, args, location):
    raise InputError("'clear' is not supported: jkrdem runs one simulation per script (start "
                     "another 'jkrdem run' for the next one)", token="clear")


def _cmd_shell(runner: ScriptRunner, args, location):
    raise InputError("'shell' is not supported: jkrdem scripts do not run system commands "
                     "(output directories are created by the commands that write into them)",
                     token="shell")


def _cmd_quit(runner: ScriptRunner, args, location):
    if len(args) > 1:
        raise InputError(f"expected 0 or 1 argument (quit [status]), got {len(args)}",
                         token=args[-1])
    status = 0
    if args:
        try:
            status = int(args[0])
        except ValueError:
            raise InputError(f"bad exit status '{args[0]}': expected an integer",
                             token=args[0]) from None
    raise Quit(status)


SCRIPT_COMMANDS = {
    "variable": _cmd_variable,
    "next": _cmd_next,
    "jump": _cmd_jump,
    "label": _cmd_label,
    "include": _cmd_include,
    "print": _cmd_print,
    "if": _cmd_if,
    "log": _cmd_log,
    "echo": _cmd_echo,
    "clear": _cmd_clear,
    "shell": _cmd_shell,
    "quit": _cmd_quit,
}
