"""Offscreen video of a run, and MuJoCo's interactive viewer.

Rendering is headless with ``MUJOCO_GL=egl`` (chosen in ``hrc/__init__.py`` when there is no
display and nothing else is asked for; ``osmesa`` works too). Frames are written as H.264 mp4
through imageio and the ffmpeg binary that the ``imageio-ffmpeg`` package ships
(``pip install 'hrc-orchestrator[video]'``)::

    settings = VideoSettings(width=640, height=480, fps=30, quality="default")
    recorder = VideoRecorder(world, "run.mp4", settings, camera="overview")
    ...                          # world.advance() calls recorder.capture(world)
    recorder.close()
    recorder.times.ms_per_frame()   # what a frame cost: drawing, reading it back, encoding

How a frame is drawn is its :class:`RenderQuality`: shadows and the size of their map,
multisampling, reflections. :data:`QUALITIES` names three (``--video-quality``); they were chosen
by measuring a 640x480 frame on two CPU cores with Mesa's llvmpipe (``python benchmarks/video.py
--sweep``, the table in docs/running.md): ``default`` keeps the shadows, at a map of 1024, and
leaves out multisampling and reflections, which cost most on a CPU and show least.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from hrc.errors import VideoError

MIN_SHADOW, MAX_SHADOW = 64, 8192
SAMPLES = (0, 2, 4, 8)
#: libx264's presets, fastest first: a slower one makes a smaller file of the same quality for
#: more CPU (ffmpeg encodes in a process of its own, beside the renderer).
ENCODER_PRESETS = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower")
MIN_SIDE, MAX_SIDE = 16, 4096
MAX_FPS = 240
STAGES = ("scene", "draw", "read", "encode")


@dataclass(frozen=True)
class RenderQuality:
    """How MuJoCo draws a frame offscreen.

    ``shadows``: the lights that cast shadows do (one more pass for the shadow map, one more lit
    pass per light); ``shadow_size``: the side of the shadow map in pixels (its fill cost grows
    with the square; a small map gives blurred, blocky shadow edges); ``samples``: multisampling
    (0 = off; 4 is MuJoCo's default, smooth edges, and about twice the cost on a CPU renderer);
    ``reflections``: reflective floors and tables mirror the scene (one more pass per reflective
    plane)."""

    shadows: bool = True
    shadow_size: int = 1024
    samples: int = 0
    reflections: bool = False

    def __post_init__(self) -> None:
        size = self.shadow_size
        if isinstance(size, bool) or not isinstance(size, int) or not MIN_SHADOW <= size <= MAX_SHADOW:
            raise VideoError(
                f"shadow_size must be a whole number from {MIN_SHADOW} to {MAX_SHADOW}, got {size!r}"
            )
        if self.samples not in SAMPLES:
            raise VideoError(f"samples must be one of {', '.join(map(str, SAMPLES))}, got {self.samples!r}")


#: The named qualities of ``--video-quality``. ``default`` is the best picture found within about
#: 60 ms a 640x480 frame on 2 CPU cores (docs/running.md#video-speed); ``high`` is the look the
#: scenes are written with (a 4096 shadow map, 4x multisampling, reflections), about four times
#: slower; ``fast`` draws no shadows, in about half the time of ``default``.
QUALITIES: dict[str, RenderQuality] = {
    "fast": RenderQuality(shadows=False, shadow_size=1024, samples=0, reflections=False),
    "default": RenderQuality(shadows=True, shadow_size=1024, samples=0, reflections=False),
    "high": RenderQuality(shadows=True, shadow_size=4096, samples=4, reflections=True),
}


@dataclass(frozen=True)
class VideoSettings:
    """The video's size in pixels (even numbers: H.264 in yuv420p halves the colour planes), its
    frame rate in frames per simulated second, how frames are drawn (a :data:`QUALITIES` name or
    a :class:`RenderQuality`), and libx264's ``encoder_preset``. Bad values raise
    :class:`~hrc.errors.VideoError` naming them."""

    width: int = 640
    height: int = 480
    fps: int = 30
    quality: str | RenderQuality = "default"
    encoder_preset: str = "veryfast"

    def __post_init__(self) -> None:
        for name, side in (("width", self.width), ("height", self.height)):
            if isinstance(side, bool) or not isinstance(side, int) or not MIN_SIDE <= side <= MAX_SIDE:
                raise VideoError(
                    f"video {name} must be a whole number from {MIN_SIDE} to {MAX_SIDE}, got {side!r}"
                )
            if side % 2:
                raise VideoError(f"video {name} must be even (H.264 halves the colour planes), got {side}")
        fps = self.fps
        if isinstance(fps, bool) or not isinstance(fps, int) or not 1 <= fps <= MAX_FPS:
            raise VideoError(f"video fps must be a whole number from 1 to {MAX_FPS}, got {fps!r}")
        if isinstance(self.quality, str) and self.quality not in QUALITIES:
            raise VideoError(f"unknown video quality {self.quality!r} (qualities: {', '.join(QUALITIES)})")
        if self.encoder_preset not in ENCODER_PRESETS:
            raise VideoError(
                f"unknown encoder preset {self.encoder_preset!r} (presets: {', '.join(ENCODER_PRESETS)})"
            )

    @property
    def render(self) -> RenderQuality:
        """The render settings of :attr:`quality`."""
        return QUALITIES[self.quality] if isinstance(self.quality, str) else self.quality


@dataclass
class StageTimes:
    """Wall seconds spent in each stage of the frames so far: ``scene`` (MuJoCo's list of what to
    draw), ``draw`` (the GL passes, to their end), ``read`` (the pixels back into memory, flipped
    upright), ``encode`` (handing the frame to ffmpeg, which encodes in a process of its own: this
    is only the time its pipe makes the renderer wait; and closing the file)."""

    frames: int = 0
    seconds: dict[str, float] = field(default_factory=lambda: dict.fromkeys(STAGES, 0.0))

    def ms_per_frame(self) -> dict[str, float]:
        """Milliseconds a frame, per stage and in all (``total``)."""
        n = max(1, self.frames)
        out = {stage: 1000 * s / n for stage, s in self.seconds.items()}
        out["total"] = sum(out.values())
        return out


class FrameRenderer:
    """Frames of a model's scene from one camera, drawn offscreen with MuJoCo's public API at a
    size and :class:`RenderQuality` of its own::

        frames = FrameRenderer(model, 640, 480, QUALITIES["default"], camera="overview")
        pixels = frames.render(data)   # (480, 640, 3) uint8, upright; the same array each call
        frames.close()

    The shadow map and the multisample buffers are made with the GL context, from the model's
    ``vis.quality`` and ``vis.global_`` (offscreen size): they are set for the context and put back
    at once, so the model (and other renderers of it) keep their own settings."""

    def __init__(
        self, model: Any, width: int, height: int, quality: RenderQuality, camera: str | int = -1
    ) -> None:
        self.model = model
        self.width, self.height = width, height
        vis = model.vis
        kept = (vis.quality.shadowsize, vis.quality.offsamples, vis.global_.offwidth, vis.global_.offheight)
        vis.quality.shadowsize, vis.quality.offsamples = quality.shadow_size, quality.samples
        vis.global_.offwidth, vis.global_.offheight = width, height  # no larger buffer to clear
        self.gl: Any = None
        self.context: Any = None
        try:
            self.gl = mujoco.GLContext(width, height)
            self.gl.make_current()
            self.context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        except Exception as exc:
            self.close()
            raise VideoError(
                f"offscreen rendering failed ({exc}); try MUJOCO_GL=egl or MUJOCO_GL=osmesa"
            ) from None
        finally:
            vis.quality.shadowsize, vis.quality.offsamples, vis.global_.offwidth, vis.global_.offheight = kept
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self.context)
        self.scene = mujoco.MjvScene(model, maxgeom=10000)
        flags = mujoco.mjtRndFlag
        self.scene.flags[flags.mjRND_SHADOW] = quality.shadows
        self.scene.flags[flags.mjRND_REFLECTION] = quality.reflections
        self.option = mujoco.MjvOption()
        self.camera = mujoco.MjvCamera()
        camera_id = (
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
            if isinstance(camera, str)
            else camera
        )
        if camera_id >= 0:
            self.camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
            self.camera.fixedcamid = camera_id
        else:
            mujoco.mjv_defaultFreeCamera(model, self.camera)
        self.rect = mujoco.MjrRect(0, 0, width, height)
        self._raw = np.empty((height, width, 3), np.uint8)  # GL's rows, bottom first
        self.pixels = np.empty((height, width, 3), np.uint8)

    def render(self, data: Any, times: StageTimes | None = None) -> np.ndarray:
        """Draw ``data``'s state and return its pixels (:attr:`pixels`, overwritten by the next
        call); with ``times``, add each stage's wall time to it."""
        t0 = time.perf_counter()
        self.gl.make_current()
        mujoco.mjv_updateScene(
            self.model, data, self.option, None, self.camera, mujoco.mjtCatBit.mjCAT_ALL.value, self.scene
        )
        t1 = time.perf_counter()
        mujoco.mjr_render(self.rect, self.scene, self.context)
        mujoco.mjr_finish()
        t2 = time.perf_counter()
        mujoco.mjr_readPixels(self._raw, None, self.rect, self.context)
        np.copyto(self.pixels, self._raw[::-1])
        if times is not None:
            seconds = times.seconds
            seconds["scene"] += t1 - t0
            seconds["draw"] += t2 - t1
            seconds["read"] += time.perf_counter() - t2
        return self.pixels

    def close(self) -> None:
        """Free the GL resources (explicitly: OSMesa raises at interpreter exit otherwise)."""
        if self.context is not None and self.gl is not None:
            self.gl.make_current()
            self.context.free()
        self.context = None
        if self.gl is not None:
            self.gl.free()
        self.gl = None


class VideoRecorder:
    """Captures frames from a camera of the world at ``settings.fps`` of simulated time into an
    H.264 mp4; ``on_frame(time_s)`` is called after each frame (a progress bar's hook)."""

    def __init__(
        self,
        world: Any,
        path: str | Path,
        settings: VideoSettings | None = None,
        camera: str = "overview",
        on_frame: Callable[[float], None] | None = None,
    ):
        try:
            import imageio.v2 as imageio
        except ImportError:
            raise VideoError(
                "--video needs imageio and imageio-ffmpeg: pip install 'hrc-orchestrator[video]'"
            ) from None

        self.settings = settings = settings or VideoSettings()
        self.path = Path(path)
        if not self.path.parent.exists():
            raise VideoError(f"cannot write {path}: folder {self.path.parent} does not exist")
        m = world.model
        has_camera = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, camera) >= 0
        self.renderer = FrameRenderer(
            m, settings.width, settings.height, settings.render, camera if has_camera else -1
        )
        try:
            self.writer = imageio.get_writer(
                str(self.path),
                fps=settings.fps,
                codec="libx264",
                macro_block_size=2,  # the sides are even: no rescaling
                ffmpeg_params=["-preset", settings.encoder_preset],
            )
        except Exception as exc:
            self.renderer.close()
            raise VideoError(f"cannot start the video encoder ({exc})") from None
        self.on_frame = on_frame
        self.period = 1.0 / settings.fps
        self.next_time = 0.0
        self.times = StageTimes()

    @property
    def frames(self) -> int:
        """The number of frames captured so far."""
        return self.times.frames

    def capture(self, world: Any) -> None:
        """Render a frame if the simulated time has reached the next frame's time; when it has
        passed several (a control period longer than a frame's), the frame is written for each,
        so that the video keeps the simulated clock."""
        if world.time_s + 1e-9 < self.next_time - self.period:  # a new episode began at time zero
            self.next_time = 0.0
        if world.time_s + 1e-9 < self.next_time:
            return
        pixels = self.renderer.render(world.data, self.times)
        while True:
            start = time.perf_counter()
            self.writer.append_data(pixels)
            self.times.seconds["encode"] += time.perf_counter() - start
            self.times.frames += 1
            self.next_time += self.period
            if self.on_frame is not None:
                self.on_frame(world.time_s)
            if world.time_s + 1e-9 < self.next_time:
                break

    def close(self) -> None:
        """Finish the file (ffmpeg encodes the frames still in its pipe) and free the renderer."""
        start = time.perf_counter()
        try:
            self.writer.close()
        finally:
            self.renderer.close()
            self.times.seconds["encode"] += time.perf_counter() - start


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
