"""The camera image of the monitor: a MuJoCo world's camera rendered offscreen as JPEG.

Rendering happens on the thread that runs the tree (the world's data is only ever touched
there), only while a page is connected and a few times per wall second (:mod:`.live`)::

    camera = Camera.of(world)            # None for a world without cameras (MemoryWorld)
    jpeg = camera.render("overview")     # bytes of a JPEG image
    camera.close()

The renderer is made on first use, so a run that nobody watches never opens a GL context.
Offscreen rendering is EGL (``MUJOCO_GL=egl``, chosen in ``hrc.scenes``); when it cannot work
here the camera says why once (``error``) and renders nothing more.
"""

from __future__ import annotations

import io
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

    def render(self, camera: str | None = None) -> bytes | None:
        """One JPEG of ``camera`` (None: the default), or None when rendering cannot work here."""
        if self.error is not None:
            return None
        if self.renderer is None:
            try:
                self.renderer = mujoco.Renderer(self.world.model, height=self.height, width=self.width)
            except Exception as exc:  # no EGL, no OSMesa: the page says why
                self.error = f"offscreen rendering failed ({exc}); try MUJOCO_GL=egl or MUJOCO_GL=osmesa"
                return None
        name = camera if camera in self.cameras else self.default
        self.renderer.update_scene(self.world.data, camera=name if name is not None else -1)
        pixels = self.renderer.render()
        out = io.BytesIO()
        Image.fromarray(pixels).save(out, format="JPEG", quality=self.quality)
        return out.getvalue()

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()  # explicitly, on this thread: its GL context is current here
            self.renderer = None
