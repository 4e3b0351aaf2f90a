"""``fix print`` and the line-by-line text file it shares with ``fix ave/time``."""
from __future__ import annotations

from ..core.errors import InputError
from ..io.atomic import append_bytes, atomic_write
from ..io.confine import policy_of, write_error
from .fixes import Fix


class LineFile:
    """A text file a fix writes whole lines to. The first write of the fix (its first set-up)
    creates it with the ``header`` lines: ``append`` after what the file holds, else replacing
    it in one rename, so that a full disk there leaves the previous file as it was. Later lines
    are appended whole (a write that fails is cut off again). Every write asks the write policy
    first (io/confine.py); in ``sim.check_mode`` nothing is written."""

    def __init__(self, fix_id: str, path: str, append: bool, what: str, header: str = ""):
        self.fix_id = fix_id
        self.path = path
        self.append = append
        self.what = what
        self.header = header
        self.opened = False

    def write(self, sim, text: str) -> None:
        if sim.check_mode or (self.opened and not text) or not sim.writes_output:
            return
        policy_of(sim).prepare(self.path, self.what)
        data = (text if self.opened else self.header + text).encode("utf-8")
        try:
            if self.opened or self.append:
                append_bytes(self.path, data)
            else:
                atomic_write(self.path, data)
        except OSError as exc:
            raise write_error(f"fix {self.fix_id}", self.path, sim.step, exc,
                              "the lines written before are kept") from None
        self.opened = True


def variables_of(sim):
    """The script variables ``$`` refers to (those of the script front end)."""
    if sim.variables is None:
        sim.script_runner()
    return sim.variables


class FixPrint(Fix):
    """``fix ID group print N "text" [file F | append F] [screen yes|no] [title T]`` (LAMMPS):
    every N steps, and at the set-up of a run whose step is a multiple of N, the text with its
    ``$x``, ``${name}`` and ``$(formula)`` substituted then. Quote the text in the script so
    that the ``$`` reach the fix unsubstituted (the script substitutes outside quotes only).
    ``screen yes`` (default) prints to the screen and the log; ``file``/``append`` also write
    it to a file, after a first line ``title`` (default ``# Fix print output for fix ID``)."""
    reads_global_state = True

    def __init__(self, id: str, every: int, text: str, *, path: str | None = None,
                 append: bool = False, screen: bool = True, title: str | None = None,
                 group: str = "all"):
        super().__init__(id, group)
        if every < 1:
            raise InputError(f"fix print: N must be >= 1, got {every}", token=str(every))
        self.every = int(every)
        self.text = text
        self.path = path
        self.append = bool(append)
        self.screen = bool(screen)
        self.title = f"# Fix print output for fix {id}" if title is None else title
        self._file = None if path is None else LineFile(
            id, path, self.append, f"fix print {'append' if self.append else 'file'}",
            self.title + "\n")
        self._next = 0

    def setup(self, sim) -> None:
        if self._file is not None:
            self._file.write(sim, "")
        self._next = sim.step + (-sim.step) % self.every

    def setup_end(self, sim) -> None:
        if sim.step == self._next:
            self._print(sim)

    def next_due(self, hook: str, sim) -> int | None:
        return self._next if hook == "end_of_step" else None

    def end_of_step(self, sim) -> None:
        if sim.step >= self._next:
            self._print(sim)

    def _print(self, sim) -> None:
        self._next = sim.step + self.every
        text = variables_of(sim).substitute(self.text)
        if self.screen:
            sim.log(text)
        if self._file is not None:
            self._file.write(sim, text + "\n")
