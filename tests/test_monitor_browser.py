"""The live monitor in a real browser: Playwright for Python driving Debian's chromium.

Playwright's own browser download cannot work offline, so the test launches the system's
``chromium`` (``.ci/run`` installs it with apt-get when it runs as root); where chromium or
Playwright is missing the tests are skipped, saying so. Nothing here waits on the wall clock
but Playwright's wait-for-a-condition: the run starts once the page has connected
(``--monitor-start-on-connect``) and is paced (``--monitor-speed``) so that a node stays running
for seconds while the page watches it.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

sync_api = pytest.importorskip(
    "playwright.sync_api", reason="Playwright is not installed (pip install playwright)"
)
pytest.importorskip("starlette", reason="the monitor's extra is not installed: pip install '.[monitor]'")
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None:
    pytest.skip(
        "Debian's chromium is not installed (apt-get install chromium; .ci/run does it as root)",
        allow_module_level=True,
    )

#: Chromium's flags for a machine without network: no sandbox as root, no background traffic.
FLAGS = [
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    *(["--no-sandbox"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []),
]
WAIT_MS = 60_000  # the longest any condition may take on a loaded machine

TREE = """\
version: 1
name: watched
root:
  sequence:
    name: main
    children:
      - wait: {seconds: 1.0, name: first}
      - wait: {seconds: 0.1, name: second}
"""


@pytest.fixture(scope="module")
def browser() -> Iterator[object]:
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, headless=True, args=FLAGS)
        yield browser
        browser.close()


def hrc(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "hrc", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )


def url_of(proc: subprocess.Popen[str]) -> str:
    assert proc.stdout is not None
    line = proc.stdout.readline().strip()
    if not line.startswith("http://"):
        proc.kill()
        raise AssertionError(f"no URL from hrc: {line!r} {proc.communicate()[1]}")
    return line


def until_said(proc: subprocess.Popen[str], line: str) -> None:
    """Read hrc's stderr up to ``line`` (the process must be running)."""
    assert proc.stderr is not None
    seen = []
    for text in proc.stderr:
        if text.startswith(line):
            return
        seen.append(text)
    raise AssertionError(f"hrc never said {line!r}: {''.join(seen)}")


def test_the_page_shows_the_tree_and_a_node_changing_status_during_a_run(browser, tmp_path: Path):
    tree = tmp_path / "watched.yaml"
    tree.write_text(TREE)
    # 1 simulated second of `first` at a quarter of real time: running for 4 s of the page's time
    proc = hrc(
        "run", str(tree), "--monitor", "--monitor-start-on-connect", "--monitor-speed", "0.25", "--quiet"
    )
    try:
        url = url_of(proc)
        page = browser.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda error: errors.append(str(error)))
        page.goto(url)
        first = page.locator('.node[data-path="/main/first"]')
        # the tree is shown: every node of the file, by its path
        for path in ("/main", "/main/first", "/main/second"):
            page.wait_for_selector(f'.node[data-path="{path}"]', timeout=WAIT_MS)
        assert page.locator("#title").text_content() == "watched"
        # a node's status changes while the run goes: running (the running path), then success
        page.wait_for_selector('.node[data-path="/main/first"][data-status="RUNNING"]', timeout=WAIT_MS)
        assert page.locator('.node[data-path="/main"]').get_attribute("data-status") == "RUNNING"
        assert first.locator(".status").text_content() == "running"
        page.wait_for_selector('.node[data-path="/main/first"][data-status="SUCCESS"]', timeout=WAIT_MS)
        page.wait_for_selector('.node[data-path="/main"][data-status="SUCCESS"]', timeout=WAIT_MS)
        assert first.get_attribute("data-seen") == "RUNNING SUCCESS"
        assert proc.wait(timeout=WAIT_MS / 1000) == 0
        page.wait_for_selector('#connection:has-text("run ended")', timeout=WAIT_MS)
        assert not errors, errors
        page.close()
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()


def test_the_timeline_scrubs_through_a_replayed_run(browser, tmp_path: Path):
    log = tmp_path / "events.jsonl"
    done = subprocess.run(
        [sys.executable, "-m", "hrc", "run", "assembly_demo", "--log", str(log), "--quiet"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    events = [json.loads(line) for line in log.read_text().splitlines()]
    # the moment just after the root started: it is running there, and succeeded by the end
    started = next(
        i for i, e in enumerate(events) if e.get("path") == "/assembly" and e.get("to") == "RUNNING"
    )
    proc = hrc("replay", str(log), "--monitor")
    try:
        page = browser.new_page()
        page.goto(url_of(proc))
        root = '.node[data-path="/assembly"]'
        page.wait_for_selector(f'{root}[data-status="SUCCESS"]', timeout=WAIT_MS)  # a replay opens at its end
        assert page.locator("#timeline").get_attribute("max") == str(len(events))
        page.locator("#timeline").fill(str(started + 1))  # as a person drags the slider there
        page.wait_for_selector(f'{root}[data-status="RUNNING"]', timeout=WAIT_MS)
        assert page.locator("#position").text_content() == f"event {started + 1} of {len(events)}"
        page.locator("#timeline").fill("0")
        page.wait_for_selector(f'{root}[data-status="INVALID"]', timeout=WAIT_MS)
        assert "assembly_demo" in (page.locator("#title").text_content() or "")
        page.close()
    finally:
        until_said(proc, "hrc: serving the replay until Ctrl-C")  # then a signal ends it
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=WAIT_MS / 1000) == 0
        proc.communicate()
