"""turnover._atomic: a reader sees the old file or the whole new one."""

from __future__ import annotations

import os
import stat

import pytest

from turnover._atomic import atomic_write


def test_writes_and_replaces(tmp_path):
    path = tmp_path / "out.bin"
    assert atomic_write(path, b"first") == path
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    path.chmod(0o600)
    atomic_write(path, b"second")
    assert path.read_bytes() == b"second"
    assert stat.S_IMODE(path.stat().st_mode) == 0o600  # an existing file keeps its mode
    assert os.listdir(tmp_path) == ["out.bin"]


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "out.bin"
    path.write_bytes(b"old")

    def fail(*args):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        atomic_write(path, b"new")
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["out.bin"]


def test_relative_path_in_the_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    atomic_write("plain.txt", b"x")
    assert (tmp_path / "plain.txt").read_bytes() == b"x"


def test_a_full_disk_leaves_the_previous_file_and_says_so(tmp_path, monkeypatch):
    import errno
    from pathlib import Path

    from turnover._atomic import atomic_write

    target = tmp_path / "observables.nc"
    target.write_bytes(b"previous")

    def full(self, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Path, "write_bytes", full)
    with pytest.raises(OSError, match="disk is full") as e:
        atomic_write(target, b"new contents")
    assert "left as it was" in str(e.value)
    monkeypatch.undo()
    assert target.read_bytes() == b"previous"
    assert [p.name for p in tmp_path.iterdir()] == ["observables.nc"]  # no temp file left
