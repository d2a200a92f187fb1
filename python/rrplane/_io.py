"""Atomic file writes: every file rrplane's command line and report write goes through here.

A file is written to a temporary file beside its target (same directory, so the same file
system) and renamed into place only once it is complete and flushed to disk. A failure on the
way (full disk, a write error, an exception, Ctrl-C) removes the temporary file and leaves the
target as it was: there is never a truncated output that a reader would take for a result.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

__all__ = ["atomic_open", "atomic_path", "probe_writable", "write_text"]


def _final_mode(target: Path) -> int:
    """Permissions of the written file: the old file's, else what ``open`` would give."""
    try:
        return stat.S_IMODE(target.stat().st_mode)
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def _in_place(target: Path) -> bool:
    """True for an existing target that is not a regular file (``/dev/null``, a FIFO, a
    terminal): it is written in place, never replaced by a rename."""
    try:
        mode = target.stat().st_mode
    except FileNotFoundError:
        return False
    return not stat.S_ISREG(mode) and not stat.S_ISDIR(mode)


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path beside ``target`` (with the same suffix, so writers that go by the
    suffix pick the same format) that is renamed to ``target`` when the block succeeds and
    removed when it fails.

    A symbolic link is followed (its target file is replaced); a target that exists and is not
    a regular file (a device, a FIFO) is yielded as it is and written in place.
    """
    path = Path(target)
    if path.is_symlink():
        path = Path(os.path.realpath(path))
    if _in_place(path):
        yield path
        return
    if path.is_dir():
        raise IsADirectoryError(21, "is a directory", str(path))
    mode = _final_mode(path)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        with open(tmp, "rb+") as f:  # the data reach the disk before the name does
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(exc, OSError) and exc.errno is not None and (
                exc.filename is None or exc.filename == str(tmp)):
            # name the file the user asked for, not the temporary one
            raise OSError(exc.errno, exc.strerror or str(exc), str(target)) from exc
        raise


@contextlib.contextmanager
def atomic_open(target: str | os.PathLike[str], mode: str = "w", **kwargs: Any) -> Iterator[IO]:
    """``open(target, mode, **kwargs)``, written atomically (see :func:`atomic_path`)."""
    if not mode.startswith("w"):
        raise ValueError(f"atomic_open: mode {mode!r} does not write a new file")
    with atomic_path(target) as tmp, open(tmp, mode, **kwargs) as f:
        yield f


def write_text(target: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> None:
    """``Path(target).write_text(text)``, written atomically."""
    with atomic_open(target, "w", encoding=encoding) as f:
        f.write(text)


def probe_writable(target: str | os.PathLike[str]) -> None:
    """Raise the OSError that writing ``target`` would raise for want of permission or of a
    directory, before any work is done: creates and removes a temporary file beside it."""
    path = Path(target)
    if _in_place(path):
        return
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".probe")
    os.close(fd)
    os.unlink(name)
