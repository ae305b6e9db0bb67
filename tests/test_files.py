"""hrc.files: the one safe way to write (atomic, no symlinks or devices replaced, no litter) and
to read the files a user names (a hard byte cap, no devices, FIFOs or /proc)."""

from __future__ import annotations

import errno
import json
import os
import stat
import subprocess
import sys

import pytest
from cli_run import hrc

from hrc import files
from hrc.errors import FileError

TREE = "version: 1\nroot: always_success\n"


def test_an_atomic_write_replaces_the_file_and_leaves_nothing_beside_it(tmp_path):
    target = tmp_path / "r.json"
    target.write_text("old")
    files.write_text(target, "new")
    assert target.read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["r.json"]


def test_dev_null_discards_without_replacing_the_device(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    code, _, err = hrc(capsys, "run", str(tree), "--quiet", "--report", "/dev/null", "--log", "/dev/null")
    assert code == 0, err
    assert stat.S_ISCHR(os.lstat("/dev/null").st_mode)


def test_dash_is_standard_output_for_show(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    code, out, _ = hrc(capsys, "show", str(tree), "--out", "-")
    assert code == 0 and "always_success" in out and not (tmp_path / "-").exists()


def test_a_device_a_directory_or_a_symlink_as_report_is_refused_before_the_run(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    elsewhere = tmp_path / "elsewhere.txt"
    elsewhere.write_text("keep me")
    (tmp_path / "link").symlink_to(elsewhere)
    for target, kind in (
        ("/dev/full", "character device"),
        (str(tmp_path), "directory"),
        (str(tmp_path / "link"), "symlink"),
    ):
        code, out, err = hrc(capsys, "run", str(tree), "--report", target)
        assert code == 2 and f"cannot write {target}: it is a {kind}" in err, err
        assert "episode" not in out  # refused before the run
    assert (tmp_path / "link").is_symlink() and elsewhere.read_text() == "keep me"
    assert stat.S_ISCHR(os.lstat("/dev/full").st_mode)
    code, _, err = hrc(capsys, "run", str(tree), "--report", "")
    assert code == 2 and "--report needs a file name" in err  # the CLI names the option


def test_a_symlink_or_fifo_at_the_target_or_planted_for_the_temporary_file_is_never_followed(
    tmp_path, monkeypatch
):
    victim = tmp_path / "victim"
    victim.write_text("precious")
    target = tmp_path / "p.npz"
    target.symlink_to(victim)
    with pytest.raises(FileError, match="symlink"):
        files.write_bytes(target, b"data")
    target.unlink()
    os.mkfifo(target)
    with pytest.raises(FileError, match="FIFO"):
        files.write_bytes(target, b"data")
    target.unlink()
    # a symlink planted where the temporary file goes: the name is random and created with
    # O_EXCL, so a planted one is never written through; the old fixed '.tmp' name is not used
    (tmp_path / "p.npz.tmp").symlink_to(victim)
    files.write_bytes(target, b"data")
    assert victim.read_text() == "precious" and target.read_bytes() == b"data"
    assert not target.is_symlink()


def test_a_full_disk_keeps_the_old_file_removes_the_temporary_one_and_exits_2(capsys, tmp_path, monkeypatch):
    report = tmp_path / "report.json"
    report.write_text('{"old": true}\n')
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)

    def full(fd, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(files.os, "write", full)
    code, _, err = hrc(capsys, "run", str(tree), "--quiet", "--report", str(report))
    assert code == 2 and "No space left on device" in err and str(tmp_path) in err
    assert json.loads(report.read_text()) == {"old": True}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.json", "t.yaml"]


def test_the_litter_of_a_killed_writer_is_removed_by_the_next_write(tmp_path):
    code = "import os; print(os.getpid())"
    dead = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    pid = int(dead.stdout)  # a process that has exited
    litter = tmp_path / f"{files.TEMP_PREFIX}{pid}.r.json.abc123_x"
    litter.write_text("half")
    alive = tmp_path / f"{files.TEMP_PREFIX}{os.getppid()}.r.json.def456_y"  # a live writer's
    alive.write_text("busy")
    files.write_text(tmp_path / "r.json", "{}")
    assert not litter.exists() and alive.exists()


def test_a_stray_name_like_a_temp_file_breaks_no_write_and_is_left_alone(tmp_path, capsys):
    # planted in a shared folder: a pid past any system's (os.kill raised OverflowError on it),
    # a pid of no digits, names the writer never makes; none of them is the writer's to remove
    strays = [
        f"{files.TEMP_PREFIX}{'9' * 40}.r.json.abc123_x",
        f"{files.TEMP_PREFIX}99999999.r.json.abc123_x",
        f"{files.TEMP_PREFIX}x1.r.json.abc123_x",
        f"{files.TEMP_PREFIX}1.r.json",
        f"{files.TEMP_PREFIX}12.r.json.ABCDEFGH",
        f"{files.TEMP_PREFIX}",
    ]
    for name in strays:
        (tmp_path / name).write_text("someone else's")
    assert files.clean_litter(tmp_path) == []
    files.write_text(tmp_path / "r.json", "{}")
    code, _, err = hrc(capsys, "schema", "--out", str(tmp_path / "schema.json"))
    assert code == 0 and "Traceback" not in err
    assert all((tmp_path / name).read_text() == "someone else's" for name in strays)


def test_the_temp_files_the_writer_makes_are_the_ones_it_cleans(tmp_path):
    made = files.write_temp(tmp_path, b"x", f"{files.TEMP_PREFIX}{os.getpid()}.report.json.")
    assert files._TEMP_NAME.fullmatch(made.name), made.name


def test_a_log_stream_is_written_in_place_like_a_shell_redirection(tmp_path):
    log = tmp_path / "log.jsonl"
    log.write_text("old lines\n")
    with files.open_stream(log) as stream:
        stream.write("new\n")
    assert log.read_text() == "new\n"
    with pytest.raises(FileError, match="Is a directory"):
        files.open_stream(tmp_path)
    os.mkfifo(tmp_path / "fifo")
    with pytest.raises(FileError, match="FIFO nobody reads"):  # non-blocking: refused, no hang
        files.open_stream(tmp_path / "fifo")
