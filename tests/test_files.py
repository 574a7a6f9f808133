"""aebcheck.files: atomic replacement of regular files only; FIFOs and character
devices are streamed into, links followed, nothing else is ever replaced."""

from __future__ import annotations

import os
import stat
import threading

import pytest

from aebcheck.files import write_atomic, write_file


def test_a_new_path_and_a_regular_file_are_replaced_atomically(tmp_path):
    target = tmp_path / "r.json"
    write_file(target, "one")
    assert target.read_text() == "one"
    target.chmod(0o640)
    inode = target.stat().st_ino
    write_file(target, "two")
    assert target.read_text() == "two" and target.stat().st_ino != inode  # a new file, renamed over
    assert stat.S_IMODE(target.stat().st_mode) == 0o640  # the old file's permissions are kept
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


def test_a_link_is_followed_and_stays_a_link(tmp_path):
    (tmp_path / "real.json").write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to("real.json")
    write_file(link, "new")
    assert link.is_symlink() and os.readlink(link) == "real.json"
    assert (tmp_path / "real.json").read_text() == "new"
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to("created.json")
    write_atomic(dangling, "made")
    assert dangling.is_symlink() and (tmp_path / "created.json").read_text() == "made"


def test_a_fifo_is_streamed_into_and_stays_a_fifo(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    write_file(fifo, "through the pipe\n")
    reader.join(timeout=10)
    assert got == [b"through the pipe\n"]
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


def test_dev_null_stays_a_character_device(tmp_path, dev_null):
    before = os.lstat(dev_null)
    write_file(dev_null, "discarded")
    after = os.lstat(dev_null)
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino and after.st_rdev == before.st_rdev
    link = tmp_path / "link"
    link.symlink_to(dev_null)
    write_file(link, "discarded")
    assert link.is_symlink() and stat.S_ISCHR(os.lstat(dev_null).st_mode)


def test_proc_self_fd_of_a_pipe_is_written_not_replaced():
    read, write = os.pipe()
    try:
        path = f"/proc/self/fd/{write}"
        if not os.path.exists(path):
            pytest.skip("no /proc")
        write_file(path, "to the pipe")
        assert os.read(read, 100) == b"to the pipe"
        assert stat.S_ISFIFO(os.fstat(write).st_mode)
    finally:
        os.close(read)
        os.close(write)


def test_proc_self_fd_of_a_deleted_file_is_written_in_place(tmp_path):
    victim = tmp_path / "gone.json"
    with open(victim, "w+b") as fh:
        victim.unlink()
        path = f"/proc/self/fd/{fh.fileno()}"
        if not os.path.exists(path):
            pytest.skip("no /proc")
        write_file(path, "still reaches the open file")
        fh.seek(0)
        assert fh.read() == b"still reaches the open file"
    assert list(tmp_path.iterdir()) == []  # no file named after the link's target was created


def test_a_directory_or_socket_is_refused_and_untouched(tmp_path):
    folder = tmp_path / "d"
    folder.mkdir()
    with pytest.raises(IsADirectoryError):
        write_file(folder, "x")
    assert folder.is_dir() and list(folder.iterdir()) == []
    import socket

    sock_path = tmp_path / "s"
    with socket.socket(socket.AF_UNIX) as sock:
        sock.bind(str(sock_path))
        with pytest.raises(OSError, match="not a regular file"):
            write_atomic(sock_path, "x")
        assert stat.S_ISSOCK(os.lstat(sock_path).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d", "s"]
