"""Debugging a live run without a browser: pause, step, resume and breakpoints (the page's
commands, sent to the hub as the server would), the pace the pages are told, the camera's rate
and its thread, which drops frames rather than slow the run.

The run goes on a thread of its own, as under ``hrc run --monitor`` (the server's thread sends
the commands); the test waits for the debugger to have stopped (``until_waiting``), never on
the wall clock.
"""

from __future__ import annotations

import json
import threading

import pytest

from hrc.orchestrator import MemoryWorld, Runner, load_tree_text
from hrc.orchestrator.monitor import LiveWatcher, live_hub
from hrc.orchestrator.monitor.camera import Camera, CameraThread
from hrc.orchestrator.monitor.hub import Hub
from hrc.orchestrator.monitor.server import take_command

TREE = """\
version: 1
name: debugged
root:
  sequence:
    name: main
    children:
      - wait: {seconds: 0.06, name: first}
      - wait: {seconds: 0.04, name: second}
"""
WAIT_S = 30.0  # the longest a condition may take on a loaded machine: a bug fails, never hangs


class Run:
    """A run of ``TREE`` on a thread, with a monitor's hub and watcher."""

    def __init__(self, paused: bool = False) -> None:
        self.tree = load_tree_text(TREE)
        self.hub = live_hub(self.tree, MemoryWorld(0.02))
        self.watcher = LiveWatcher(self.hub, paused=paused)
        self.debugger = self.watcher.debugger
        self.result = None
        self.ticked = 0  # ticks done: the runner calls on_tick after each
        self.pause_at: int | None = None  # the tick in which a "pause" arrives, as from a page
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        def on_tick(context: object) -> None:
            self.ticked += 1
            if self.ticked == self.pause_at:
                self.do("pause")
            self.watcher.on_tick(context)

        runner = Runner(self.tree, on_event=self.watcher.on_event, on_tick=on_tick)
        self.result = runner.run()

    def start(self) -> Run:
        self.thread.start()
        return self

    def do(self, what: str, **more: object) -> None:
        self.hub.command({"type": "debug", "do": what, **more})

    def events(self) -> list[dict]:
        return [json.loads(t) for t in (self.hub.since(0) or ([], 0))[0]]

    def ticks(self) -> int:
        return self.ticked

    def stopped(self, count: int) -> None:
        assert self.debugger.until_waiting(count, WAIT_S), f"the run never stopped a {count}th time"

    def finish(self) -> None:
        self.thread.join(WAIT_S)
        assert not self.thread.is_alive() and self.result is not None
        assert self.result.episodes[0].status == "SUCCESS"


def test_a_run_started_paused_waits_before_its_first_tick_until_resumed():
    run = Run(paused=True).start()
    run.stopped(1)
    assert [e["event"] for e in run.events()] == ["episode_start"]  # nothing has ticked
    assert run.hub.state["debug"] == {"paused": True, "breakpoints": []}
    run.do("resume")
    run.finish()
    assert run.hub.state["debug"]["paused"] is False and run.hub.held_seq == 1  # the pacing starts anew


def test_step_runs_exactly_one_tick_then_the_run_waits_again():
    run = Run(paused=True).start()
    run.stopped(1)
    run.do("step")
    run.stopped(2)
    assert run.ticks() == 1
    run.do("step")
    run.stopped(3)
    assert run.ticks() == 2
    first = [e for e in run.events() if e.get("path") == "/main/first"]
    assert [e["to"] for e in first] == ["RUNNING"]  # 0.06 s of 0.02 s ticks: still running at tick 2
    run.do("resume")
    run.finish()


def test_pause_while_running_stops_at_the_end_of_the_tick_and_resume_goes_on():
    run = Run()
    run.pause_at = 3
    run.start()
    run.stopped(1)
    assert run.ticks() == 3 and run.hub.state["debug"] == {"paused": True, "breakpoints": []}
    run.do("resume")
    run.finish()
    assert run.ticks() == 6  # 0.06 s and 0.04 s at 0.02 s a tick: nothing lost, nothing repeated


def test_a_breakpoint_stops_the_run_in_the_tick_its_node_starts():
    run = Run(paused=True)
    run.do("break", path="/main/second", on=True)
    run.do("break", path="/main/gone", on=True)
    run.do("break", path="/main/gone", on=False)
    run.start()
    run.stopped(1)
    run.do("resume")
    run.stopped(2)
    debug = run.hub.state["debug"]
    assert debug["paused"] is True and debug["breakpoints"] == ["/main/second"]
    assert debug["at"]["path"] == "/main/second"
    last = [e for e in run.events() if e["event"] == "status"][-1]
    assert (last["path"], last["to"]) == ("/main/second", "RUNNING") and last["tick"] == debug["at"]["tick"]
    assert run.ticks() == debug["at"]["tick"]  # it stopped in that very tick
    run.do("resume")
    run.finish()
    assert "at" not in run.hub.state["debug"]


def test_commands_a_page_should_not_send_change_nothing():
    hub = Hub()
    watcher = LiveWatcher(hub)
    before = dict(hub.state["debug"])
    for message in (
        {"type": "debug", "do": "explode"},
        {"type": "debug", "do": "break", "path": 3},
        [1],
        "x",
    ):
        take_command(hub, message)
    assert hub.state["debug"] == before and watcher.debugger.paused is False


def test_the_pace_the_pages_are_told_is_worked_out_from_the_clocks():
    watcher = LiveWatcher(Hub(), speed=1.0)
    watcher._pace_from = (10.0, 0.0)  # the episode's pacing counts from wall 10 s, simulated 0 s
    watcher._samples.append((10.0, 0.0))
    # 2 wall seconds later the run is at 1.5 simulated seconds: 0.75x real time, 0.5 s behind
    assert watcher.pace(12.0, 1.5) == {"speed": 1.0, "rtf": 0.75, "behind_s": 0.5}
    # the factor is over the window from the newest sample at least 3 s old: here still wall 10 s
    assert watcher.pace(14.0, 3.5) == {"speed": 1.0, "rtf": 0.875, "behind_s": 0.5}  # 3.5 / 4
    # now wall 12 s is 4 s old: (5.5 - 1.5) / (16 - 12) = 1.0; behind 6 - 5.5
    assert watcher.pace(16.0, 5.5) == {"speed": 1.0, "rtf": 1.0, "behind_s": 0.5}
    unpaced = LiveWatcher(Hub())
    unpaced._samples.append((0.0, 0.0))
    assert unpaced.pace(0.5, 2.0) == {"speed": None, "rtf": 4.0}


def test_the_camera_rate_comes_from_the_page():
    hub = Hub({"cameras": ["overview"]})
    take_command(hub, {"type": "camera", "fps": 0})
    assert hub.camera_fps == 0.0 and hub.state["camera_fps"] == 0.0
    for wrong in (-1, 31, "2", True, None):
        take_command(hub, {"type": "camera", "fps": wrong})
    assert hub.camera_fps == 0.0
    take_command(hub, {"type": "camera", "name": "overview", "fps": 2})
    assert (hub.camera, hub.camera_fps) == ("overview", 2.0)


def test_camera_off_renders_nothing_while_a_page_watches():
    pytest.importorskip("mujoco")
    from hrc.scenes.world import MujocoWorld

    tree = load_tree_text(TREE.replace("name: debugged", "name: debugged\nscene: workcell_demo"))
    world = MujocoWorld("workcell_demo", physics="kinematic")
    hub = live_hub(tree, world)
    hub.connect()
    hub.camera_fps = 0.0
    watcher = LiveWatcher(hub)
    Runner(tree, world, on_event=watcher.on_event, on_tick=watcher.on_tick).run()
    watcher.close()
    assert hub.frame() == (None, 0) and watcher.frames is None


def test_the_camera_thread_drops_a_frame_while_it_renders_the_last_one():
    pytest.importorskip("mujoco")
    from hrc.scenes.world import MujocoWorld

    world = MujocoWorld("workcell_demo", physics="kinematic")
    world.reset(0)
    gate, delivered, frames = threading.Event(), threading.Event(), []

    def deliver(jpeg: bytes) -> None:  # holds the thread, as a slow render would
        frames.append(jpeg)
        delivered.set()
        assert gate.wait(WAIT_S)

    thread = CameraThread(Camera(world), deliver)
    try:
        assert thread.offer("overview") is True
        assert delivered.wait(WAIT_S)
        assert thread.offer("overview") is False and thread.dropped == 1  # busy: the run goes on
    finally:
        gate.set()
        thread.close()
    assert thread.rendered == 1 and frames[0][:2] == b"\xff\xd8"
    assert not thread.thread.is_alive()
