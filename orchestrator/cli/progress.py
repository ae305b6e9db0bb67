"""The progress bars of ``hrc`` on stderr (tqdm): :class:`RunProgress` for ``hrc run``,
:class:`ExperimentProgress` for ``hrc experiment`` and ``hrc sweep``. Each draws only when its
file is a terminal (tqdm's ``disable=None``), so logs, pipes and CI output get none of it."""

from __future__ import annotations

import sys
from typing import Any

from tqdm import tqdm

from . import common


class RunProgress:
    """The bars of ``hrc run`` on stderr (tqdm): the episodes done, with several, and the video's
    frames and simulated seconds, with ``--video``. A bar draws only when its file is a terminal
    (tqdm's ``disable=None``), so logs, pipes and CI output get none of it; ``options`` go to
    tqdm (a test gives ``file=io.StringIO(), disable=False``)::

        progress = RunProgress(episodes=3, video=True)
        progress.frame(0.033)                 # after each video frame: its simulated time
        progress.say("episode 0: SUCCESS ...")  # a line on stdout, above the bars
        progress.episode_done()
        progress.close()
    """

    def __init__(self, episodes: int, video: bool, **options: Any):
        common: dict[str, Any] = {"file": sys.stderr, "disable": None, "leave": False, "dynamic_ncols": True}
        common.update(options)
        self.frames = 0
        self.episodes = (
            tqdm(total=episodes, desc="episodes", unit=" episodes", **common) if episodes > 1 else None
        )
        self.video = (
            tqdm(
                desc="video",
                unit=" frames",
                bar_format="{desc}: {n_fmt}{unit}{postfix} [{elapsed}, {rate_fmt}]",
                **common,
            )
            if video
            else None
        )

    def frame(self, time_s: float) -> None:
        """A video frame of simulated time ``time_s`` was rendered."""
        self.frames += 1
        if self.video is not None:
            self.video.set_postfix_str(f"{time_s:.2f} s simulated", refresh=False)
            self.video.update(1)

    def episode_done(self) -> None:
        if self.episodes is not None:
            self.episodes.update(1)

    def say(self, line: str) -> None:
        """Print a line on stdout, the bars cleared first and drawn again below it."""
        with tqdm.external_write_mode(file=sys.stdout):
            common.say(line)

    def close(self) -> None:
        for bar in (self.video, self.episodes):
            if bar is not None:
                bar.close()


class ExperimentProgress:
    """The bar of ``hrc experiment`` on stderr (tqdm), fed the experiment's ``progress(stage,
    fraction)`` calls: ``pre-training:  35%|███▌      | [00:10<00:19]``. Quiet when stderr is not a
    terminal; ``options`` go to tqdm::

        progress = ExperimentProgress()
        run_experiment("erao", out, progress=progress)
        progress.close()
    """

    STEPS = 1000  # the bar's resolution: a fraction is rounded to a thousandth

    def __init__(self, **options: Any):
        settings: dict[str, Any] = {
            "file": sys.stderr,
            "disable": None,
            "leave": True,
            "dynamic_ncols": True,
            "bar_format": "{l_bar}{bar}| [{elapsed}<{remaining}]",
        }
        settings.update(options)
        self.bar = tqdm(total=self.STEPS, **settings)
        self.stage, self.done = "", 0  # kept here: a disabled tqdm keeps no description

    def __call__(self, stage: str, fraction: float) -> None:
        if stage != self.stage:
            self.stage = stage
            self.bar.set_description_str(stage, refresh=False)
        done = round(self.STEPS * max(0.0, min(1.0, fraction)))
        self.bar.update(done - self.done)
        self.done = done

    def close(self) -> None:
        self.bar.close()
