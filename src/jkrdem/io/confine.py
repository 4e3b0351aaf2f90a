"""Where a script may write: the :class:`WritePolicy` every writer asks before it opens a file.

``jkrdem run`` confines a script to the working folder, the script's folder and the folders
given with ``--allow-write DIR`` (sub-folders included): someone else's script must not append
to ``~/.bashrc``. The Python API is not confined (``allowed_dirs=None``) unless it sets a policy
itself. Whatever the folders, a policy never lets a writer replace something that is not a
regular file (a folder, a FIFO, a device node: an atomic rename would turn ``/dev/full`` into a
plain file) nor a protected file (the running script and the files it includes, which the
script runner records as it reads them).

Paths are judged by their real path, so a symlink inside an allowed folder that points outside
is refused. The check and the open are two steps; a folder changed between them by someone
else is outside what this protects against.

:meth:`WritePolicy.prepare` is what writers call: the check, and, the first time a folder is
written to, the removal of the temporary files killed runs left there (``atomic.sweep_stale``).
"""
from __future__ import annotations

import os
import stat
from pathlib import Path

from ..core.errors import InputError, SimulationError
from .atomic import sweep_stale

ALLOW_OPTION = "--allow-write DIR"


def _real(path: str | os.PathLike) -> Path:
    return Path(os.path.realpath(os.path.abspath(path)))


def _inside(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


class WritePolicy:
    """``allowed_dirs``: the folders writes may go to (None: anywhere); ``protected_files``:
    files no writer may replace."""

    def __init__(self, allowed_dirs=None, protected_files=()):
        self.allowed_dirs = (None if allowed_dirs is None
                             else list(dict.fromkeys(_real(d) for d in allowed_dirs)))
        self.protected: dict[Path, str] = {}
        for p in protected_files:
            self.protect(p)
        self._swept: set[Path] = set()

    @property
    def confined(self) -> bool:
        return self.allowed_dirs is not None

    def protect(self, path: str | os.PathLike, why: str = "a file the script reads") -> None:
        self.protected.setdefault(_real(path), why)

    def check(self, path: str | os.PathLike, what: str = "file") -> Path:
        """``Path(path)`` if writing ``path`` is allowed, else an :class:`InputError` naming it
        (the caller's command adds file:line). Nothing is created or changed."""
        name = os.fspath(path)
        if "\0" in name:
            raise InputError(f"{what} name {name!r} contains a NUL character", token=name)
        if not name:
            raise InputError(f"{what} name is empty")
        real = _real(name)
        if self.allowed_dirs is not None and not any(_inside(real, d) for d in self.allowed_dirs):
            lexical = Path(os.path.abspath(name))
            via = (f" (through a symlink, to '{real}')"
                   if any(_inside(lexical, d) for d in self.allowed_dirs) else "")
            folders = ", ".join(f"'{d}'" for d in self.allowed_dirs)
            raise InputError(f"{what} '{name}' is outside the folders this script may write "
                             f"to{via}: {folders}; run with {ALLOW_OPTION} to allow another",
                             token=name)
        try:
            mode = os.stat(real).st_mode
        except FileNotFoundError:
            mode = None
        except OSError as exc:
            raise InputError(f"cannot write {what} '{name}': {exc.strerror}", token=name) \
                from None
        if mode is not None and not stat.S_ISREG(mode):
            raise InputError(f"{what} '{name}' is {_kind(mode)}, not a regular file; jkrdem "
                             "replaces only regular files", token=name)
        why = self.protected.get(real)
        if why is not None:
            raise InputError(f"{what} '{name}' is {why}; it is never overwritten", token=name)
        return Path(name)

    def prepare(self, path: str | os.PathLike, what: str = "file") -> Path:
        """:meth:`check`, then clear the stale temporaries of the folder (once per folder)."""
        path = self.check(path, what)
        self.sweep(_real(path).parent)
        return path

    def sweep(self, folder: str | os.PathLike) -> None:
        """Remove what killed runs left in ``folder``, the first time it is written to."""
        folder = _real(folder)
        if folder not in self._swept:
            self._swept.add(folder)
            sweep_stale(folder)


def policy_of(sim) -> WritePolicy:
    """The simulation's policy; an unconfined one (created once) when nobody set one."""
    policy = getattr(sim, "write_policy", None)
    if policy is None:
        policy = sim.write_policy = WritePolicy()
    return policy


def write_error(what: str | None, path, step: int | None, exc: OSError,
                kept: str = "what was published before is left as it was") -> SimulationError:
    """The one-line error of a failed write: which output (None: the command says it), which
    file, at which step, why."""
    name = exc.filename if isinstance(exc.filename, str) else os.fspath(path)
    why = exc.strerror or str(exc)
    at = f" at step {step}" if step is not None else ""
    lead = f"{what}: " if what else ""
    return SimulationError(f"{lead}cannot write '{name}'{at}: {why}; {kept}", step=step,
                           token=os.fspath(path))
