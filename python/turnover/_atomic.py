"""Atomic file writes (architecture.md, Contracts: writes are atomic, temp file + rename)."""

from __future__ import annotations

import contextlib
import errno
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path


def atomic_write(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write `data` to `path` so that a reader sees the old file or the whole new one.

    The bytes go to a temporary file in the same directory, are fsynced, and the file is renamed
    over `path` with `os.replace`; the directory is fsynced too, so the rename survives a crash.
    """
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path next to `path` for a writer that wants a file name (netCDF, GSD).

    The body writes the file at the yielded path; on normal exit it is fsynced and renamed
    over `path` (a reader sees the old file or the whole new one), on an exception it is
    removed and `path` is left as it was. A full disk raises an OSError that says so.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    try:
        mode = path.stat().st_mode & 0o777
    except FileNotFoundError:
        mode = 0o644  # mkstemp's 0o600 would make outputs private to the writer
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        yield Path(tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fchmod(fd, mode)
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException as e:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if isinstance(e, OSError) and e.errno in (errno.ENOSPC, errno.EDQUOT):
            kept = "is left as it was" if path.exists() else "was not written"
            raise OSError(
                e.errno, f"{path}: the disk is full ({e.strerror}); the file {kept}"
            ) from e
        raise
    _fsync_dir(directory)


def _fsync_dir(directory: Path) -> None:
    # Not every platform or file system lets a directory be opened or fsynced; the rename is
    # done either way, this only makes it durable where it can be.
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
