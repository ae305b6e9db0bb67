"""Scenes: MJCF files, robot specs, the MuJoCo world and the simulated person's body.

Headless rendering (``MUJOCO_GL=egl`` without a display) is chosen by :mod:`hrc` itself,
before any of its modules imports mujoco.
"""
