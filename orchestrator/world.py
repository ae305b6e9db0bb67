"""The World interface: the simulated clock that a tree runs on, and what it acts upon.

The runner ticks the tree once per control period, then asks the world to advance by one
control period (a physics world steps its simulation and its robot controller there). Nothing
waits on the wall clock, so a headless run is as fast as the CPU allows and repeatable for a
seed. The MuJoCo world of ``scenes`` implements this interface; :class:`MemoryWorld` is the
minimal one, with no physics, for testing trees and node types.

>>> world = MemoryWorld(control_period_s=0.02)
>>> world.reset(seed=1); world.advance(); world.advance()
>>> round(world.time_s, 3)
0.04
"""

from __future__ import annotations

import abc
from collections.abc import Callable
from importlib import metadata
from typing import Any, Protocol, cast, runtime_checkable

from hrc.errors import InputError, WorldError


class World(Protocol):
    """What the runner needs of a world: a protocol, so that a world (the MuJoCo world of
    ``scenes``) satisfies it without importing the core; :class:`MemoryWorld` subclasses it for
    the defaults of ``close``, ``pop_events`` and ``describe``."""

    #: Simulated seconds between two ticks of the tree.
    control_period_s: float = 0.02

    @property
    @abc.abstractmethod
    def time_s(self) -> float:
        """Simulated time since the last reset, in seconds."""

    @abc.abstractmethod
    def reset(self, seed: int) -> None:
        """Start a new episode at time zero; all randomness of the episode derives from ``seed``."""

    @abc.abstractmethod
    def advance(self) -> None:
        """Advance the simulation by one control period."""

    def close(self) -> None:
        """Release resources (renderers, viewers). Called once when the run ends."""
        return None  # nothing to release (a body: an explicit subclass needs no close of its own)

    def pop_events(self) -> list[dict[str, Any]]:
        """Events the world itself saw since the last call (the person took a part, ...), for the log."""
        return []

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description of the world for the report."""
        return {"world": type(self).__name__, "control_period_s": self.control_period_s}


#: The names of ``record_video``'s ``quality`` (``hrc run --video-quality``), fastest first.
VIDEO_QUALITIES = ("fast", "default", "high")


@runtime_checkable
class WatchableWorld(World, Protocol):
    """A world a person can watch: a video of the run, or a viewer window (the MuJoCo world is one)."""

    def record_video(
        self,
        path: str,
        fps: int = 30,
        camera: str = "overview",
        quality: str = "default",
        size: tuple[int, int] = (640, 480),
        on_frame: Callable[[float], None] | None = None,
    ) -> None:
        """Record the run from now on into the mp4 file ``path``, seen by ``camera``, ``size``
        (width, height) pixels at ``fps`` frames per simulated second, drawn at ``quality``
        (``fast``, ``default`` or ``high``: the world says what each means); ``on_frame(time_s)``
        is called after each frame. Raises an :class:`InputError` when this machine cannot render
        or encode (saying what to install), the scene has no such camera, or a setting is bad."""
        ...

    def open_viewer(self) -> None:
        """Show the run in a window, paced to real time; raises an :class:`InputError` without a display."""
        ...


@runtime_checkable
class ReportingWorld(World, Protocol):
    """A world that adds sections of its own to every episode's entry in the report (the MuJoCo
    world adds ``safety``); the runner asks for them once, after the episode's last tick. A world
    without the method (:class:`MemoryWorld`) adds nothing."""

    def episode_report(self) -> dict[str, Any]:
        """The sections, by key, for the episode that has just ended (JSON-ready values)."""
        ...


class MemoryWorld(World):
    """A world that is only a clock (and a dictionary ``state`` tests may use)."""

    def __init__(self, control_period_s: float = 0.02):
        if not control_period_s > 0:
            raise ValueError(f"control_period_s must be > 0, got {control_period_s!r}")
        self.control_period_s = float(control_period_s)
        self.steps = 0
        self.seed = 0
        self.state: dict[str, Any] = {}

    @property
    def time_s(self) -> float:
        # counted in whole periods so that time never drifts by float accumulation
        return self.steps * self.control_period_s

    def reset(self, seed: int) -> None:
        self.steps = 0
        self.seed = seed
        self.state = {}

    def advance(self) -> None:
        self.steps += 1


WORLDS_ENTRY_POINT_GROUP = "hrc_orchestrator.worlds"


def world_plugin(kind: str = "mujoco") -> object | None:
    """The plug-in of the ``hrc_orchestrator.worlds`` entry point ``kind``, or None if none is installed.

    A plug-in is a module (or object) with ``open_world(scene, **options)``, and optionally
    ``describe_scene(scene)`` and ``shipped_scenes()`` (see :mod:`hrc.orchestrator.scene_names`);
    a plain factory function is accepted as its ``open_world``.
    """
    found = {e.name: e for e in metadata.entry_points(group=WORLDS_ENTRY_POINT_GROUP)}
    entry = found.get(kind)
    return entry.load() if entry is not None else None


def open_world(scene: str, kind: str = "mujoco", **options: Any) -> World:
    """Open the world of ``kind`` on ``scene``, through the ``hrc_orchestrator.worlds`` entry points.

    The orchestrator never imports a simulator itself: the MuJoCo world is a plug-in like any
    other (``hrc.scenes.plugin``). ``options`` go to the world's factory (``physics``,
    ``control_period_s``, ...).
    """
    plugin = world_plugin(kind)
    if plugin is None:
        found = sorted(e.name for e in metadata.entry_points(group=WORLDS_ENTRY_POINT_GROUP))
        raise WorldError(f"no world of kind '{kind}' (installed: {', '.join(found) or 'none installed'})")
    factory: Callable[..., World] = getattr(plugin, "open_world", None) or cast(Callable[..., World], plugin)
    try:
        world: World = factory(scene, **options)
    except (InputError, ValueError, KeyError, OSError) as exc:
        raise WorldError(str(exc)) from None
    return world
