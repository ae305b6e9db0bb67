"""Scenes: MJCF files, robot specs, the MuJoCo world and the simulated person's body.

Without a display, MuJoCo renders offscreen through EGL (``MUJOCO_GL=egl``); this is chosen here,
before anything imports mujoco, unless ``MUJOCO_GL`` is set already (``osmesa`` works too).
"""

import os

if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"
