"""What the browser tests share: Debian's chromium through Playwright, and ``hrc`` run as a
process whose page the browser opens::

    from browser import WAIT_MS, hrc, url_of, until_said

    def test_it(browser):                  # the fixture (tests/conftest.py): one chromium a module
        proc = hrc("run", "assembly_demo", "--monitor", "--monitor-start-on-connect")
        page = browser.new_page(); page.goto(url_of(proc))

    def test_a_replay(browser, tmp_path):  # `hrc replay LOG --monitor`, stopped by Ctrl-C at the end
        with replaying(browser, log) as page:
            page.wait_for_selector(".node")

Playwright's own browser download cannot work offline, so the tests launch the system's
``chromium`` (``.ci/run`` installs it with apt-get when it runs as root); where chromium or
Playwright is missing, importing this module skips the test module, saying so. Nothing waits on
the wall clock but Playwright's wait-for-a-condition.
"""

from __future__ import annotations

import contextlib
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
from hrc.orchestrator.monitor import headless_chromium_flags  # noqa: E402 - after the skips above

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None:
    pytest.skip(
        "Debian's chromium is not installed (apt-get install chromium; .ci/run does it as root)",
        allow_module_level=True,
    )

WAIT_MS = 60_000  # the longest any condition may take on a loaded machine


def launch() -> Iterator[object]:
    """A headless chromium, for the ``browser`` fixture of tests/conftest.py."""
    with sync_api.sync_playwright() as playwright:
        flags = headless_chromium_flags()
        browser = playwright.chromium.launch(executable_path=CHROMIUM, headless=True, args=flags)
        yield browser
        browser.close()


@contextlib.contextmanager
def running(*args: str) -> Iterator[subprocess.Popen[str]]:
    """``hrc ARGS`` as a process for the block (:func:`hrc`); killed at the end if it still runs
    (the test failed before it ended), its pipes read."""
    proc = hrc(*args)
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()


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


def logged(path: Path, *args: str) -> Path:
    """Run ``hrc run ARGS --log path`` (quietly) and return the log's path."""
    done = subprocess.run(
        [sys.executable, "-m", "hrc", "run", *args, "--log", str(path), "--quiet"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    return path


def watch_errors(page: object) -> list[str]:
    """The page's uncaught errors and console errors, as they come."""
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.on("console", lambda message: errors.append(message.text) if message.type == "error" else None)
    return errors


def stop(proc: subprocess.Popen[str], said: str | None = None) -> int | None:
    """End ``proc``: once it has said ``said`` on stderr (if it still runs), by Ctrl-C; its exit code."""
    if proc.poll() is None:
        if said is not None:
            until_said(proc, said)
        proc.send_signal(signal.SIGINT)
    try:
        code = proc.wait(timeout=WAIT_MS / 1000)
    except subprocess.TimeoutExpired:
        proc.kill()
        code = None
    proc.communicate()
    return code


@contextlib.contextmanager
def replaying(browser: object, log: Path, *args: str) -> Iterator[object]:
    """A page of ``hrc replay LOG --monitor ARGS`` (its URL opened); at the end the page must have
    had no error, and the replay ends on Ctrl-C with exit code 0."""
    proc = hrc("replay", str(log), "--monitor", *args)
    ok = False
    try:
        page = browser.new_page(viewport={"width": 1280, "height": 860})
        errors = watch_errors(page)
        page.goto(url_of(proc))
        yield page
        assert not errors, errors
        page.close()
        ok = True
    finally:
        code = stop(proc, "hrc: serving the replay until Ctrl-C" if ok else None)
    assert code == 0
