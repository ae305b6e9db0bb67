"""Offscreen video of a run, and MuJoCo's interactive viewer.

Rendering is headless with ``MUJOCO_GL=egl`` (chosen in ``scenes/__init__.py`` when there is no
display and nothing else is asked for; ``osmesa`` works too). Frames are written as H.264 mp4
through imageio and the
ffmpeg binary that the ``imageio-ffmpeg`` package ships::

    recorder = VideoRecorder(world, "run.mp4", fps=30, camera="overview")
    ...                          # world.advance() calls recorder.capture(world)
    recorder.close()
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

import mujoco

from hrc.errors import VideoError


class VideoRecorder:
    """Captures frames from a camera of the world at ``fps`` of simulated time."""

    def __init__(
        self,
        world: Any,
        path: str | Path,
        fps: int = 30,
        camera: str = "overview",
        width: int = 640,
        height: int = 480,
    ):
        try:
            import imageio.v2 as imageio
        except ImportError:
            raise VideoError(
                "--video needs imageio and imageio-ffmpeg: pip install 'hrc-orchestrator[video]'"
            ) from None

        self.path = Path(path)
        if not self.path.parent.exists():
            raise VideoError(f"cannot write {path}: folder {self.path.parent} does not exist")
        m = world.model
        width, height = min(width, m.vis.global_.offwidth), min(height, m.vis.global_.offheight)
        try:
            self.renderer = mujoco.Renderer(m, height=height, width=width)
        except Exception as exc:
            raise VideoError(
                f"offscreen rendering failed ({exc}); try MUJOCO_GL=egl or MUJOCO_GL=osmesa"
            ) from None
        has_camera = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, camera) >= 0
        self.camera: str | int = camera if has_camera else -1
        self.writer = imageio.get_writer(str(self.path), fps=fps, codec="libx264", macro_block_size=8)
        self.period = 1.0 / fps
        self.next_time = 0.0
        self.frames = 0

    def capture(self, world: Any) -> None:
        """Render a frame if the simulated time has reached the next frame's time."""
        if world.time_s + 1e-9 < self.next_time - self.period:  # a new episode began at time zero
            self.next_time = 0.0
        if world.time_s + 1e-9 < self.next_time:
            return
        self.renderer.update_scene(world.data, camera=self.camera)
        self.writer.append_data(self.renderer.render())
        self.frames += 1
        self.next_time += self.period

    def close(self) -> None:
        self.writer.close()
        self.renderer.close()  # explicitly: OSMesa raises at interpreter exit otherwise


class Viewer:
    """MuJoCo's passive viewer, paced to real time (headless runs are not paced)."""

    def __init__(self, world: Any):
        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            raise VideoError("--viewer needs a display (DISPLAY is not set); use --video FILE.mp4 instead")
        import mujoco.viewer  # GLFW, only with a display: not at import time

        try:
            self.handle = mujoco.viewer.launch_passive(world.model, world.data)
        except Exception as exc:
            raise VideoError(f"the viewer could not open: {exc}") from None
        self.wall_start = time.perf_counter()
        self.sim_start = world.time_s

    def sync(self, world: Any) -> None:
        self.handle.sync()
        ahead = (world.time_s - self.sim_start) - (time.perf_counter() - self.wall_start)
        if ahead > 0:
            time.sleep(ahead)

    def close(self) -> None:
        self.handle.close()
