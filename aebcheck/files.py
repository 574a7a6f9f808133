"""Writing files so that a reader never sees a half-written one, and reading
input files within a size bound."""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path


def write_atomic(path: Path | str, data: bytes | str) -> None:
    """Write ``data`` (text is UTF-8 with ``\\n`` newlines) to ``path`` via a temporary
    file in the same directory, fsync and :func:`os.replace`. The directory must
    exist. On any error the temporary file is removed and ``path`` is untouched."""
    path = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class FileRefused(ValueError):
    """An input file that :func:`read_bounded` does not read (message: why)."""


def read_bounded(path: Path | str, max_bytes: int, what: str) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` of them.

    A larger file is refused by its size before anything is read (and one that
    grows meanwhile after ``max_bytes + 1`` bytes); a directory, FIFO or device is
    refused unread, since reading one could block forever. ``what`` names the
    expected content in the messages (``"a model"``). Raises :class:`FileRefused`."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise FileRefused("no such file") from None
    except OSError as exc:
        raise FileRefused(f"cannot read: {exc.strerror or exc}") from None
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
        raise FileRefused(f"cannot read: {exc.strerror or exc}") from None
    if len(raw) > max_bytes:  # grew since stat
        raise FileRefused(f"file too large (more than {max_bytes} bytes)")
    return raw
