"""The camera image of the monitor: a MuJoCo world's camera rendered offscreen as JPEG.

A frame costs about 0.18 s of a core here (llvmpipe, 480x360), longer than a dozen ticks of
the run, so it is rendered on a thread of its own (:class:`CameraThread`): the run's thread only
copies the world's state into the thread's own ``MjData`` when that thread is free — a copy of
some microseconds — and goes on; a frame that cannot be rendered in time is dropped, the run is
never slowed for it (:mod:`.live` offers frames only while a page is connected)::

    camera = Camera.of(world)            # None for a world without cameras (MemoryWorld)
    jpeg = camera.render("overview")     # bytes of a JPEG image, of the world's data as it is
    camera.close()

    frames = CameraThread(camera, hub.put_frame)
    frames.offer("overview")             # from the run's thread: False when a frame is still rendering
    frames.close()

The renderer is made on first use (on the thread that renders), so a run that nobody watches
never opens a GL context. Offscreen rendering is EGL (``MUJOCO_GL=egl``, chosen in
``hrc.scenes``); when it cannot work here the camera says why once (``error``) and renders
nothing more.
"""

from __future__ import annotations

import io
import threading
from collections.abc import Callable
from typing import Any

import mujoco
from PIL import Image

from hrc.scenes.world import MujocoWorld

DEFAULT_CAMERA = "overview"


class Camera:
    """Renders a world's cameras, ``width`` x ``height`` (at most the model's offscreen size)."""

    def __init__(self, world: MujocoWorld, width: int = 480, height: int = 360, quality: int = 70):
        self.world = world
        model = world.model
        self.cameras = [model.camera(i).name for i in range(model.ncam)]
        self.width = min(width, model.vis.global_.offwidth)
        self.height = min(height, model.vis.global_.offheight)
        self.quality = quality
        self.renderer: Any = None
        self.error: str | None = None

    @classmethod
    def of(cls, world: object) -> Camera | None:
        """The camera of ``world``, or None when it is not a MuJoCo world."""
        return cls(world) if isinstance(world, MujocoWorld) else None

    @property
    def default(self) -> str | None:
        """The camera shown first: ``overview``, else the scene's first, else None (the free view)."""
        if DEFAULT_CAMERA in self.cameras:
            return DEFAULT_CAMERA
        return self.cameras[0] if self.cameras else None

    def render(self, camera: str | None = None, data: Any = None) -> bytes | None:
        """One JPEG of ``camera`` (None: the default) showing ``data`` (None: the world's own),
        or None when rendering cannot work here."""
        if self.error is not None:
            return None
        if self.renderer is None:
            try:
                self.renderer = mujoco.Renderer(self.world.model, height=self.height, width=self.width)
            except Exception as exc:  # no EGL, no OSMesa: the page says why
                self.error = f"offscreen rendering failed ({exc}); try MUJOCO_GL=egl or MUJOCO_GL=osmesa"
                return None
        name = camera if camera in self.cameras else self.default
        self.renderer.update_scene(
            self.world.data if data is None else data, camera=name if name is not None else -1
        )
        pixels = self.renderer.render()
        out = io.BytesIO()
        Image.fromarray(pixels).save(out, format="JPEG", quality=self.quality)
        return out.getvalue()

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()  # explicitly, on this thread: its GL context is current here
            self.renderer = None


class CameraThread:
    """Renders ``camera``'s frames on a thread of its own and hands each JPEG to ``deliver``.

    :meth:`offer` (the run's thread) copies the world's state for the next frame when the thread
    is free, and returns at once either way. ``rendered`` and ``dropped`` count the frames.
    """

    def __init__(self, camera: Camera, deliver: Callable[[bytes], None]) -> None:
        self.camera = camera
        self.deliver = deliver
        self.data = mujoco.MjData(camera.world.model)  # the state the next frame shows
        self._name: str | None = None
        self._ready = threading.Event()  # set: a state waits to be rendered
        self._idle = True  # the thread renders nothing and may be given a state
        self._closing = False
        self.rendered = 0
        self.dropped = 0
        self.thread = threading.Thread(target=self._run, name="hrc-monitor-camera", daemon=True)
        self.thread.start()

    @property
    def error(self) -> str | None:
        return self.camera.error

    def offer(self, name: str | None) -> bool:
        """Copy the world's state for a frame of camera ``name``; False (a frame dropped) when the
        thread is still rendering the last one."""
        if not self._idle or self._closing:
            self.dropped += 1
            return False
        world = self.camera.world
        mujoco.mj_copyData(self.data, world.model, world.data)
        self._name, self._idle = name, False
        self._ready.set()
        return True

    def _run(self) -> None:
        try:
            while True:
                self._ready.wait()
                self._ready.clear()
                if self._closing and self._idle:  # a state offered before the close is still shown
                    return
                jpeg = self.camera.render(self._name, self.data)
                if jpeg is not None:
                    self.rendered += 1
                    self.deliver(jpeg)
                self._idle = True
        finally:
            self.camera.close()  # on this thread, where its GL context is current

    def close(self) -> None:
        """Stop the thread (after the frame it renders, if any) and release its renderer."""
        self._closing = True
        self._ready.set()
        self.thread.join(timeout=10)
