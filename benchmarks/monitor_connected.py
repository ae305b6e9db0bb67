"""Whether a run keeps pace with a real browser page watching it (``hrc run --monitor
--monitor-speed 1`` with Debian's chromium, headless, through Playwright).

- ``monitor_connected_rtf``: simulated over wall seconds of the run's episodes (the report's
  ``sim_time_s`` and ``wall_time_s``) of ``pick_and_handover`` (the main job, its MuJoCo scene,
  dynamic physics) at ``--monitor-speed 1``, one page connected showing the camera at its default
  4 frames per wall second. Paced at real time, 1.0 is the most it can be; the requirement is at
  least 0.9.
- ``monitor_connected_rtf_15fps``, ``monitor_connected_rtf_camera_off``: the same with the
  camera at 15 frames per second (``?fps=15`` in the page's address) and off (``?fps=0``).
- ``monitor_connected_rtf_loaded``: as ``monitor_connected_rtf`` while two other processes keep
  both cores busy (``python -c "while True: pass"``, as an experiment in the background would):
  where a frame rendered on the run's thread (before issue 29) held the run to about 0.1x.
- ``monitor_connected_frames_per_s`` (and ``_15fps``, ``_loaded``): camera frames the page
  received per wall second of the run; ``monitor_connected_frames_dropped`` (and the same
  suffixes): frames the run offered while the camera's thread was still rendering, dropped so
  that the run would not wait.

The run starts when the page connects, so the whole of it is watched. A full run has two
episodes per variant (about 17 s of wall time each), a quick one one. The frames are counted by
the page's own WebSocket (wrapped before the page's script runs), so that
``HRC_BENCH_PYTHON=CMD`` (the Python to run ``hrc`` with; default this one) can measure another
version of hrc the same way — one whose page knows no ``?fps`` shows its default rate then.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

WAIT_MS = 120_000
#: Counts the binary (camera) messages of every WebSocket the page opens, in window.hrcFrames.
COUNT_FRAMES = """(() => {
  const Socket = window.WebSocket;
  window.hrcFrames = 0;
  window.WebSocket = function (...args) {
    const socket = new Socket(...args);
    socket.addEventListener("message", (m) => { if (typeof m.data !== "string") window.hrcFrames += 1; });
    return socket;
  };
  window.WebSocket.prototype = Socket.prototype;
  window.WebSocket.OPEN = Socket.OPEN;
})()"""


def _watched(browser: Any, fps: int | None, episodes: int) -> tuple[float, float, int]:
    """(real-time factor, frames received per wall second, frames dropped) of one watched run."""
    with tempfile.TemporaryDirectory() as tmp:
        report = Path(tmp) / "report.json"
        args = ["pick_and_handover", "--monitor", "--monitor-speed", "1", "--episodes", str(episodes)]
        args += ["--monitor-start-on-connect", "--quiet", "--report", str(report)]  # (implied now)
        python = os.environ.get("HRC_BENCH_PYTHON") or sys.executable
        proc = subprocess.Popen(
            [python, "-m", "hrc", "run", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        try:
            url = (proc.stdout.readline() if proc.stdout else "").strip()
            if not url.startswith("http://"):
                raise RuntimeError(f"hrc printed no URL: {url!r} {proc.communicate()[1]}")
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            page.add_init_script(COUNT_FRAMES)
            page.goto(url + (f"?fps={fps}" if fps is not None else ""))
            _, err = proc.communicate(timeout=20 * WAIT_MS / 1000)
            if proc.returncode != 0:
                raise RuntimeError(f"the watched run failed ({proc.returncode}): {err}")
            shown = page.evaluate("window.hrcFrames")
            pace = page.evaluate("((window.hrcMonitor.state || {}).monitor || {}).pace || {}")
            page.close()
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
        episodes_run = json.loads(report.read_text())["episodes"]
    sim = sum(e["sim_time_s"] for e in episodes_run)
    wall = sum(e["wall_time_s"] for e in episodes_run)
    dropped = int((pace.get("frames") or {}).get("dropped", 0))
    return sim / wall, shown / wall, dropped


@contextlib.contextmanager
def _busy(processes: int) -> Iterator[None]:
    """``processes`` processes that spin on a core each while the block runs."""
    spinning = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(processes)]
    try:
        yield
    finally:
        for proc in spinning:
            proc.kill()
            proc.wait()


def measure(quick: bool) -> dict[str, Any]:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    try:
        from playwright.sync_api import sync_playwright

        from hrc.orchestrator.monitor import headless_chromium_flags
    except ImportError:
        return {"_skipped": "needs Playwright (pip install playwright, in the [test] extra)"}
    if chromium is None:
        return {"_skipped": "needs Debian's chromium (apt-get install chromium)"}
    episodes = 1 if quick else 2
    figures: dict[str, Any] = {}
    with sync_playwright() as playwright:
        flags = headless_chromium_flags()
        browser = playwright.chromium.launch(executable_path=chromium, headless=True, args=flags)
        try:
            for suffix, fps in (("", None), ("_15fps", 15), ("_camera_off", 0), ("_loaded", None)):
                with _busy(2 if suffix == "_loaded" else 0):
                    rtf, per_s, dropped = _watched(browser, fps, episodes)
                figures[f"monitor_connected_rtf{suffix}"] = round(rtf, 4)
                if fps != 0:
                    figures[f"monitor_connected_frames_per_s{suffix}"] = round(per_s, 3)
                    figures[f"monitor_connected_frames_dropped{suffix}"] = dropped
        finally:
            browser.close()
    return figures


if __name__ == "__main__":
    print(json.dumps(measure("--quick" in sys.argv[1:]), indent=2))
