"""Profile folders: one run at a time (a second fails at once, naming the other's pid), a run's
policies saved all together or not at all (even under kill -9), checked writable before episode 1."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
import textwrap

import pytest

from hrc import files
from hrc.errors import FileError
from hrc.orchestrator.cli import main
from hrc.policies.profile import COMMIT_NAME, LOCK_NAME, STAGE_PREFIX, ProfileFolder

TREE = """\
version: 1
name: learn
policies:
  pick: {kind: fixed, option: right}
root:
  sequence:
    - choose:
        policy: pick
        decision: chosen
        children:
          - set: {name: left, key: went, value: left}
          - set: {name: right, key: went, value: right}
    - reward: {value: 1.0}
"""


def _contents(folder, names=("a.npz", "b.npz")):
    return {(folder / n).read_bytes() for n in names}


def _litter(folder):
    ours = (STAGE_PREFIX, files.TEMP_PREFIX, COMMIT_NAME)
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(ours))


def test_a_second_run_on_a_locked_folder_fails_at_once_naming_the_folder_and_the_pid(tmp_path, capsys):
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    profile = tmp_path / "P"
    assert main(["run", str(tree), "--quiet", "--profile-dir", str(profile)]) == 0
    before = (profile / "pick.npz").read_bytes()
    holder = subprocess.Popen(  # another run, holding the folder until its stdin closes
        [
            sys.executable,
            "-c",
            textwrap.dedent(f"""
            import sys
            from hrc.policies.profile import ProfileFolder
            p = ProfileFolder({str(profile)!r}); p.lock(); print("locked", flush=True); sys.stdin.read()
        """),
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline() == "locked\n"
        capsys.readouterr()
        code = main(["run", str(tree), "--profile-dir", str(profile)])
        out, err = capsys.readouterr()
        assert code == 2 and "episode" not in out
        assert f"profile folder {profile}: in use by another run (pid {holder.pid})" in err
        assert (profile / "pick.npz").read_bytes() == before  # nothing of the refused run
    finally:
        holder.communicate("")
    assert main(["run", str(tree), "--quiet", "--profile-dir", str(profile)]) == 0  # free again


def test_the_lock_is_released_at_the_end_of_a_run_and_after_a_bad_profile(tmp_path):
    folder = ProfileFolder(tmp_path)
    folder.lock()
    with pytest.raises(FileError, match="in use by another run"):
        ProfileFolder(tmp_path).lock()  # another open file description: refused in-process too
    folder.release()
    ProfileFolder(tmp_path).lock()  # and dropped by the garbage collector with its owner
    ProfileFolder(tmp_path).lock()
    assert (tmp_path / LOCK_NAME).is_file()


def test_a_profile_folder_that_cannot_be_written_is_refused_before_episode_1(tmp_path, capsys):
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    (tmp_path / "file").write_text("x")
    for folder, why in (
        (tmp_path / "file", "exists and is not a folder"),
        (tmp_path / "file" / "sub", "cannot be created (Not a directory)"),
    ):
        code = main(["run", str(tree), "--profile-dir", str(folder)])
        out, err = capsys.readouterr()
        assert code == 2 and f"profile folder {folder}: {why}" in err and "episode" not in out, err


def test_a_full_disk_during_a_save_keeps_the_previous_set_and_leaves_no_litter(tmp_path, monkeypatch):
    folder = ProfileFolder(tmp_path)
    folder.lock()
    folder.save({"a.npz": b"one", "b.npz": b"one"})
    calls, real_write = [], os.write

    def full(fd, data):
        calls.append(fd)
        if len(calls) == 2:  # the second file of the set
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(fd, data)

    monkeypatch.setattr(files.os, "write", full)
    with pytest.raises(FileError, match="No space left on device"):
        folder.save({"a.npz": b"two", "b.npz": b"two"})
    monkeypatch.undo()
    assert _contents(tmp_path) == {b"one"} and _litter(tmp_path) == []


def test_a_symlink_where_a_policy_file_goes_is_refused_and_left_alone(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("precious")
    profile = tmp_path / "P"
    profile.mkdir()
    (profile / "a.npz").symlink_to(victim)
    (profile / f"{STAGE_PREFIX}a.npz.planted").symlink_to(victim)  # removed as litter, not followed
    folder = ProfileFolder(profile)
    folder.lock()
    with pytest.raises(FileError, match="symlink"):
        folder.save({"a.npz": b"x"})
    assert victim.read_text() == "precious" and (profile / "a.npz").is_symlink()
    assert _litter(profile) == []


def test_profile_report_and_log_all_on_a_full_disk_are_each_reported(tmp_path, capsys, monkeypatch):
    import io

    from hrc.orchestrator import cli

    class FullLog(io.StringIO):
        def write(self, text: str) -> int:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def full(fd, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(cli, "open_stream", lambda *args, **kwargs: FullLog())
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    profile, report = tmp_path / "P", tmp_path / "r.json"
    assert main(["run", str(tree), "--quiet", "--profile-dir", str(profile)]) == 0
    before = (profile / "pick.npz").read_bytes()
    monkeypatch.setattr(files.os, "write", full)  # the profile's and the report's writes
    capsys.readouterr()
    argv = ["run", str(tree), "--quiet", "--episodes", "3", "--profile-dir", str(profile)]
    code = main([*argv, "--log", str(tmp_path / "e.jsonl"), "--report", str(report)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert "cannot write the event log" in err and "is complete" not in err  # the log ...
    assert f"cannot write in {profile}: No space left on device; the run stopped" in err  # the profile ...
    assert f"cannot write in {tmp_path}: No space left on device" in err  # ... and the report
    monkeypatch.undo()
    assert (profile / "pick.npz").read_bytes() == before and not report.exists()
    # with only the profile on the full disk, the report says which outputs are incomplete
    monkeypatch.setattr(cli, "Runner", _SaveFails)
    assert main([*argv, "--report", str(report)]) == 2
    summary = json.loads(report.read_text())["summary"]
    assert summary["incomplete_outputs"] == ["profile"] and "No space left" in summary["save_error"]
    assert summary["episodes"] == 1  # the run stopped after the episode whose save failed


class _SaveFails:
    """A Runner whose every policy save meets a full disk (the report's write does not)."""

    def __new__(cls, *args, **kwargs):
        from hrc.orchestrator.runner import Runner

        runner = Runner(*args, **kwargs)
        for session in runner.sessions:
            real = session.end_episode

            def end_episode(context, real=real):
                real(context)
                raise FileError("cannot write in P: No space left on device")

            session.end_episode = end_episode  # type: ignore[method-assign]
        return runner


def test_a_symlinked_policy_state_is_refused_as_a_symlink_not_read_as_a_bad_zip(tmp_path):
    from hrc.policies.erao import EraoLayer
    from hrc.policies.store import PolicyStateError, load_state, save_state

    real = tmp_path / "real.npz"
    save_state(real, EraoLayer(layer="high"))
    link = tmp_path / "adjustment.npz"
    link.symlink_to(real)  # a good state behind it: the link, not the content, is refused
    with pytest.raises(PolicyStateError, match="it is a symlink, not a regular file; refused"):
        load_state(link, EraoLayer(layer="high"))
    load_state(real, EraoLayer(layer="high"))  # the file itself reads


KILLER = """\
import os, signal, sys
from hrc.policies.profile import ProfileFolder
folder = ProfileFolder(sys.argv[1]); folder.lock()
folder.save({"a.npz": b"episode 1", "b.npz": b"episode 1"})
calls, kill_at = [0], int(sys.argv[2])
def hooked(real):
    def call(*args, **kwargs):
        calls[0] += 1
        if calls[0] == kill_at:
            os.kill(os.getpid(), signal.SIGKILL)
        return real(*args, **kwargs)
    return call
for name in ("fsync", "replace", "unlink"):  # each step that changes what is on disk
    setattr(os, name, hooked(getattr(os, name)))
folder.save({"a.npz": b"episode 2", "b.npz": b"episode 2"})
"""


def test_kill_9_at_any_point_of_a_save_leaves_one_episode_s_set_and_the_next_run_cleans_up(tmp_path):
    seen = set()
    for kill_at in range(1, 60):
        profile = tmp_path / f"k{kill_at}"
        done = subprocess.run([sys.executable, "-c", KILLER, str(profile), str(kill_at)])
        if done.returncode == 0:  # the save completed before the kill_at-th call
            break
        assert done.returncode == -9
        folder = ProfileFolder(profile)
        folder.lock()  # completes a committed save, removes an uncommitted one's files
        state = _contents(profile)
        assert len(state) == 1, f"mixed set after a kill at call {kill_at}: {state}"
        assert _litter(profile) == []
        seen |= state
        folder.save({"a.npz": b"episode 3", "b.npz": b"episode 3"})
        assert _contents(profile) == {b"episode 3"} and _litter(profile) == []
    else:
        pytest.fail("the save never completed")
    assert kill_at > 8 and seen == {b"episode 1", b"episode 2"}  # killed both before and after the commit


def test_a_full_disk_at_the_end_of_episode_1_exits_2_keeps_the_profile_and_frees_the_folder(
    tmp_path, capsys, monkeypatch
):
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    profile = tmp_path / "P"
    assert main(["run", str(tree), "--quiet", "--profile-dir", str(profile)]) == 0
    before = (profile / "pick.npz").read_bytes()

    def full(fd, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(files.os, "write", full)
    capsys.readouterr()
    code = main(["run", str(tree), "--quiet", "--profile-dir", str(profile)])
    assert code == 2 and f"cannot write in {profile}: No space left on device" in capsys.readouterr().err
    monkeypatch.undo()
    assert (profile / "pick.npz").read_bytes() == before and _litter(profile) == []
    assert main(["run", str(tree), "--quiet", "--profile-dir", str(profile)]) == 0  # the lock was let go
