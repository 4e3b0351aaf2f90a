"""The log file (``log.jkrdem``, ``--log FILE``, the ``log`` command).

A log is a live stream, not a published file: it is appended to line by line, so that
``tail -f`` follows a run. What a full disk may not do is leave half a line or end the run with
a traceback: a line that cannot be written whole is cut off again and the run stops with one
:class:`SimulationError` naming the file and the step. After that the file takes nothing more
(the messages of the shutdown would only fail again).
"""
from __future__ import annotations

import os

from .atomic import _write_all
from .confine import write_error


class LogFile:
    """A text stream onto ``path`` (``append``: after what is there). ``step`` gives the step
    the error message names (``lambda: sim.step``)."""

    def __init__(self, path: str | os.PathLike, *, append: bool = False, step=None):
        self.name = os.fspath(path)
        self._step = step
        flags = os.O_WRONLY | os.O_CREAT | (os.O_APPEND if append else os.O_TRUNC)
        self._fd = os.open(self.name, flags | getattr(os, "O_BINARY", 0), 0o666)
        self._regular = os.path.isfile(self.name)     # /dev/null cannot be cut back
        self.failed = False
        self.closed = False

    def write(self, text: str) -> int:
        if self.failed or self.closed:
            return 0
        data = text.encode("utf-8", errors="replace")
        size = os.lseek(self._fd, 0, os.SEEK_END) if self._regular else 0
        try:
            _write_all(self._fd, data)
        except OSError as exc:
            self.failed = True
            if self._regular:
                try:
                    os.ftruncate(self._fd, size)
                except OSError:
                    pass
            step = self._step() if self._step is not None else None
            raise write_error("log", self.name, step, exc,
                              "the lines before are kept") from None
        return len(text)

    def flush(self) -> None:
        """Every write reaches the file at once."""

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            os.close(self._fd)
