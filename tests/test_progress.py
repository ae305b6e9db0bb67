"""Progress bars (tqdm) of ``hrc run`` and ``hrc experiment``: drawn on a terminal, quiet elsewhere.

No test sleeps or reads the clock: the bars are drawn with ``mininterval=0`` into a StringIO
(``disable=False``), or into a stand-in terminal whose ``isatty()`` is true.
"""

from __future__ import annotations

import io
import sys
from pathlib import Path

import pytest

from hrc.orchestrator import experiments
from hrc.orchestrator.cli import ExperimentProgress, RunProgress, main


class _Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def _drawn(text: str) -> list[str]:
    """The bar's successive states as drawn (tqdm redraws a line after ``\\r``)."""
    return [part.strip() for part in text.split("\r") if part.strip()]


def test_the_run_bars_show_the_episodes_and_the_videos_frames():
    out = io.StringIO()
    progress = RunProgress(3, video=True, file=out, disable=False, mininterval=0)
    progress.frame(0.0)
    progress.frame(1 / 30)
    progress.episode_done()
    progress.episode_done()
    drawn = _drawn(out.getvalue())
    assert any("video: 2 frames, 0.03 s simulated" in line for line in drawn), drawn
    assert any(line.startswith("episodes:  67%|") and "2/3" in line for line in drawn), drawn
    assert progress.frames == 2
    progress.close()


def test_one_episode_without_a_video_has_no_bar():
    out = io.StringIO()
    progress = RunProgress(1, video=False, file=out, disable=False, mininterval=0)
    progress.episode_done()
    progress.close()
    assert out.getvalue() == ""


def test_the_experiment_bar_shows_the_stage_and_the_fraction():
    out = io.StringIO()
    progress = ExperimentProgress(file=out, disable=False, mininterval=0)
    progress("pre-training", 0.0)
    progress("pre-training", 0.35)
    progress("cautious: seed 0", 1.25)  # clamped
    progress.close()
    drawn = _drawn(out.getvalue())
    assert any(line.startswith("pre-training:  35%|") for line in drawn), drawn
    assert drawn[-1].startswith("cautious: seed 0: 100%|"), drawn


def test_bars_are_quiet_when_the_file_is_not_a_terminal():
    out = io.StringIO()  # isatty() is false: tqdm's disable=None turns the bar off
    progress = RunProgress(5, video=True, file=out, mininterval=0)
    progress.frame(0.0)
    progress.episode_done()
    progress.close()
    bar = ExperimentProgress(file=out, mininterval=0)
    bar("stage", 0.5)
    bar.close()
    assert out.getvalue() == ""


def _tree(tmp_path: Path) -> Path:
    tree = tmp_path / "wait.yaml"
    tree.write_text("version: 1\nroot:\n  wait: {seconds: 0.1}\n")
    return tree


def test_hrc_run_prints_no_bar_when_stderr_is_not_a_terminal(capsys, tmp_path):
    code = main(["run", str(_tree(tmp_path)), "--episodes", "3"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    assert out.count("episode ") == 3 and "3/3 episodes succeeded" in out


def test_hrc_run_draws_the_episodes_bar_on_a_terminal(capsys, monkeypatch, tmp_path):
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    code = main(["run", str(_tree(tmp_path)), "--episodes", "3"])
    out = capsys.readouterr().out
    assert code == 0
    assert "episodes:   0%|" in terminal.getvalue() and "0/3" in terminal.getvalue()
    assert out.count("episode ") == 3 and "3/3 episodes succeeded" in out  # the lines stay on stdout


def test_hrc_run_quiet_draws_no_bar_even_on_a_terminal(capsys, monkeypatch, tmp_path):
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    code = main(["run", str(_tree(tmp_path)), "--episodes", "3", "--quiet"])
    assert code == 0 and terminal.getvalue() == ""
    assert capsys.readouterr().out.count("\n") == 1  # the summary line alone


PROBE = """
MODEL = "erao"
PROFILES = ("cautious",)
SEEDS = {"quick": 1, "full": 1}


def run(ctx):
    for k in range(4):
        ctx.progress(f"stage {k}", k / 3)
    return {"hyperparameters": {}}


def summary(figures):
    return ["probed"]
"""


@pytest.fixture
def probe_experiment(tmp_path, monkeypatch):
    (tmp_path / "probe_progress_experiment.py").write_text(PROBE)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setitem(experiments.EXPERIMENTS, "probe", "probe_progress_experiment")
    return tmp_path / "out"


def test_hrc_experiment_prints_no_bar_when_stderr_is_not_a_terminal(capsys, probe_experiment):
    code = main(["experiment", "probe", "--out", str(probe_experiment)])
    out, err = capsys.readouterr()
    assert code == 0 and err == "" and "probed" in out


def test_hrc_experiment_draws_its_bar_on_a_terminal(capsys, monkeypatch, probe_experiment):
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    code = main(["experiment", "probe", "--out", str(probe_experiment)])
    assert code == 0 and "probed" in capsys.readouterr().out
    drawn = _drawn(terminal.getvalue())
    assert drawn[0].startswith("0%|") and drawn[-1].startswith("stage 3: 100%|"), drawn
