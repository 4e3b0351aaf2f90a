"""Atomic file writes: a reader (ParaView, OVITO, a script watching the directory) never sees a
half-written file under its final name.

Every output file of jkrdem is written here: the data goes to a temporary file in the same
directory (``.<name>.<random>.tmp``, so the final rename never crosses a file system), is
optionally fsync'ed, and is then moved onto the final name with :func:`os.replace`, which
replaces an existing file in one step on POSIX and Windows. Missing parent directories are
created. On an error the temporary file is removed and the old file (if any) stays as it was.

:class:`AtomicAppender` builds a growing file (a LAMMPS dump with every snapshot in one file)
the same way: snapshots are appended to a working copy, and :meth:`AtomicAppender.publish`
moves the copy onto the final name, so the final name only ever holds whole snapshots; a
failed append (a full disk) is cut off again, so what is published stays whole snapshots.

Errors are :class:`OSError` carrying the final name (not the temporary one). A temporary file
is locked (``flock``) while its writer uses it; :func:`sweep_stale` removes the unlocked, old
ones that a killed run left behind (``WritePolicy.prepare`` calls it once per folder).
"""
from __future__ import annotations

import os
import re
import shutil
import stat
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

try:
    import fcntl
except ImportError:        # Windows: no locks; stale files are told by their age alone
    fcntl = None

# mkstemp's random part is 8 of [a-z0-9_]; restart.py's is 8 hex digits
_TEMP_NAME = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.tmp$")
STALE_SECONDS = 60.0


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


def _failed(exc: OSError, path: Path) -> OSError:
    """The error under the final name (a temporary name means nothing to the user)."""
    if exc.errno is None:
        return exc
    return OSError(exc.errno, exc.strerror, os.fspath(path))


def _lock(fd: int) -> None:
    # held while the temporary file is in use, released by the kernel when the process dies:
    # how sweep_stale tells a live writer's file from a killed run's
    if fcntl is not None:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)


def _temp_for(path: Path) -> tuple[int, str]:
    """A new temporary file beside ``path``: (locked descriptor, name)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        os.chmod(tmp, _MODE)
        _lock(fd)
    except BaseException:
        os.close(fd)
        _discard(tmp)
        raise
    return fd, tmp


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
    except OSError:
        pass


def sweep_stale(folder: str | os.PathLike, min_age: float = STALE_SECONDS) -> list[str]:
    """Remove the temporary files (``.<name>.<8 characters>.tmp``) that runs killed before
    publishing left in ``folder``: those not locked by a live writer and untouched for
    ``min_age`` seconds (the age spares a writer that does not lock, such as restart.py, in
    the middle of its write). Returns the names removed; errors are ignored."""
    removed = []
    now = time.time()
    try:
        names = [n for n in os.listdir(folder) if _TEMP_NAME.match(n)]
    except OSError:
        return removed
    for name in names:
        full = os.path.join(folder, name)
        try:
            fd = os.open(full, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
        except OSError:
            continue
        try:
            st = os.fstat(fd)
            if not stat.S_ISREG(st.st_mode) or now - st.st_mtime < min_age:
                continue
            _lock(fd)
            os.unlink(full)
            removed.append(name)
        except OSError:          # locked: a live writer's
            continue
        finally:
            os.close(fd)
    return removed


@contextmanager
def _atomic(path: str | os.PathLike, fsync: bool) -> Iterator[tuple[int, str]]:
    """(descriptor, name) of a temporary file that replaces ``path`` when the block ends
    without an error; on any error (the rename included) it is removed."""
    path = Path(path)
    try:
        ensure_parent(path)
        fd, tmp = _temp_for(path)
    except OSError as exc:
        raise _failed(exc, path) from exc
    try:
        yield fd, tmp
        if fcntl is None:            # Windows renames no open file
            os.close(fd)
            fd = None
        _commit(tmp, path, fsync)
    except OSError as exc:
        _discard(tmp)
        raise _failed(exc, path) from exc
    except BaseException:
        _discard(tmp)
        raise
    finally:
        if fd is not None:
            os.close(fd)


@contextmanager
def atomic_path(path: str | os.PathLike, *, fsync: bool = False) -> Iterator[str]:
    """Yield the name of a temporary file next to ``path``; whatever the caller (or a library
    such as meshio) writes there replaces ``path`` when the block ends without an error."""
    with _atomic(path, fsync) as (_, tmp):
        yield tmp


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
    with _atomic(path, fsync) as (fd, _):
        _write_all(fd, data)
    return Path(path)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view.nbytes:
        view = view[os.write(fd, view):]


def append_bytes(path: str | os.PathLike, data: bytes) -> None:
    """Append ``data`` to ``path`` whole or not at all: a failed write (a full disk) cuts the
    file back to its length before (an append cannot be published by a rename)."""
    path = Path(path)
    try:
        ensure_parent(path)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o666)
    except OSError as exc:
        raise _failed(exc, path) from exc
    try:
        size = os.fstat(fd).st_size
        try:
            _write_all(fd, data)
        except OSError as exc:
            try:
                os.ftruncate(fd, size)
            except OSError:
                pass
            raise _failed(exc, path) from exc
    finally:
        os.close(fd)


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
        self._fd: int | None = None
        self._size = 0                # bytes of whole batches in the working copy
        self._new = False             # a whole batch was added to it

    @property
    def pending(self) -> bool:
        return self._fd is not None

    def write(self, data: bytes) -> None:
        """Append one batch, whole or not at all: a failed write (a full disk) leaves the
        working copy as it was before, so :meth:`publish` still publishes whole batches."""
        if self._fd is None:
            path = self.path
            try:
                ensure_parent(path)
                fd, tmp = _temp_for(path)
            except OSError as exc:
                raise _failed(exc, path) from exc
            try:
                if self._keep and path.exists():
                    shutil.copyfile(path, tmp)
                self._size = os.lseek(fd, 0, os.SEEK_END)
            except OSError as exc:
                os.close(fd)
                _discard(tmp)
                raise _failed(exc, path) from exc
            self._fd, self._tmp, self._new = fd, tmp, False
        try:
            os.lseek(self._fd, self._size, os.SEEK_SET)
            _write_all(self._fd, data)
        except OSError as exc:
            try:
                os.ftruncate(self._fd, self._size)
            except OSError:
                pass
            raise _failed(exc, self.path) from exc
        self._size += len(data)
        self._new = True

    def flush(self) -> None:
        """Writes go to the file at once (no buffer): nothing to do, kept for callers."""

    def publish(self) -> None:
        """Move the working copy onto the final name (nothing happens if nothing is pending).
        If that fails, or no batch reached the copy whole, the copy is removed and the final
        name keeps what it had."""
        if self._fd is None:
            return
        if not self._new:
            self.discard()
            return
        fd, tmp = self._fd, self._tmp
        self._fd = self._tmp = None
        try:
            os.ftruncate(fd, self._size)      # in case a failed write left a tail behind
            if fcntl is None:                 # Windows renames no open file
                os.close(fd)
                fd = None
            _commit(tmp, self.path, self.fsync)
        except OSError as exc:
            _discard(tmp)
            raise _failed(exc, self.path) from exc
        except BaseException:
            _discard(tmp)
            raise
        finally:
            if fd is not None:
                os.close(fd)
        self._keep = True            # later snapshots go after the published ones

    def discard(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            _discard(self._tmp)
            self._fd = self._tmp = None
