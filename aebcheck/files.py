"""Writing a file so that a reader never sees a half-written one, and nothing but
the file asked for is touched.

* :func:`write_atomic` replaces a regular file (or creates a new path) at once:
  a temporary file in the same directory, fsync, :func:`os.replace`.
* :func:`write_file` is what ``--json FILE`` and ``--btf FILE`` use: atomic for
  a regular file or a new path; a FIFO or a character device (``/dev/null``, a
  terminal, ``/dev/stdout`` or ``/proc/self/fd/1`` on a pipe) is opened and
  written in place (streamed), never replaced.

A symbolic link is followed: the file it points to is written, the link stays.
A directory, a block device or a socket is never written or replaced (OSError).
A whole directory of files (the dossier) is written by :mod:`aebcheck.outdir`.

:func:`read_bounded` reads an input file (a model, a results.json) within a size
bound, and only a regular file.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from pathlib import Path

from aebcheck.errors import FileError


def _stat(path: Path) -> os.stat_result | None:
    """``os.stat`` (through links), None for a path that does not exist."""
    try:
        return os.stat(path)
    except FileNotFoundError:
        return None


def _not_regular(path: Path, st: os.stat_result) -> OSError:
    if stat.S_ISDIR(st.st_mode):
        return IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
    return OSError(errno.EINVAL, "not a regular file (a device, FIFO or socket is never replaced)", str(path))


def write_atomic(path: Path | str, data: bytes | str) -> None:
    """Write ``data`` (text is UTF-8 with ``\\n`` newlines) to ``path`` via a temporary
    file in the same directory, fsync and :func:`os.replace`. The directory must
    exist. A link is followed (its target is replaced); an existing file keeps its
    permissions. Anything but a regular file or a new path raises OSError. On any
    error the temporary file is removed and ``path`` is untouched."""
    path = Path(path)
    if path.is_symlink():
        path = Path(os.path.realpath(path))
    raw = data.encode("utf-8") if isinstance(data, str) else data
    old = _stat(path)
    if old is not None and not stat.S_ISREG(old.st_mode):
        raise _not_regular(path, old)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        if old is not None:
            mode = stat.S_IMODE(old.st_mode)
        else:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask  # mkstemp creates 0600; give the usual mode
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_file(path: Path | str, data: bytes | str) -> None:
    """``data`` into ``path``: streamed into a FIFO or a character device, else
    :func:`write_atomic`. Also streamed: a link to a regular file that no path
    names any more (``/proc/self/fd/1`` of a deleted file), which cannot be
    replaced."""
    path = Path(path)
    st = _stat(path)
    if (st is not None and _streamed(st)) or (
        st is not None
        and stat.S_ISREG(st.st_mode)
        and path.is_symlink()
        and not _same(st, _stat(Path(os.path.realpath(path))))
    ):
        _stream(path, data, st)
    else:
        write_atomic(path, data)


def _streamed(st: os.stat_result) -> bool:
    return stat.S_ISFIFO(st.st_mode) or stat.S_ISCHR(st.st_mode)


def _same(a: os.stat_result, b: os.stat_result | None) -> bool:
    return b is not None and (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino)


def _stream(path: Path, data: bytes | str, seen: os.stat_result) -> None:
    """Open ``path`` (never created: it exists, and is not replaced) and write into
    it; ``seen`` is what :func:`os.stat` found there, which the opened file must be."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    fd = os.open(path, os.O_WRONLY | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0))
    with os.fdopen(fd, "wb") as fh:
        st = os.fstat(fh.fileno())
        if not (_same(seen, st) or (_streamed(st) and _streamed(seen))):
            raise OSError(errno.EAGAIN, "the file changed while it was opened", str(path))
        if stat.S_ISREG(st.st_mode):
            fh.truncate(0)  # a link to an unnamed regular file: write it from the start
        fh.write(raw)
        fh.flush()


class FileRefused(FileError):
    """An input file that :func:`read_bounded` does not read (message: why; an
    operating-system error is its ``__cause__``)."""


def read_bounded(path: Path | str, max_bytes: int, what: str) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` of them.

    A larger file is refused by its size before anything is read (and one that
    grows meanwhile after ``max_bytes + 1`` bytes); a directory, FIFO or device is
    refused unread, since reading one could block forever. ``what`` names the
    expected content in the messages (``"a model"``). Raises :class:`FileRefused`."""
    try:
        st = os.stat(path)
    except FileNotFoundError as exc:  # chained: a caller may show the system's own words
        raise FileRefused("no such file") from exc
    except OSError as exc:
        raise FileRefused(f"cannot read: {exc.strerror or exc}") from exc
    if stat.S_ISDIR(st.st_mode):
        raise FileRefused(f"is a directory, not {what} file")
    if not stat.S_ISREG(st.st_mode):
        raise FileRefused("not a regular file")
    if st.st_size > max_bytes:
        raise FileRefused(f"file too large ({st.st_size} bytes; {what} is at most {max_bytes} bytes)")
    try:
        with open(path, "rb") as fh:
            raw = fh.read(max_bytes + 1)
    except OSError as exc:
        raise FileRefused(f"cannot read: {exc.strerror or exc}") from exc
    if len(raw) > max_bytes:  # grew since stat
        raise FileRefused(f"file too large (more than {max_bytes} bytes)")
    return raw
