"""The live monitor without a browser: the hub, the runner's hooks, the log reader, the server's
gate and websocket (Starlette's TestClient), and the command line's options and errors.

The page itself, in a real browser, is tests/test_monitor_browser.py.
"""

from __future__ import annotations

import io
import json
import socket
import sys
import urllib.error
import urllib.request
from argparse import Namespace
from pathlib import Path

import pytest

pytest.importorskip("starlette", reason="the monitor's extra is not installed: pip install '.[monitor]'")
pytest.importorskip("starlette.testclient", reason="Starlette's TestClient needs httpx2 (in the test extra)")

from cli_run import hrc
from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from hrc.errors import UsageError
from hrc.orchestrator import MemoryWorld, Runner, load_tree, load_tree_text
from hrc.orchestrator.cli.monitor_options import LiveMonitor, check_monitor_options
from hrc.orchestrator.monitor import (
    Hub,
    LiveWatcher,
    LogError,
    live_hub,
    read_log,
    replay_hub,
    start_server,
)
from hrc.orchestrator.monitor.server import build_app, is_loopback

TREE = """\
version: 1
name: watched
root:
  sequence:
    name: main
    children:
      - wait: {seconds: 0.1}
"""


COUNTER = """\
version: 1
name: counter
blackboard: {n: 0}
root:
  sequence:
    name: main
    children:
      - set: {key: n, value: 1}
      - wait: {seconds: 0.02}
      - set: {key: n, value: 2}
"""


def watched_run(tree_text: str = TREE, **watcher) -> tuple[Hub, str]:
    """A run of ``tree_text`` with a watcher on a hub, and the event log the same run wrote."""
    tree = load_tree_text(tree_text)
    hub = live_hub(tree, MemoryWorld())
    watch = LiveWatcher(hub, **watcher)
    log = io.StringIO()
    Runner(tree, log=log, on_event=watch.on_event, on_tick=watch.on_tick).run()
    return hub, log.getvalue()


# -- the hub and the runner's hooks --------------------------------------------------------------
def test_the_hub_holds_exactly_what_the_log_writes():
    hub, log = watched_run()
    texts, cursor = hub.since(0) or ([], 0)
    assert [json.loads(t) for t in texts] == [json.loads(line) for line in log.splitlines()]
    assert cursor == len(hub) == len(texts) and hub.since(cursor) == ([], cursor)


def test_without_a_page_the_watcher_neither_snapshots_nor_renders():
    hub, _ = watched_run()
    texts, _ = hub.since(0) or ([], 0)
    assert not any(json.loads(t)["event"] == "blackboard" for t in texts)
    assert hub.frame() == (None, 0)


def test_the_blackboard_reaches_the_page_as_the_runs_own_changes():
    tree = load_tree_text(COUNTER)
    hub = live_hub(tree, MemoryWorld())
    hub.connect()  # a page is there: still no snapshots of the monitor's own
    watch = LiveWatcher(hub)
    log = io.StringIO()
    Runner(tree, log=log, on_event=watch.on_event, on_tick=watch.on_tick).run()
    events = [json.loads(t) for t in (hub.since(0) or ([], 0))[0]]
    assert events == [json.loads(line) for line in log.getvalue().splitlines()]
    assert not [e for e in events if e["event"] == "blackboard"]
    sets = [e for e in events if e["event"] == "blackboard_set"]
    assert events[0]["blackboard"] == {"n": 0}
    # the key the tree writes, each time it writes it, at the tick it wrote it
    assert [(e["tick"], e["set"], e["unset"]) for e in sets] == [(1, {"n": 1}, []), (2, {"n": 2}, [])]


def test_the_camera_renders_a_jpeg_only_while_a_page_is_connected():
    from hrc.scenes.world import MujocoWorld

    tree = load_tree("pick_and_handover")
    world = MujocoWorld("workcell_demo", physics="kinematic")
    hub = live_hub(tree, world)
    assert "overview" in hub.info["cameras"] and hub.info["camera"] == "overview"
    watch = LiveWatcher(hub)
    runner = Runner(tree, world, on_event=watch.on_event, on_tick=watch.on_tick, time_limit_s=0.1)
    runner.run()
    assert hub.frame() == (None, 0)
    hub.connect()
    runner.run()
    watch.close()
    frame, number = hub.frame()
    assert number >= 1 and frame is not None and frame[:2] == b"\xff\xd8"  # a JPEG


def test_a_full_hub_folds_its_oldest_events_into_the_state_they_left():
    hub = Hub(max_events=4)
    events = [
        {"event": "episode_start", "episode": 0, "blackboard": {"n": 1}},
        {"event": "status", "path": "/a", "to": "RUNNING"},
        {"event": "status", "path": "/a/b", "to": "SUCCESS"},
        {"event": "status", "path": "/a", "to": "SUCCESS"},
        {"event": "episode_end", "blackboard": {"n": 2}},
    ]
    for event in events:
        hub.push(json.dumps(event))
    base, kept, first, cursor = hub.start()
    assert first + len(kept) == cursor == 5 and len(kept) < 5
    assert base["statuses"] == {"/a": "RUNNING"} and base["blackboard"] == {"n": 1}  # the two folded
    assert hub.since(0) is None  # a page behind the cut starts again
    assert Hub(max_events=4).since(0) == ([], 0)


def test_bad_watcher_settings_are_refused():
    with pytest.raises(ValueError, match="fps must be > 0"):
        LiveWatcher(Hub(), fps=0)


# -- reading a log -------------------------------------------------------------------------------
def test_a_runs_log_reads_back(tmp_path):
    path = tmp_path / "events.jsonl"
    from hrc.orchestrator import run

    run(load_tree("assembly_demo"), episodes=2, log=path)
    log = read_log(path)
    assert log.tree == "assembly_demo" and log.episodes == 2
    assert len(log.events) == len(path.read_text().splitlines())
    assert "/assembly/robot/for_each" in log.paths


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ('{"t":0,"tick":0,"episode":0,"event":"status"', "2:45: error: not JSON: Expecting ',' delimiter"),
        ("[1, 2]", "2:1: error: expected an event object {...}, got list"),
        ('{"t":NaN,"tick":0,"episode":0,"event":"x"}', "2:1: error: NaN is not JSON"),
        ('{"tick":0,"episode":0,"event":"x"}', "2:1: error: the event has no 't'; is this a log written by"),
        (
            '{"t":0,"tick":"1","episode":0,"event":"x"}',
            "2:1: error: 'tick' should be a whole number, got \"1\"",
        ),
        (
            '{"t":0,"tick":1,"episode":0,"event":"status","to":"RUNNING"}',
            "a status event needs 'path' as text",
        ),
    ],
)
def test_a_bad_line_is_named_at_its_place(tmp_path, line, message):
    path = tmp_path / "events.jsonl"
    path.write_text('{"t":0,"tick":0,"episode":0,"event":"episode_start","tree":"t"}\n' + line + "\n")
    with pytest.raises(LogError) as info:
        read_log(path)
    assert message in str(info.value) and str(info.value).startswith(str(path))


def test_a_line_nested_past_the_interpreters_stack_is_named_at_its_place(tmp_path, capsys):
    path = tmp_path / "events.jsonl"
    deep = '{"t":0,"tick":0,"episode":0,"event":"x","v":' + "[" * 200_000 + "]" * 200_000 + "}"
    path.write_text('{"t":0,"tick":0,"episode":0,"event":"episode_start","tree":"t"}\n' + deep + "\n")
    code, _, err = hrc(capsys, "replay", str(path))
    assert code == 2 and f"{path}:2:1: error: not an event: JSON nested too deeply" in err
    assert "Traceback" not in err and "RecursionError" not in err


def test_a_logs_tree_name_and_file_name_reach_the_terminal_escaped(tmp_path, capsys):
    # a log (or its name) from anyone: ESC and BEL never reach the terminal as control characters
    path = tmp_path / "ev\x1b[2Jil.jsonl"
    path.write_text('{"t":0,"tick":0,"episode":0,"event":"episode_start","tree":"t\\u001b]0;owned\\u0007"}\n')
    code, out, err = hrc(capsys, "replay", str(path))
    assert code == 0, err
    assert "\x1b" not in out + err and "\x07" not in out + err
    assert "ev\\x1b[2Jil.jsonl" in out and "t\\x1b]0;owned\\x07" in out + err


def test_an_empty_or_binary_log_is_refused(tmp_path):
    empty = tmp_path / "empty.jsonl"
    empty.write_text("\n")
    with pytest.raises(LogError, match="1:1: error: the file has no events"):
        read_log(empty)
    binary = tmp_path / "binary.jsonl"
    binary.write_bytes(b"\xff\xfe\n")
    with pytest.raises(LogError, match="1:1: error: not UTF-8 text"):
        read_log(binary)


def test_replay_without_monitor_checks_the_log(capsys, tmp_path):
    path = tmp_path / "events.jsonl"
    assert hrc(capsys, "run", "assembly_demo", "--log", str(path), "--quiet")[0] == 0
    code, out, err = hrc(capsys, "replay", str(path))
    assert code == 0, err
    assert out.startswith(f"{path}: ") and "1 episode of assembly_demo; give --monitor" in out


def test_replay_of_a_bad_log_exits_2_at_the_bad_line(capsys, tmp_path):
    path = tmp_path / "events.jsonl"
    path.write_text("not json\n")
    code, out, err = hrc(capsys, "replay", str(path), "--monitor")
    assert code == 2 and out == ""
    assert f"{path}:1:1: error: not JSON: Expecting value" in err and "Traceback" not in err
    code, _, err = hrc(capsys, "replay", str(tmp_path / "missing.jsonl"))
    assert code == 2 and "cannot read" in err and "missing.jsonl" in err


def test_replay_with_the_wrong_tree_says_so(capsys, tmp_path):
    path = tmp_path / "events.jsonl"
    assert hrc(capsys, "run", "assembly_demo", "--log", str(path), "--quiet")[0] == 0
    code, _, err = hrc(capsys, "replay", str(path), "--tree", "pick_and_handover")
    assert code == 2
    assert "is not a run of" in err and "its nodes are under '/assembly'" in err and "--tree FILE" in err


def test_replay_of_an_unshipped_tree_draws_it_from_the_log(capsys, tmp_path):
    tree = tmp_path / "mine.yaml"
    tree.write_text(TREE)
    path = tmp_path / "events.jsonl"
    assert hrc(capsys, "run", str(tree), "--log", str(path), "--quiet")[0] == 0
    code, _, err = hrc(capsys, "replay", str(path))
    assert code == 0 and "tree 'watched' is not a shipped tree" in err and "give --tree FILE" in err
    assert hrc(capsys, "replay", str(path), "--tree", str(tree))[0] == 0


# -- the server ----------------------------------------------------------------------------------
def test_the_page_and_its_assets_are_served():
    client = TestClient(build_app(Hub()))
    page = client.get("/")
    assert (
        page.status_code == 200 and "monitor.js" in page.text and "text/html" in page.headers["content-type"]
    )
    assert client.get("/monitor.js").status_code == 200 and client.get("/monitor.css").status_code == 200


def test_a_page_gets_the_tree_the_history_and_then_each_new_event():
    hub, _ = watched_run()
    with TestClient(build_app(hub)).websocket_connect("/ws") as ws:
        hello = ws.receive_json()
        assert hello["type"] == "hello" and hello["mode"] == "live" and hello["title"] == "watched"
        assert hello["tree"]["roots"][0]["path"] == "/main" and hello["from"] == 0
        history = ws.receive_json()
        assert history["type"] == "events" and history["events"][0]["event"] == "episode_start"
        n = len(history["events"])
        told = ws.receive_json()  # what the run thread tells besides events: the debugger, the pace
        assert told["type"] == "monitor" and told["debug"] == {"paused": False, "breakpoints": []}
        assert told["pace"]["speed"] is None
        hub.push(json.dumps({"t": 9.0, "tick": 9, "episode": 0, "event": "note"}))
        news = ws.receive_json()
        assert news == {
            "type": "events",
            "from": n,
            "events": [{"t": 9.0, "tick": 9, "episode": 0, "event": "note"}],
        }
        hub.put_frame(b"\xff\xd8jpeg")
        assert ws.receive_bytes() == b"\xff\xd8jpeg"
        hub.finish()
        assert ws.receive_json() == {"type": "state", "finished": True}
        assert hub.clients == 1
    assert hub.connected.is_set()


def test_a_page_picks_the_camera():
    hub = Hub({"cameras": ["overview", "teacher_view"]})
    with TestClient(build_app(hub)).websocket_connect("/ws") as ws:
        ws.receive_json()
        ws.send_json({"camera": "teacher_view"})
        ws.send_json({"camera": "no_such_camera"})
        hub.push(json.dumps({"t": 0, "tick": 0, "episode": 0, "event": "x"}))
        ws.receive_json()  # the commands before this event have been read by now
    assert hub.camera == "teacher_view"


def test_a_replay_hub_holds_the_whole_log(tmp_path):
    path = tmp_path / "events.jsonl"
    from hrc.orchestrator import run

    run(load_tree("assembly_demo"), log=path)
    log = read_log(path)
    hub = replay_hub(log, load_tree("assembly_demo"))
    assert hub.finished and len(hub) == len(log.events) and hub.info["mode"] == "replay"
    with TestClient(build_app(hub)).websocket_connect("/ws") as ws:
        assert ws.receive_json()["finished"] is True
        assert len(ws.receive_json()["events"]) == len(log.events)


def test_with_a_token_everything_else_is_refused():
    client = TestClient(build_app(Hub(), token="s3cret"))
    refused = client.get("/")
    assert refused.status_code == 403 and "needs the token in its URL" in refused.text
    assert client.get("/wrong/").status_code == 403 and client.get("/monitor.js").status_code == 403
    assert client.get("/s3cret/").status_code == 200 and client.get("/s3cret/monitor.js").status_code == 200
    assert client.get("/s3cret", follow_redirects=False).headers["location"] == "/s3cret/"
    with pytest.raises(WebSocketDisconnect) as info, client.websocket_connect("/ws"):
        pass
    assert info.value.code == 1008
    with client.websocket_connect("/s3cret/ws") as ws:
        assert ws.receive_json()["type"] == "hello"


def test_another_host_name_or_a_foreign_page_is_refused():
    client = TestClient(build_app(Hub(), hosts={"127.0.0.1"}), base_url="http://127.0.0.1:8000")
    assert client.get("/").status_code == 200
    refused = client.get("/", headers={"host": "evil.example:8000"})
    assert refused.status_code == 403 and "not evil.example:8000" in refused.text
    ours = {"host": "127.0.0.1:8000"}
    with pytest.raises(WebSocketDisconnect) as info:
        with client.websocket_connect("/ws", headers={**ours, "origin": "http://evil.example"}):
            pass
    assert info.value.code == 1008 and "a page of http://evil.example may not read" in info.value.reason
    with client.websocket_connect("/ws", headers={**ours, "origin": "http://127.0.0.1:8000"}) as ws:
        assert ws.receive_json()["type"] == "hello"


@pytest.mark.parametrize(
    ("host", "loopback"),
    [("127.0.0.1", True), ("127.3.4.5", True), ("::1", True), ("localhost", True), ("0.0.0.0", False),
     ("::", False), ("192.168.1.20", False), ("monitor.example", False)],
)  # fmt: skip
def test_only_loopback_goes_without_a_token(host, loopback):
    assert is_loopback(host) is loopback


def test_a_real_server_with_a_token_refuses_a_request_without_it():
    server = start_server(Hub(), "127.0.0.1", 0, token="tok3n")
    try:
        assert server.url == f"http://127.0.0.1:{server.port}/tok3n/"
        with urllib.request.urlopen(server.url, timeout=10) as answer:
            assert answer.status == 200
        with pytest.raises(urllib.error.HTTPError) as info:
            urllib.request.urlopen(f"http://127.0.0.1:{server.port}/", timeout=10)
        assert info.value.code == 403
    finally:
        server.close()
    assert not server.thread.is_alive()


# -- the command line ----------------------------------------------------------------------------
def test_run_with_monitor_prints_the_url_on_a_line_of_its_own_first(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    code, out, err = hrc(capsys, "run", str(tree), "--monitor")
    assert code == 0, err
    first, *rest = out.splitlines()
    assert first.startswith("http://127.0.0.1:") and first.endswith("/") and " " not in first
    assert rest[-1].startswith("watched: 1/1 episodes succeeded")


def test_a_monitor_option_without_monitor_is_refused(capsys):
    code, _, err = hrc(capsys, "run", "assembly_demo", "--monitor-wait")
    assert code == 2 and "--monitor-wait is an option of the live monitor; give --monitor too" in err
    code, _, err = hrc(capsys, "run", "assembly_demo", "--monitor", "--monitor-port", "70000")
    assert code == 2 and "expected a port from 0 (any free port) to 65535, got 70000" in err
    code, _, err = hrc(capsys, "run", "assembly_demo", "--monitor", "--monitor-speed", "0")
    assert code == 2 and "expected a speed from 0.01 to 1000" in err
    code, _, err = hrc(capsys, "run", "assembly_demo", "--monitor-paused")
    assert code == 2 and "--monitor-paused is an option of the live monitor; give --monitor too" in err


def test_a_paced_run_a_paused_one_and_a_web_participant_wait_for_the_first_page():
    def args(**given: object) -> Namespace:
        options = {"monitor": True, "monitor_host": "127.0.0.1", "monitor_port": 0, "monitor_speed": None}
        options |= {"monitor_start_on_connect": False, "monitor_paused": False, "monitor_wait": False}
        return Namespace(**(options | {"participant": None} | given))

    assert not LiveMonitor.waits_for_a_page(args())  # unpaced: it starts at once, as before
    for given in ({"monitor_speed": 1.0}, {"monitor_paused": True}, {"monitor_start_on_connect": True}):
        assert LiveMonitor.waits_for_a_page(args(**given)), given
    web = args(monitor=False, participant="web")
    check_monitor_options(web, run=True)  # a person at the page: the monitor opens, paced at real time
    assert web.monitor and web.monitor_speed == 1.0 and LiveMonitor.waits_for_a_page(web)
    slow = args(monitor=False, participant="web", monitor_speed=0.5)
    check_monitor_options(slow, run=True)
    assert slow.monitor_speed == 0.5


def test_a_port_in_use_exits_2_naming_it(capsys):
    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen(1)
    port = taken.getsockname()[1]
    try:
        code, out, err = hrc(capsys, "run", "assembly_demo", "--monitor", "--monitor-port", str(port))
    finally:
        taken.close()
    assert code == 2 and out == ""
    assert f"the monitor cannot listen on 127.0.0.1:{port}: Address already in use" in err
    assert "give another --monitor-port, or 0 for a free one" in err


def test_without_the_extra_the_monitor_says_what_to_install(monkeypatch, capsys):
    import hrc.orchestrator.monitor as package

    monkeypatch.delitem(sys.modules, "hrc.orchestrator.monitor.server", raising=False)
    monkeypatch.delattr(package, "server", raising=False)
    monkeypatch.setitem(sys.modules, "uvicorn", None)  # `import uvicorn` fails as if not installed
    with pytest.raises(UsageError, match=r"pip install 'hrc-orchestrator\[monitor\]'"):
        start_server(Hub())
    code, _, err = hrc(capsys, "run", "assembly_demo", "--monitor")
    assert code == 2 and "uvicorn is missing" in err and "Traceback" not in err


def test_the_page_has_no_html_from_the_run():
    # every text of the run reaches the page as textContent: innerHTML would let a log inject markup
    static = Path(__file__).parents[1] / "orchestrator" / "monitor" / "static"
    for name in ("monitor.js", "graph.js", "person.js"):
        script = (static / name).read_text()
        assert "innerHTML" not in script and "insertAdjacentHTML" not in script and "eval(" not in script, (
            name
        )


def test_monitor_wait_serves_after_the_run_until_a_signal_and_keeps_the_runs_code(tmp_path):
    import signal
    import subprocess

    tree = tmp_path / "fails.yaml"
    tree.write_text("version: 1\nname: fails\nroot: {always_failure: {reason: nope}}\n")
    proc = subprocess.Popen(
        [sys.executable, "-m", "hrc", "run", str(tree), "--monitor", "--monitor-wait", "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None and proc.stderr is not None
        url = proc.stdout.readline().strip()
        assert proc.stdout.readline().startswith("fails: 0/1 episodes succeeded")
        said = proc.stderr.readline()
        assert said == f"hrc: the run has ended; the monitor serves on at {url} until Ctrl-C\n"
        with urllib.request.urlopen(url, timeout=30) as answer:  # still serving after the run
            assert answer.status == 200
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=60) == 1  # the run's code: its episode failed
    finally:
        if proc.poll() is None:
            proc.kill()
        _, err = proc.communicate()
    assert "Traceback" not in err


def test_a_signal_while_waiting_for_a_page_stops_the_run_before_it_starts(tmp_path):
    import signal
    import subprocess

    tree = tmp_path / "t.yaml"
    tree.write_text(TREE)
    report = tmp_path / "report.json"
    args = ["run", str(tree), "--monitor", "--monitor-start-on-connect", "--report", str(report)]
    proc = subprocess.Popen(
        [sys.executable, "-m", "hrc", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout is not None and proc.stderr is not None
        url = proc.stdout.readline().strip()
        assert proc.stderr.readline() == f"hrc: the run starts once a page has opened {url}\n"
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=60) == 143
    finally:
        if proc.poll() is None:
            proc.kill()
        _, err = proc.communicate()
    assert "Traceback" not in err
    summary = json.loads(report.read_text())["summary"]
    assert summary["episodes"] == 0 and summary["stopped_by"] == "terminated"
