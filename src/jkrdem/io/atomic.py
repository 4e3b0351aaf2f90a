"""Atomic file writes: a reader (ParaView, OVITO, a script watching the directory) never sees a
half-written file under its final name.

Every output file of jkrdem is written here: the data goes to a temporary file in the same
directory (``.<name>.<random>.tmp``, so the final rename never crosses a file system), is
optionally fsync'ed, and is then moved onto the final name with :func:`os.replace`, which
replaces an existing file in one step on POSIX and Windows. Missing parent directories are
created. On an error the temporary file is removed and the old file (if any) stays as it was.

:class:`AtomicAppender` builds a growing file (a LAMMPS dump with every snapshot in one file)
the same way: snapshots are appended to a working copy, and :meth:`AtomicAppender.publish`
moves the copy onto the final name, so the final name only ever holds whole snapshots.
"""
from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator


def _umask() -> int:
    old = os.umask(0o022)
    os.umask(old)
    return old


_MODE = 0o666 & ~_umask()      # what open() would give a new file (mkstemp makes it 0600)


def ensure_parent(path: str | os.PathLike) -> Path:
    """Create the directory that will hold ``path`` if it is missing; returns ``Path(path)``."""
    path = Path(path)
    if path.parent and not path.parent.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
    return path


def _temp_for(path: Path) -> str:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    os.close(fd)
    os.chmod(tmp, _MODE)
    return tmp


def _fsync_file(name: str) -> None:
    fd = os.open(name, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(directory: Path) -> None:
    if os.name != "posix":     # directories cannot be opened for fsync on Windows
        return
    fd = os.open(directory or ".", os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _commit(tmp: str, path: Path, fsync: bool) -> None:
    if fsync:
        _fsync_file(tmp)
    os.replace(tmp, path)
    if fsync:
        _fsync_dir(path.parent)


def _discard(tmp: str) -> None:
    try:
        os.unlink(tmp)
    except FileNotFoundError:
        pass


@contextmanager
def atomic_path(path: str | os.PathLike, *, fsync: bool = False) -> Iterator[str]:
    """Yield the name of a temporary file next to ``path``; whatever the caller (or a library
    such as meshio) writes there replaces ``path`` when the block ends without an error."""
    path = ensure_parent(path)
    tmp = _temp_for(path)
    try:
        yield tmp
    except BaseException:
        _discard(tmp)
        raise
    _commit(tmp, path, fsync)


@contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "w", *, fsync: bool = False, **kw):
    """``open`` for writing, atomically: the file appears under ``path`` once it is closed."""
    if not any(c in mode for c in "wx") or "+" in mode:
        raise ValueError(f"atomic_open writes a new file; mode {mode!r} is not allowed")
    with atomic_path(path, fsync=fsync) as tmp:
        with open(tmp, mode.replace("x", "w"), **kw) as f:
            yield f


def atomic_write(path: str | os.PathLike, data: str | bytes, *, fsync: bool = False,
                 encoding: str = "utf-8") -> Path:
    """Write ``data`` (text or bytes) to ``path`` atomically."""
    if isinstance(data, str):
        data = data.encode(encoding)
    with atomic_open(path, "wb", fsync=fsync) as f:
        f.write(data)
    return Path(path)


class AtomicAppender:
    """A file that grows by appends and is published atomically.

    :meth:`write` appends to a hidden working copy (created at the first write after a
    :meth:`publish`, starting from the published file's content when there is one and
    ``keep_existing`` holds or something was published already); :meth:`publish` moves the copy
    onto the final name. Between publications the final name keeps its previous, complete,
    content. :meth:`discard` drops what was not published.
    """

    def __init__(self, path: str | os.PathLike, *, keep_existing: bool = False,
                 fsync: bool = False):
        self.path = Path(path)
        self.fsync = fsync
        self._keep = keep_existing
        self._tmp: str | None = None
        self._file = None

    @property
    def pending(self) -> bool:
        return self._file is not None

    def write(self, data: bytes) -> None:
        if self._file is None:
            path = ensure_parent(self.path)
            tmp = _temp_for(path)
            try:
                if self._keep and path.exists():
                    shutil.copyfile(path, tmp)
                self._file = open(tmp, "ab")
            except BaseException:
                _discard(tmp)
                raise
            self._tmp = tmp
        self._file.write(data)

    def flush(self) -> None:
        if self._file is not None:
            self._file.flush()

    def publish(self) -> None:
        """Move the working copy onto the final name (nothing happens if nothing is pending)."""
        if self._file is None:
            return
        f, tmp = self._file, self._tmp
        self._file = self._tmp = None
        f.close()
        try:
            _commit(tmp, self.path, self.fsync)
        except BaseException:
            _discard(tmp)
            raise
        self._keep = True            # later snapshots go after the published ones

    def discard(self) -> None:
        if self._file is not None:
            self._file.close()
            _discard(self._tmp)
            self._file = self._tmp = None
