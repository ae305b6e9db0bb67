"""What a frame of ``hrc run --video`` costs: milliseconds a 640x480 frame, drawn, read back and encoded.

The frames are the states of one episode of ``pick_and_handover`` in ``workcell_demo`` (seed 0,
recorded once at 30 frames per simulated second), replayed into the real
:class:`~hrc.scenes.video.VideoRecorder` — the same renderer, the same ffmpeg pipe — without the
physics in between, so that a figure is the video's cost alone::

    python benchmarks/run.py --json bench.json --only video      # the figures below
    python benchmarks/video.py --sweep                           # a table over the render settings
    python benchmarks/video.py --sweep --frames 12 --rounds 3    # a shorter, noisier table

Figures (milliseconds a frame, medians over rounds; see benchmarks/README.md):

- ``video_ms_per_frame``: the default settings (640x480, ``--video-quality default``,
  libx264 ``veryfast``), wall time from the first frame to the closed file, per frame;
- ``video_ms_scene``, ``video_ms_draw``, ``video_ms_read``, ``video_ms_encode``: its stages
  (:class:`~hrc.scenes.video.StageTimes`);
- ``video_ms_per_frame_fast``, ``video_ms_per_frame_high``: the other two qualities;
- ``video_setup_ms``: making the GL context and starting ffmpeg, once per video.

The machine's speed drifts (on a shared 2-core VM by a quarter from one second to the next, and
by half while other work runs), so settings are recorded in alternation, in short recordings
round after round, and each figure is the median of its rounds (the sweep also shows the best).
"""

from __future__ import annotations

import hrc  # noqa: F401  # first: it chooses MUJOCO_GL (EGL without a display), read when mujoco loads

# isort: split
import argparse
import queue
import statistics
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from hrc.orchestrator import load_tree, run
from hrc.scenes.video import RenderQuality, VideoRecorder, VideoSettings
from hrc.scenes.world import MujocoWorld

_STATE = mujoco.mjtState.mjSTATE_INTEGRATION  # time, positions, velocities, mocap, welds


class _StateTape:
    """Stands in for a world's recorder: keeps the state at each frame time of an episode."""

    def __init__(self, world: MujocoWorld, fps: int):
        self.world, self.period, self.next_time = world, 1.0 / fps, 0.0
        self.states: list[np.ndarray] = []

    def capture(self, world: MujocoWorld) -> None:
        if world.time_s + 1e-9 >= self.next_time:
            m, d = world.model, world.data
            state = np.empty(mujoco.mj_stateSize(m, _STATE))
            mujoco.mj_getState(m, d, state, _STATE)
            self.states.append(state)
            self.next_time += self.period

    def close(self) -> None:
        pass


def episode_states(fps: int = 30) -> tuple[MujocoWorld, list[np.ndarray]]:
    """The world and the states of one episode of pick_and_handover (seed 0), one per frame."""
    world = MujocoWorld("workcell_demo")
    tape = _StateTape(world, fps)
    world.recorder = tape  # type: ignore[assignment]  # the world calls capture() each period
    result = run(load_tree("pick_and_handover"), world=world, seed=0)
    world.recorder = None
    if not result.ok:
        raise RuntimeError(f"pick_and_handover failed in the benchmark: {result.report()['summary']}")
    return world, tape.states


class _ThreadedWriter:
    """imageio's writer fed from a thread (a queue of 4 frames): does the pipe to ffmpeg, when it
    is full, hold up the renderer? (the sweep's ``writer thread`` row)."""

    def __init__(self, writer: Any):
        self.writer, self.frames = writer, queue.Queue[np.ndarray | None](maxsize=4)
        self.thread = threading.Thread(target=self._write, daemon=True)
        self.thread.start()

    def _write(self) -> None:
        while (frame := self.frames.get()) is not None:
            self.writer.append_data(frame)

    def append_data(self, frame: np.ndarray) -> None:
        self.frames.put(frame.copy())  # the renderer overwrites its pixels with the next frame

    def close(self) -> None:
        self.frames.put(None)
        self.thread.join()
        self.writer.close()


@dataclass(frozen=True)
class Setting:
    """One row of the sweep: a name and the video settings it records with."""

    name: str
    settings: VideoSettings
    threaded: bool = False


#: The first frames of a video are slower (llvmpipe compiles the shaders a context needs as it
#: first draws with them): they count to the setup, not to the steady cost of a frame.
WARM_FRAMES = 5


@dataclass
class Measured:
    """One recording of a setting: milliseconds a frame after the first :data:`WARM_FRAMES`, per
    stage and in all; the milliseconds of the rest (the recorder's start, those first frames
    beyond the steady cost, closing the file); the file's kilobytes a frame."""

    total_ms: float
    stages_ms: dict[str, float]
    setup_ms: float
    kb_per_frame: float


def record(world: MujocoWorld, states: list[np.ndarray], setting: Setting, out: Path) -> Measured:
    """Replay ``states`` (more than :data:`WARM_FRAMES`) into a :class:`VideoRecorder` of
    ``setting`` writing ``out``."""
    m, d = world.model, world.data
    start = time.perf_counter()
    recorder = VideoRecorder(world, out, setting.settings, camera="overview")
    if setting.threaded:
        recorder.writer = _ThreadedWriter(recorder.writer)  # type: ignore[assignment]  # the same two methods
    other = time.perf_counter() - start
    warm: dict[str, float] = {}
    steady = 0.0
    try:
        for i, state in enumerate(states):
            if i == WARM_FRAMES:
                warm = dict(recorder.times.seconds)
            mujoco.mj_setState(m, d, state, _STATE)
            mujoco.mj_forward(m, d)  # outside the timing: the run has done it already
            start = time.perf_counter()
            recorder.capture(world)
            if i < WARM_FRAMES:
                other += time.perf_counter() - start
            else:
                steady += time.perf_counter() - start
        stages = {k: v - warm[k] for k, v in recorder.times.seconds.items()}
    finally:
        start = time.perf_counter()
        recorder.close()
        other += time.perf_counter() - start
    n = recorder.frames - WARM_FRAMES
    per_frame = steady / n
    return Measured(
        1000 * per_frame,
        {k: 1000 * v / n for k, v in stages.items()},
        1000 * (other - WARM_FRAMES * per_frame),
        out.stat().st_size / 1024 / recorder.frames,
    )


def measure_settings(
    settings: list[Setting],
    frames: int,
    rounds: int,
    world_states: tuple[MujocoWorld, list[np.ndarray]] | None = None,
) -> dict[str, list[Measured]]:
    """Each setting recorded ``rounds`` times, the settings in alternation, on ``frames`` frames
    spread over the episode (the first round is preceded by a short warm-up recording of each)."""
    if frames <= WARM_FRAMES:
        raise ValueError(f"frames must be more than {WARM_FRAMES}, got {frames}")
    world, states = world_states or episode_states()
    picked = [
        states[i] for i in np.linspace(0, len(states) - 1, min(frames, len(states))).round().astype(int)
    ]
    for i, state in enumerate(picked):  # the recorder renders a frame per period of simulated time
        picked[i] = state.copy()
        picked[i][0] = i / 30
    results: dict[str, list[Measured]] = {s.name: [] for s in settings}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.mp4"
        for setting in settings:
            record(world, picked[: WARM_FRAMES + 1], setting, out)  # warm-up: the driver's first load
        for _ in range(rounds):
            for setting in settings:
                results[setting.name].append(record(world, picked, setting, out))
    world.close()
    return results


def _median(runs: list[Measured], key: str | None = None) -> float:
    return statistics.median(r.total_ms if key is None else r.stages_ms[key] for r in runs)


def measure(quick: bool) -> dict[str, float]:
    frames, rounds = (12, 1) if quick else (30, 5)
    named = [Setting(q, VideoSettings(quality=q)) for q in ("default", "fast", "high")]
    results = measure_settings(named, frames, rounds)
    default = results["default"]
    return {
        "video_ms_per_frame": round(_median(default), 2),
        **{
            f"video_ms_{stage}": round(_median(default, stage), 3)
            for stage in ("scene", "draw", "read", "encode")
        },
        "video_ms_per_frame_fast": round(_median(results["fast"]), 2),
        "video_ms_per_frame_high": round(_median(results["high"]), 2),
        "video_setup_ms": round(statistics.median(r.setup_ms for r in default), 1),
    }


def _q(shadows: bool, size: int, samples: int, reflections: bool = False) -> RenderQuality:
    return RenderQuality(shadows=shadows, shadow_size=size, samples=samples, reflections=reflections)


#: The sweep's rows: render settings at 640x480 with libx264 veryfast, then the encoder's presets
#: and a writer thread at the default quality, then other sizes.
SWEEP: list[Setting] = [
    Setting("high: shadows 4096, 4x, reflections", VideoSettings(quality="high")),
    Setting("shadows 4096, 4x", VideoSettings(quality=_q(True, 4096, 4))),
    Setting("shadows 4096, no multisampling", VideoSettings(quality=_q(True, 4096, 0))),
    Setting("shadows 2048, 4x", VideoSettings(quality=_q(True, 2048, 4))),
    Setting("shadows 2048, 2x", VideoSettings(quality=_q(True, 2048, 2))),
    Setting("shadows 2048, no multisampling", VideoSettings(quality=_q(True, 2048, 0))),
    Setting("shadows 1024, 4x", VideoSettings(quality=_q(True, 1024, 4))),
    Setting("shadows 1024, 2x", VideoSettings(quality=_q(True, 1024, 2))),
    Setting("default: shadows 1024, no multisampling", VideoSettings()),
    Setting("shadows 1024, no multisampling, reflections", VideoSettings(quality=_q(True, 1024, 0, True))),
    Setting("shadows 512, no multisampling", VideoSettings(quality=_q(True, 512, 0))),
    Setting("no shadows, 4x", VideoSettings(quality=_q(False, 1024, 4))),
    Setting("fast: no shadows, no multisampling", VideoSettings(quality="fast")),
    Setting("default, libx264 ultrafast", VideoSettings(encoder_preset="ultrafast")),
    Setting("default, libx264 medium", VideoSettings(encoder_preset="medium")),
    Setting("default, writer thread", VideoSettings(), threaded=True),
    Setting("default at 1280x720", VideoSettings(width=1280, height=720)),
    Setting("default at 320x240", VideoSettings(width=320, height=240)),
]


def sweep_table(frames: int, rounds: int) -> str:
    """The sweep as a Markdown table, a row per setting."""
    results = measure_settings(SWEEP, frames, rounds)
    lines = [
        "| setting | ms/frame | best | draw | read | encode wait | setup ms | kB/frame |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for setting in SWEEP:
        runs = results[setting.name]
        kb = statistics.median(r.kb_per_frame for r in runs)
        setup = statistics.median(r.setup_ms for r in runs)
        best = min(r.total_ms for r in runs)
        cells = [
            f"{_median(runs):.0f}",
            f"{best:.0f}",
            f"{_median(runs, 'draw'):.0f}",
            f"{_median(runs, 'read'):.1f}",
        ]
        cells += [f"{_median(runs, 'encode'):.1f}", f"{setup:.0f}", f"{kb:.1f}"]
        lines.append(f"| {setting.name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python benchmarks/video.py", description=__doc__.split("\n")[0])
    parser.add_argument("--sweep", action="store_true", help="print a table of ms/frame over render settings")
    parser.add_argument("--frames", type=int, default=30, help="frames a recording (default 30)")
    parser.add_argument("--rounds", type=int, default=10, help="recordings of each setting (default 10)")
    args = parser.parse_args(argv)
    if args.frames <= WARM_FRAMES or args.rounds < 1:
        parser.error(f"--frames must be more than {WARM_FRAMES} and --rounds at least 1")
    if args.sweep:
        print(
            f"{args.frames} frames x {args.rounds} rounds, medians;"
            " 640x480 and libx264 veryfast unless the row says otherwise"
        )
        print(sweep_table(args.frames, args.rounds))
    else:
        for key, value in measure(quick=False).items():
            print(f"{key}: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
