"""Reports that survive: SIGINT, SIGTERM and SIGHUP at any moment of ``hrc run`` (in a tick, in
the per-episode profile save) and of ``hrc experiment`` end with the report written, the started
episode closed in the log and exit 130 / 143 / 129; a failing event log never aborts the task.

No sleeps: each test waits for the run to reach the moment it signals by reading the run's log
from a pipe, or has the run signal itself from inside the profile save."""

from __future__ import annotations

import errno
import io
import json
import os
import re
import select
import signal
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli_run import hrc as hrc_cli
from conftest import fake_site

from hrc import files
from hrc.orchestrator import load_tree_text
from hrc.orchestrator.cli import main
from hrc.orchestrator.cli import run as run_command
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.world import MemoryWorld

REPO = Path(__file__).parents[1]
FOREVER = "version: 1\nroot:\n  repeat: {times: 1000000000, child: always_success}\n"
EXITS = {
    signal.SIGINT: (130, "interrupted"),
    signal.SIGTERM: (143, "terminated"),
    signal.SIGHUP: (129, "hangup"),
}


def log_lines(text: str) -> list[dict]:
    return [json.loads(line) for line in text.splitlines() if line.startswith("{")]


def wait_for_first_line(proc: subprocess.Popen) -> str:
    assert proc.stdout is not None
    ready, _, _ = select.select([proc.stdout], [], [], 120)  # a guard against a hang, not a timing
    assert ready, "the run printed nothing"
    return proc.stdout.readline()


@pytest.mark.parametrize("signum", list(EXITS), ids=lambda s: signal.Signals(s).name)
def test_each_signal_in_a_tick_halts_the_tree_closes_the_episode_and_writes_the_report(tmp_path, signum):
    tree = tmp_path / "forever.yaml"
    tree.write_text(FOREVER)
    report = tmp_path / "r.json"
    args = ["run", str(tree), "--time-limit", "1e9", "--episodes", "3", "--log", "/dev/stdout"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "hrc", *args, "--report", str(report)],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    first = wait_for_first_line(proc)  # the run has started once the log has reached the pipe
    assert '"event":"episode_start"' in first
    proc.send_signal(signum)
    out, err = proc.communicate(timeout=120)
    code, reason = EXITS[signum]
    assert proc.returncode == code, err
    assert "Traceback" not in err
    events = log_lines(first + out)
    assert events[-1]["event"] == "episode_end" and events[-1]["stop_reason"] == reason
    assert [e["event"] for e in events].count("episode_start") == 1  # no episode after the stop
    assert any(e.get("to") == "HALTED" for e in events)  # the running repeat was halted
    data = json.loads(report.read_text())
    assert [e["stop_reason"] for e in data["episodes"]] == [reason]
    assert data["summary"]["interrupted"] is True and data["summary"]["stopped_by"] == reason
    assert f"— {reason}" in out


PLUGIN = '''
import os, signal
from hrc.orchestrator.section import Section
from hrc.policies import Decision, Param, Policy


class SignalOnSave(Policy):
    """Always the first option; sends its process the signals it is given while it is saved."""

    kind = "signal_on_save"
    params = (Param("signals", str, "", "signal numbers, comma-separated"),)

    def __init__(self, rng=None, **config):
        super().__init__(rng, **config)
        self.saves = 0

    def act(self, observation, options):
        return Decision(options[0], tuple(options), dict(observation))

    def learn(self, decision, reward, next_observation=None):
        return {}

    def state(self):
        for signum in self.config["signals"].split(","):
            os.kill(os.getpid(), int(signum))  # the handler runs here, in the middle of the save
        self.saves += 1
        return {"saves": self.saves}

    def load(self, state):
        self.saves = int(state["saves"])


class SignalAtOpen(Section):
    """``signal_at_open: N``: the run sends itself signal N while it is set up."""

    key = "signal_at_open"
    doc = "a signal the run sends itself while it is set up"

    def read(self, value, loc, tree, report):
        return value

    def open(self, value, setup):
        if value:
            os.kill(os.getpid(), int(value))
        return None
'''


def plugin_site(tmp_path: Path) -> Path:
    entry_points = (
        "[hrc_orchestrator.policies]\nsignal_on_save = signal_plugin:SignalOnSave\n"
        "[hrc_orchestrator.sections]\nsignal_at_open = signal_plugin:SignalAtOpen\n"
    )
    return fake_site(tmp_path / "site", "signal-plugin", entry_points, {"signal_plugin.py": PLUGIN})


def run_with_plugin(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "hrc", "run", *args, "--log", "log.jsonl", "--report", "r.json"],
        env={**os.environ, "PYTHONPATH": str(plugin_site(tmp_path))},
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_a_signal_during_the_profile_save_lets_the_save_finish_then_stops_with_the_report(tmp_path):
    signals = [signal.SIGINT, signal.SIGTERM]  # Ctrl-C, then a second signal while stopping
    tree = tmp_path / "learn.yaml"
    tree.write_text(
        "version: 1\nname: learn\npolicies:\n"
        f"  pick: {{kind: signal_on_save, signals: '{','.join(str(int(s)) for s in signals)}'}}\n"
        "root:\n  choose:\n    policy: pick\n    children:\n"
        "      - always_success: {name: a}\n      - always_success: {name: b}\n"
    )
    out = run_with_plugin(tmp_path, str(tree), "--episodes", "3", "--profile-dir", "prof")
    code, reason = EXITS[signals[0]]  # the first signal decides; the second changes nothing
    assert out.returncode == code, out.stderr
    assert "Traceback" not in out.stderr
    report = json.loads((tmp_path / "r.json").read_text())
    # episode 0 had finished by itself; the run stopped after its save, before episode 1
    assert [(e["status"], e["stop_reason"]) for e in report["episodes"]] == [("SUCCESS", "finished")]
    assert report["summary"]["stopped_by"] == reason
    events = log_lines((tmp_path / "log.jsonl").read_text())
    assert events[-1]["event"] == "episode_end" and events[-1]["episode"] == 0
    with np.load(tmp_path / "prof" / "pick.npz", allow_pickle=False) as saved:  # the whole save
        assert json.loads(saved["__plain__"].tobytes()) == {"saves": 1}
    assert sorted(p.name for p in (tmp_path / "prof").iterdir()) == [".hrc-lock", "pick.npz"]  # no litter


def test_a_signal_while_the_run_is_set_up_stops_it_before_its_first_episode_with_a_report(tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(f"version: 1\nsignal_at_open: {int(signal.SIGHUP)}\nroot: always_success\n")
    out = run_with_plugin(tmp_path, str(tree), "--episodes", "2")
    assert out.returncode == 129, out.stderr
    assert "Traceback" not in out.stderr
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["episodes"] == [] and report["summary"]["stopped_by"] == "hangup"
    assert (tmp_path / "log.jsonl").read_text() == ""  # no episode started


def test_a_signal_while_a_tick_is_blocked_on_the_person_at_the_terminal(tmp_path):
    tree = tmp_path / "ask.yaml"
    tree.write_text(
        "version: 1\nblackboard: {parts: [base, roof]}\n"
        'root:\n  request_part: {parts: "{parts}", part: wanted}\n'
    )
    logged = ["--log", str(tmp_path / "log.jsonl"), "--report", str(tmp_path / "r.json")]
    proc = subprocess.Popen(
        [sys.executable, "-m", "hrc", "run", str(tree), "--participant", "interactive", *logged],
        cwd=REPO,
        stdin=subprocess.PIPE,  # open, and nobody types: the tick waits in readline()
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert wait_for_first_line(proc) == "Which part do you want next?\n"
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    assert "Traceback" not in err
    [episode] = json.loads((tmp_path / "r.json").read_text())["episodes"]
    assert episode["stop_reason"] == "terminated"
    events = log_lines((tmp_path / "log.jsonl").read_text())
    assert events[-1]["event"] == "episode_end" and events[-1]["stop_reason"] == "terminated"


EXPERIMENT = """
import sys
from pathlib import Path
from hrc.orchestrator import load_tree_text
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.world import MemoryWorld

MODEL = "erao"
PROFILES = ("cautious",)
SEEDS = {"quick": 1, "full": 1}


def run(ctx):
    tree = load_tree_text(Path(sys.argv[1]).read_text())
    for k in range(2):
        result = Runner(tree, world=MemoryWorld(), time_limit_s=1e9, log=sys.stdout).run(3, k)
        print("the experiment went on after a stopped run", result.stopped_by, flush=True)
    return {"hyperparameters": {}}


def summary(figures):
    return []
"""


def start_experiment(tmp_path: Path, name: str, module: str, *flags: str) -> subprocess.Popen:
    """``hrc experiment NAME --out DIR`` (or ``FLAGS``) of the experiment module ``module`` (its
    text), in a process of its own, on a tree that never ends (``sys.argv[1]`` of the module)."""
    (tmp_path / f"{name}_experiment.py").write_text(module)
    tree = tmp_path / "forever.yaml"
    tree.write_text(FOREVER)
    script = (
        "import sys; sys.path.insert(0, sys.argv[2]); from hrc.orchestrator import experiments;"
        f"experiments.EXPERIMENTS['{name}'] = '{name}_experiment';"
        "from hrc.orchestrator.cli import main;"
        f"sys.exit(main(['experiment', '{name}', *{list(flags or ('--out', str(tmp_path / 'out')))!r}]))"
    )
    return subprocess.Popen(
        [sys.executable, "-c", script, str(tree), str(tmp_path)],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def test_a_signal_in_an_experiment_closes_the_episode_and_stops_the_experiment(tmp_path):
    signum = signal.SIGTERM
    proc = start_experiment(tmp_path, "probe", EXPERIMENT)
    first = wait_for_first_line(proc)
    assert '"event":"episode_start"' in first
    proc.send_signal(signum)
    out, err = proc.communicate(timeout=120)
    code, reason = EXITS[signum]
    assert proc.returncode == code, err
    assert "Traceback" not in err and f"hrc: experiment probe {reason}" in err
    assert "went on" not in out
    events = log_lines(first + out)
    assert events[-1]["event"] == "episode_end" and events[-1]["stop_reason"] == reason


POOLED = """
import os, sys
from pathlib import Path
from hrc.orchestrator import load_tree_text
from hrc.orchestrator.experiments.units import Unit
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.world import MemoryWorld

MODEL = "erao"
PROFILES = ("cautious",)
SEEDS = {"quick": 1, "full": 1}


def forever(path):
    sys.stdout.write(f"worker {os.getpid()}\\n")  # one write: two workers share the pipe
    sys.stdout.flush()
    Runner(load_tree_text(Path(path).read_text()), world=MemoryWorld(), time_limit_s=1e9).run(1, 0)
    return {}


def run(ctx):
    ctx.run_units([Unit("a", forever, (sys.argv[1],)), Unit("b", forever, (sys.argv[1],))])
    return {"hyperparameters": {}}


def summary(figures):
    return []
"""


def test_an_experiment_signalled_on_its_main_pid_stops_its_workers(tmp_path):
    # the workers run trees that never end: before, the experiment waited for them for ever
    proc = start_experiment(tmp_path, "pooled", POOLED)
    first = wait_for_first_line(proc)
    assert first.startswith("worker ")
    proc.send_signal(signal.SIGTERM)  # the main pid only, as `kill PID` does
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 143 and "hrc: experiment pooled terminated (SIGTERM)" in err, err
    assert "Traceback" not in err
    workers = [int(pid) for pid in re.findall(r"worker (\d+)", first + out)]
    assert workers
    for pid in workers:
        with pytest.raises(ProcessLookupError):  # gone, not left running without its parent
            os.kill(pid, 0)


STAGED = """
import sys
from pathlib import Path
import numpy as np
from hrc.orchestrator import load_tree_text
from hrc.orchestrator.experiments.units import Unit
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.world import MemoryWorld

MODEL = "erao"
PROFILES = ("cautious",)
SEEDS = {"quick": 1, "full": 1}


def first(n):
    return {"q": np.arange(n, dtype=np.float32) / 3, "pair": (n, "x")}


def second(path, block):
    print("second unit started", flush=True)
    if Path(block).exists():
        Runner(load_tree_text(Path(path).read_text()), world=MemoryWorld(), time_limit_s=1e9).run(1, 0)
    return {"done": True}


def run(ctx):
    [a] = ctx.run_units([Unit("first", first, (4,), "cautious", 0)], 0.0, 0.5)
    [b] = ctx.run_units([Unit("second", second, (sys.argv[1], str(ctx.out / "block")))], 0.5, 1.0)
    q = {"q_sum": float(a["q"].sum()), "q_dtype": str(a["q"].dtype)}
    return {"hyperparameters": {}, **q, "pair": list(a["pair"]), **b}


def summary(figures):
    return []
"""


def test_a_stopped_experiment_keeps_its_finished_units_and_resume_runs_the_rest(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "block").write_text("")  # the second unit runs for ever until it is gone
    proc = start_experiment(tmp_path, "staged", STAGED, "--out", str(out))
    assert wait_for_first_line(proc) == "second unit started\n"  # the first unit has ended
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143 and "Traceback" not in err, err
    assert f"1 finished unit(s) kept in {out / 'units'}" in err and f"--resume {out}" in err
    assert (out / "units" / "first.json").is_file() and not (out / "units" / "second.json").exists()
    assert not (out / "figures.json").exists()

    (out / "block").unlink()
    proc = start_experiment(tmp_path, "staged", STAGED, "--resume", str(out))
    stdout, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert stdout.count("second unit started") == 1  # the first unit was read back, not run
    figures = json.loads((out / "figures.json").read_text())
    assert figures["q_sum"] == float(np.float32(2.0)) and figures["pair"] == [4, "x"]
    assert figures["q_dtype"] == "float32" and figures["done"] is True
    assert figures["runner"]["units"] == 2 and figures["runner"]["resumed"] == 1


def test_a_signal_before_the_command_has_started_stops_it_with_its_code(capsys):
    # hrc.__main__ records a signal that comes while the CLI is imported: main stops at once
    assert main(["validate", "trees/assembly_demo.yaml"], early=[signal.SIGHUP]) == 129
    assert capsys.readouterr().err == "hrc: hangup (SIGHUP)\n"


def test_the_launcher_catches_a_signal_while_the_cli_is_imported(tmp_path):
    # the signal arrives during the import of hrc.orchestrator.cli (a cold start loads the tree core)
    script = (
        "import builtins, os, signal, sys\n"
        "real = builtins.__import__\n"
        "def hook(name, *args, **kwargs):\n"
        "    if name == 'orchestrator.cli' or name.endswith('orchestrator.cli'):\n"
        "        os.kill(os.getpid(), signal.SIGINT)\n"
        "    return real(name, *args, **kwargs)\n"
        "builtins.__import__ = hook\n"
        "sys.argv = ['hrc', 'validate', 'trees/assembly_demo.yaml']\n"
        "from hrc.__main__ import launch\n"
        "sys.exit(launch())\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=REPO, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 130 and done.stderr == "hrc: interrupted (SIGINT)\n", done.stderr
    assert done.stdout == ""  # it stopped before validating anything


def test_a_second_signal_after_the_run_has_stopped_keeps_the_first_ones_code(tmp_path, monkeypatch, capsys):
    class SignalsTwice(Runner):
        def run(self, episodes: int = 1, seed: int = 0):
            os.kill(os.getpid(), signal.SIGTERM)  # the first: the run stops before its first episode
            return super().run(episodes, seed)

    real_say = run_command.say

    def say_then_signal(line: str) -> None:  # the summary line, after the run's own handling
        real_say(line)
        os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(run_command, "Runner", SignalsTwice)
    monkeypatch.setattr(run_command, "say", say_then_signal)
    tree = tmp_path / "motion.yaml"
    tree.write_text(MOTION)
    assert main(["run", str(tree), "--report", str(tmp_path / "r.json")]) == 143
    assert "Traceback" not in capsys.readouterr().err


class FullDisk(io.StringIO):
    """A log stream on a disk that fills up after ``room`` writes (then every write fails)."""

    def __init__(self, room: int):
        super().__init__()
        self.room = room

    def write(self, text: str) -> int:
        if self.room <= 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        self.room -= 1
        return super().write(text)


MOTION = (
    "version: 1\nroot:\n  sequence:\n    - wait: {seconds: 1.0, name: move}\n"
    "    - always_success: {name: done}\n"
)


def test_a_failing_log_write_never_aborts_the_task_the_run_stops_after_the_episode():
    stream = FullDisk(room=3)  # the episode's start and two status events, then a full disk
    runner = Runner(load_tree_text(MOTION), world=MemoryWorld(0.1), log=stream)
    result = runner.run(episodes=3)
    [episode] = result.episodes  # the task went on to its end; no episode after it
    assert (episode.status, episode.stop_reason, episode.error) == ("SUCCESS", "finished", None)
    assert episode.sim_time_s == 1.0 and episode.outcomes["always_success"]["SUCCESS"] == 1
    assert result.log_error == "OSError: [Errno 28] No space left on device"
    assert result.exit_code == 2 and not result.interrupted
    assert result.report()["summary"]["log_error"] == result.log_error
    assert len(stream.getvalue().splitlines()) == 3


def test_hrc_run_with_a_log_on_a_full_disk_says_so_writes_the_report_and_exits_2(
    tmp_path, monkeypatch, capsys
):
    class FullDiskRunner(Runner):  # the log file the CLI opened, as if on a disk that is full
        def __init__(self, *args, log=None, **kwargs):
            super().__init__(*args, log=FullDisk(room=2), **kwargs)

    monkeypatch.setattr(run_command, "Runner", FullDiskRunner)
    tree = tmp_path / "motion.yaml"
    tree.write_text(MOTION)
    log, report = tmp_path / "events.jsonl", tmp_path / "r.json"
    code = main(["run", str(tree), "--episodes", "2", "--log", str(log), "--report", str(report)])
    err = capsys.readouterr().err
    assert code == 2
    assert f"cannot write the event log {log}: OSError: [Errno 28] No space left on device" in err
    assert "Traceback" not in err
    data = json.loads(report.read_text())
    assert [(e["status"], e["stop_reason"]) for e in data["episodes"]] == [("SUCCESS", "finished")]
    assert "No space left" in data["summary"]["log_error"]


class FillsUp(io.FileIO):
    """A log file on a disk with ``room`` bytes left: the write that crosses it writes part of its
    bytes, as a real one does, and fails; every write after fails."""

    def __init__(self, path, room: int):
        super().__init__(path, "w")
        self.room = room

    def write(self, data) -> int:
        if stat.S_ISCHR(os.fstat(self.fileno()).st_mode):  # sent to /dev/null: no disk to fill
            return super().write(data)
        if self.room <= 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        n = min(len(data), self.room)
        self.room -= n
        super().write(bytes(data[:n]))
        if n < len(data):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return n


def test_a_log_on_a_full_disk_ends_with_a_whole_line_that_replay_reads(tmp_path, capsys):
    path = tmp_path / "events.jsonl"
    raw = FillsUp(path, room=1500)  # the disk fills in the middle of a line of the second episode
    stream = io.TextIOWrapper(io.BufferedWriter(raw, buffer_size=512), encoding="utf-8")
    stream._CHUNK_SIZE = 256  # type: ignore[attr-defined]  # the text layer passes writes on soon
    result = Runner(load_tree_text(MOTION), world=MemoryWorld(0.1), log=stream).run(episodes=3)
    assert result.log_error is not None and "No space left" in result.log_error
    assert files.close_stream(stream) is None  # what it still held goes to /dev/null
    data = path.read_bytes()
    assert 0 < len(data) < 1500 and data.endswith(b"\n")
    assert all(json.loads(line) for line in data.decode().splitlines())
    code, out, err = hrc_cli(capsys, "replay", str(path))
    assert code == 0 and "2 episodes of _string_" in out, err  # the second one cut short


def test_a_buffered_log_that_meets_the_full_disk_at_its_close_ends_with_a_whole_line(tmp_path):
    path = tmp_path / "events.jsonl"
    stream = io.TextIOWrapper(io.BufferedWriter(FillsUp(path, room=1500)), encoding="utf-8")
    result = Runner(load_tree_text(MOTION), world=MemoryWorld(0.1), log=stream).run(episodes=3)
    assert result.log_error is None  # all 2.6 kB were still in the buffers
    assert "No space left" in (files.close_stream(stream) or "")
    data = path.read_bytes()
    assert 0 < len(data) < 1500 and data.endswith(b"\n")


def test_a_log_whose_close_fails_is_a_log_error_too(tmp_path, monkeypatch, capsys):
    class CloseFails(io.StringIO):
        def close(self) -> None:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    # a buffered file flushes at close: a full disk may show only there
    # the stream hrc.files would open for the log
    monkeypatch.setattr(run_command, "open_stream", lambda *args, **kwargs: CloseFails())
    tree = tmp_path / "motion.yaml"
    tree.write_text(MOTION)
    code = main(["run", str(tree), "--log", str(tmp_path / "e.jsonl"), "--report", str(tmp_path / "r.json")])
    err = capsys.readouterr().err
    assert code == 2 and "cannot write the event log" in err and "No space left" in err
    assert json.loads((tmp_path / "r.json").read_text())["summary"]["succeeded"] == 1


def test_a_signal_while_the_report_is_written_lets_it_finish(tmp_path, monkeypatch, capsys):
    class SignalWhenWritten:  # turned into JSON (like a numpy array) as the report is written
        def tolist(self) -> list[int]:
            os.kill(os.getpid(), signal.SIGTERM)  # main() has the handlers installed: no kill
            return [1, 2, 3]

    class ReportSignals(Runner):
        def run(self, episodes: int = 1, seed: int = 0):
            result = super().run(episodes, seed)
            result.episodes[-1].record["probe"] = SignalWhenWritten()
            return result

    monkeypatch.setattr(run_command, "Runner", ReportSignals)
    tree = tmp_path / "motion.yaml"
    tree.write_text(MOTION)
    report = tmp_path / "r.json"
    before = signal.getsignal(signal.SIGTERM)
    code = main(["run", str(tree), "--report", str(report)])
    assert code == 143, capsys.readouterr().err
    data = json.loads(report.read_text())  # the whole report, though the signal came in the middle
    assert data["episodes"][0]["probe"] == [1, 2, 3] and data["summary"]["succeeded"] == 1
    assert signal.getsignal(signal.SIGTERM) is before  # the previous handler is back


def test_an_experiments_file_write_finishes_before_a_signal_stops_the_experiment(tmp_path, monkeypatch):
    import signal as signals

    from hrc.orchestrator import experiments
    from hrc.orchestrator.stopping import STOP, Stopped

    real = experiments.write_bytes

    def signalled_mid_write(path, data, **kwargs):
        STOP._handler(signals.SIGTERM, None)  # as the handler does when SIGTERM arrives now
        real(path, data, **kwargs)

    monkeypatch.setattr(experiments, "write_bytes", signalled_mid_write)
    fig, ax = experiments.figure(2, 2)
    ax.plot([0, 1], [0, 1])
    try:
        with pytest.raises(Stopped, match="terminated"), STOP.interruptible():  # experiments run immediate
            experiments.save_figure(fig, tmp_path / "plot.png")
    finally:
        STOP.requested = None
    assert (tmp_path / "plot.png").read_bytes().startswith(b"\x89PNG")  # written whole, then stopped
