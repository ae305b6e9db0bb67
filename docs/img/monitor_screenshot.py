"""Take the README's screenshot of the live monitor: ``python docs/img/monitor_screenshot.py``.

Runs a shipped tree with a scene under ``hrc run --monitor`` (paced to real time, started once
the page is open), opens the page in Debian's chromium through Playwright, waits until the page
shows the camera, a running node, a skill's measurements and a decision, and saves
``docs/img/monitor.png`` (in 256 colours if it would be over 300 kB). Needs the test extra and
chromium (``apt-get install chromium``).
"""

from __future__ import annotations

import io
import shutil
import subprocess
import sys
from pathlib import Path

from PIL import Image
from playwright.sync_api import sync_playwright

from hrc.orchestrator.monitor import headless_chromium_flags

OUT = Path(__file__).with_name("monitor.png")
MAX_BYTES = 300_000
TREE = "birdhouse_handover"


def main() -> int:
    chromium = shutil.which("chromium")
    if chromium is None:
        print("needs Debian's chromium: apt-get install chromium", file=sys.stderr)
        return 2
    args = ["run", TREE, "--monitor", "--monitor-speed", "1", "--quiet"]  # a paced run waits for the page
    proc = subprocess.Popen([sys.executable, "-m", "hrc", *args], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        url = proc.stdout.readline().strip()
        with sync_playwright() as playwright:
            flags = headless_chromium_flags()
            browser = playwright.chromium.launch(executable_path=chromium, headless=True, args=flags)
            page = browser.new_page(viewport={"width": 1280, "height": 920})
            page.goto(url)
            for selector in ("#camera:not([hidden])", "#decisions .reward", "#skills tbody td:not(.note)"):
                page.wait_for_selector(selector, timeout=120_000)
            running_leaf = """() => { const m = window.hrcMonitor, s = m.statusesAt(m.state.position);
                return [...m.state.nodes.values()]
                    .some((n) => n.item.kind === "leaf" && s.get(n.path) === "RUNNING"); }"""
            page.wait_for_function(running_leaf, timeout=120_000)
            png = page.screenshot()
            browser.close()
    finally:
        proc.terminate()
        proc.wait()
    image = Image.open(io.BytesIO(png)).convert("RGB")
    image.save(OUT, optimize=True)
    if OUT.stat().st_size > MAX_BYTES:  # a palette of 256 colours, for the README's sake
        image.quantize(colors=256, method=Image.Quantize.FASTOCTREE).save(OUT, optimize=True)
    print(f"{OUT}: {OUT.stat().st_size} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
