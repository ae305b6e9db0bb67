"""The live monitor in a real browser: Playwright for Python driving Debian's chromium (see
tests/browser.py). Nothing here waits on the wall clock but Playwright's wait-for-a-condition: the
run starts once the page has connected (``--monitor-start-on-connect``, implied by a pace and by
``--monitor-paused``) and is paced (``--monitor-speed``) so that a node stays running for seconds
while the page watches it. The tree is drawn as a graph (graph.js): a box ``.node[data-path]``
per node, with its status in ``data-status``.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest
from browser import WAIT_MS, hrc, logged, replaying, running, stop, url_of, watch_errors

from hrc.orchestrator import load_tree
from hrc.orchestrator.export import to_json

TREES = Path(__file__).resolve().parents[1] / "trees"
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

# one status event a tick (the repeat starts `beat` again each tick), for a minute of page time
TICKER = """\
version: 1
name: ticker
root:
  sequence:
    name: main
    children:
      - repeat: {name: loop, times: 75, child: {always_success: {name: beat}}}
      - wait: {seconds: 0.1, name: last}
"""

# a key written twice, read by a check: its value at each moment of the replay
COUNTING = """\
version: 1
name: counting
blackboard: {count: 0}
root:
  sequence:
    name: main
    children:
      - set: {name: one, key: count, value: 1}
      - wait: {seconds: 0.1, name: between}
      - set: {name: two, key: count, value: 2}
      - check: {name: is_two, key: count, op: "==", value: 2}
"""


def events_of(log: Path) -> list[dict]:
    return [json.loads(line) for line in log.read_text().splitlines()]


@pytest.fixture(scope="module")
def demo_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A log of three episodes of the shipped assembly_demo."""
    return logged(
        tmp_path_factory.mktemp("demo") / "demo.jsonl", str(TREES / "assembly_demo.yaml"), "--episodes", "3"
    )


@pytest.fixture(scope="module")
def counting(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """The tree COUNTING and a log of a run of it."""
    folder = tmp_path_factory.mktemp("counting")
    tree = folder / "counting.yaml"
    tree.write_text(COUNTING)
    return tree, logged(folder / "counting.jsonl", str(tree))


def test_the_page_shows_the_tree_and_a_node_changing_status_during_a_run(browser, tmp_path: Path):
    tree = tmp_path / "watched.yaml"
    tree.write_text(TREE)
    # 1 simulated second of `first` at a quarter of real time: running for 4 s of the page's time
    with running(
        "run", str(tree), "--monitor", "--monitor-start-on-connect", "--monitor-speed", "0.25", "--quiet"
    ) as proc:
        url = url_of(proc)
        page = browser.new_page()
        errors = watch_errors(page)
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
        # the edge into the running node stands out with it
        assert (
            page.locator('#graph path.edge[data-to="/main/first"]').get_attribute("data-status") == "RUNNING"
        )
        page.wait_for_selector('.node[data-path="/main/first"][data-status="SUCCESS"]', timeout=WAIT_MS)
        page.wait_for_selector('.node[data-path="/main"][data-status="SUCCESS"]', timeout=WAIT_MS)
        assert first.get_attribute("data-seen") == "RUNNING SUCCESS"
        assert proc.wait(timeout=WAIT_MS / 1000) == 0
        page.wait_for_selector('#connection:has-text("run ended")', timeout=WAIT_MS)
        assert not errors, errors
        page.close()


def test_the_timeline_scrubs_through_a_replayed_run(browser, demo_log: Path):
    events = events_of(demo_log)
    # the moment just after the root started: it is running there, and succeeded by the end
    started = next(
        i for i, e in enumerate(events) if e.get("path") == "/assembly" and e.get("to") == "RUNNING"
    )
    with replaying(browser, demo_log) as page:
        root = '.node[data-path="/assembly"]'
        page.wait_for_selector(f'{root}[data-status="SUCCESS"]', timeout=WAIT_MS)  # a replay opens at its end
        assert page.locator("#timeline").get_attribute("max") == str(len(events))
        page.locator("#timeline").fill(str(started + 1))  # as a person drags the slider there
        page.wait_for_selector(f'{root}[data-status="RUNNING"]', timeout=WAIT_MS)
        assert page.locator("#position").text_content() == f"event {started + 1} of {len(events)}"
        page.locator("#timeline").fill("0")
        page.wait_for_selector(f'{root}[data-status="INVALID"]', timeout=WAIT_MS)
        assert page.locator(f"{root} .status").text_content() == "idle"
        assert "assembly_demo" in (page.locator("#title").text_content() or "")


def boxes(page) -> dict[str, dict]:
    """Each box shown: its path -> its rectangle on the page, its classes."""
    return page.evaluate(
        """() => Object.fromEntries([...document.querySelectorAll("#graph .node")]
            .filter((e) => !e.hidden)
            .map((e) => { const r = e.getBoundingClientRect();
                return [e.dataset.path, {x: r.x, y: r.y, w: r.width, h: r.height, cls: e.className}]; }))"""
    )


def test_the_graph_draws_the_tree_top_down_collapses_and_finds_nodes(browser, demo_log: Path):
    items: dict[str, dict] = {}
    parents: dict[str, str] = {}
    stack = list(to_json(load_tree("assembly_demo"))["roots"])
    while stack:
        item = stack.pop()
        items[item["path"]] = item
        for child in item["children"]:
            parents[child["path"]] = item["path"]
            stack.append(child)
    with replaying(browser, demo_log) as page:
        page.wait_for_selector('.node[data-path="/assembly"][data-status="SUCCESS"]', timeout=WAIT_MS)
        shown = boxes(page)
        assert set(shown) == set(items)  # a box per node of the file
        assert page.locator("#graph path.edge").count() == len(items) - 1  # an edge into each but the root
        for path, parent in parents.items():  # top-down: a child's box below its parent's
            assert shown[path]["y"] > shown[parent]["y"] + shown[parent]["h"], path
        for path, item in items.items():  # children left to right, the parent centred over them
            kids = [shown[c["path"]] for c in item["children"]]
            assert all(a["x"] + a["w"] <= b["x"] for a, b in itertools.pairwise(kids)), path
            if kids:
                middle = (kids[0]["x"] + kids[0]["w"] / 2 + kids[-1]["x"] + kids[-1]["w"] / 2) / 2
                assert abs(shown[path]["x"] + shown[path]["w"] / 2 - middle) < 1.5, path
        # coloured by category, as BT.CPP and Groot2 tell nodes
        fetch = "/assembly/robot/for_each/fetch_part"
        for path, category in {
            "/assembly": "control",
            "/assembly/robot/for_each": "decorator",
            "/assembly/robot/confirm/check": "condition",
            "/assembly/person/set": "action",
            fetch: "subtree",
        }.items():
            assert f"cat-{category}" in shown[path]["cls"].split(), path
        # a port's whole text is in its tooltip
        port = page.locator(f'.node[data-path="{fetch}"] .port').first
        assert port.get_attribute("title") == "part = {part}"

        # collapsing hides what is below, and says how many; expanding shows it again
        below = [p for p in items if p.startswith(fetch + "/")]
        page.locator(f'.node[data-path="{fetch}"] .toggle').click()
        page.wait_for_selector(f'.node[data-path="{below[0]}"]', state="hidden", timeout=WAIT_MS)
        assert set(boxes(page)) == set(items) - set(below)
        assert (
            page.locator(f'.node[data-path="{fetch}"] .hidden-count').text_content()
            == f"{len(below)} nodes hidden"
        )
        assert page.locator("#graph path.edge").count() == len(items) - 1 - len(below)
        page.locator(f'.node[data-path="{fetch}"] .toggle').click()
        page.wait_for_selector(f'.node[data-path="{below[0]}"]', timeout=WAIT_MS)
        assert set(boxes(page)) == set(items)

        # search: highlights what matches, opens what hides it, says how many; Enter goes to one
        page.locator(f'.node[data-path="{fetch}"] .toggle').click()
        page.wait_for_selector(f'.node[data-path="{below[0]}"]', state="hidden", timeout=WAIT_MS)
        matches = {
            p
            for p, i in items.items()
            if any("handover" in (t or "").lower() for t in (i["type"], i["name"], p))
        }
        assert len(matches) >= 2
        page.locator("#tree-search").fill("HandOver")
        page.wait_for_selector(f'#tree-found:text-is("{len(matches)} found")', timeout=WAIT_MS)
        assert {p for p, b in boxes(page).items() if "match" in b["cls"].split()} == matches
        page.locator("#tree-search").press("Enter")
        page.wait_for_selector("#graph .node.current-match", timeout=WAIT_MS)
        assert page.locator("#graph .node.current-match").get_attribute("data-path") in matches
        page.locator("#tree-search").fill("")
        page.wait_for_function("!document.querySelector('#graph .node.match')", timeout=WAIT_MS)
        assert page.locator("#tree-found").text_content() == ""

        # zoom in, then fit the whole tree in the view (which scrolls both ways when it does not fit)
        width = boxes(page)["/assembly"]["w"]
        page.locator("#zoom-in").click()
        page.wait_for_selector('#zoom-reset:text-is("125%")', timeout=WAIT_MS)
        assert boxes(page)["/assembly"]["w"] == pytest.approx(width * 1.25, rel=0.02)
        page.locator("#zoom-fit").click()
        assert page.evaluate(
            """() => { const graph = document.querySelector("#graph"), drawing = graph.firstElementChild;
                return drawing.offsetWidth <= graph.clientWidth
                    && drawing.offsetHeight <= graph.clientHeight; }"""
        )


def cell(page, port: str) -> str:
    return page.locator(f'#node-ports tr[data-port="{port}"] td.value').text_content() or ""


def test_a_nodes_details_show_its_ports_values_and_activity_along_the_timeline(browser, counting):
    tree, log = counting
    events = events_of(log)
    sets = [i for i, e in enumerate(events) if e["event"] == "blackboard_set"]
    assert [events[i]["set"] for i in sets] == [{"count": 1}, {"count": 2}]
    # the wait's one run: from the tick it started to the tick it finished
    runs = [e for e in events if e.get("path") == "/main/between"]
    assert [e["to"] for e in runs] == ["RUNNING", "SUCCESS"]
    ticks = runs[1]["tick"] - runs[0]["tick"] + 1
    value = "document.querySelector('#node-ports tr[data-port=\"key\"] td.value').textContent === "
    with replaying(browser, log, "--tree", str(tree)) as page:
        page.wait_for_selector('.node[data-path="/main"][data-status="SUCCESS"]', timeout=WAIT_MS)
        page.locator('.node[data-path="/main/is_two"]').click()
        page.wait_for_selector("#node-details:not([hidden])", timeout=WAIT_MS)
        details = page.locator("#node-details")
        assert "/main/is_two" in (details.text_content() or "")
        assert cell(page, "key") == "2"  # the key's value at the end of the replay
        assert "key count" in (page.locator('#node-ports tr[data-port="key"] td.from').text_content() or "")
        assert cell(page, "value") == "2"  # a literal, as written
        assert page.locator("#break-toggle").is_hidden()  # breakpoints are for live runs
        # the value follows the timeline: before the second set, and before the first
        page.locator("#timeline").fill(str(sets[1]))
        page.wait_for_function(value + "'1'", timeout=WAIT_MS)
        page.locator("#timeline").fill(str(sets[0]))
        page.wait_for_function(value + "'0'", timeout=WAIT_MS)
        # another node: its status changes and its ticks, counted from them
        page.locator("#timeline").fill(str(len(events)))
        page.locator('.node[data-path="/main/between"]').click()
        page.wait_for_function(
            "document.querySelectorAll('#node-details .changes li').length === 2", timeout=WAIT_MS
        )
        first_number = page.locator("#node-ticks").text_content().split()[0]
        assert int(first_number) == ticks
        assert "RUNNING → SUCCESS" in (page.locator("#node-details .changes li").first.text_content() or "")
        assert "status changes" in (details.text_content() or "")
        assert cell(page, "seconds") == "0.1"


def test_the_blackboard_is_shown_at_every_event_of_a_replay(browser, counting):
    _, log = counting
    events = events_of(log)
    second = [i for i, e in enumerate(events) if e["event"] == "blackboard_set"][1]
    # no --tree: the tree is drawn from the log's node paths, each box under its parent
    with replaying(browser, log) as page:
        row = '#blackboard tr[data-key="count"] td:last-child'
        page.wait_for_selector(f'{row}:text-is("2")', timeout=WAIT_MS)
        page.locator("#timeline").fill(str(second))  # just before the event that sets 2
        page.wait_for_selector(f'{row}:text-is("1")', timeout=WAIT_MS)
        page.locator("#timeline").fill(str(second + 1))
        page.wait_for_selector(f'{row}:text-is("2")', timeout=WAIT_MS)
        assert page.locator('#blackboard tr[data-key="count"]').get_attribute("class") == "changed"
        assert page.locator("#tree-note").is_visible()
        shown = boxes(page)
        assert {"/main", "/main/one", "/main/is_two"} <= set(shown)
        assert shown["/main/one"]["y"] > shown["/main"]["y"] + shown["/main"]["h"]


def last_tick(page) -> int:
    return page.evaluate("window.hrcMonitor.state.events.at(-1).tick")


def until_still(page) -> None:
    """Wait until the moment shown (#where) and the events held are the same in two reads in a row."""
    page.evaluate("window.__still = null")
    page.wait_for_function(
        """() => { const where = document.querySelector("#where").textContent;
            const now = where + " | " + window.hrcMonitor.state.events.length;
            const same = window.__still === now; window.__still = now; return same; }""",
        polling=300,
        timeout=WAIT_MS,
    )


def test_a_live_run_pauses_steps_one_tick_and_resumes(browser, tmp_path: Path):
    tree = tmp_path / "ticker.yaml"
    tree.write_text(TICKER)
    proc = hrc("run", str(tree), "--monitor", "--monitor-speed", "0.25", "--quiet")
    try:
        page = browser.new_page()
        errors = watch_errors(page)
        page.goto(url_of(proc))
        page.wait_for_selector('.node[data-path="/main/loop"][data-status="RUNNING"]', timeout=WAIT_MS)
        page.locator("#pause").click()
        page.wait_for_selector('#debug-note:text-is("paused")', timeout=WAIT_MS)
        until_still(page)  # the tick that was running when the pause came has ended
        paused_at = last_tick(page)
        assert f"tick {paused_at}" in page.locator("#where").text_content()
        page.locator("#step").click()
        page.wait_for_function(f"window.hrcMonitor.state.events.at(-1).tick > {paused_at}", timeout=WAIT_MS)
        until_still(page)
        assert last_tick(page) == paused_at + 1  # one tick, then paused again
        assert page.locator("#where").text_content().endswith(f"tick {paused_at + 1}")
        assert page.locator("#debug-note").text_content() == "paused"
        page.locator("#resume").click()
        assert proc.wait(timeout=WAIT_MS / 1000) == 0
        page.wait_for_selector('.node[data-path="/main"][data-status="SUCCESS"]', timeout=WAIT_MS)
        assert not errors, errors
        page.close()
    finally:
        stop(proc)


def test_a_breakpoint_set_from_a_nodes_details_pauses_the_run_there(browser, tmp_path: Path):
    tree = tmp_path / "watched.yaml"
    tree.write_text(TREE)
    # served on after the run (--monitor-wait), so that the page gets the run's last events
    proc = hrc("run", str(tree), "--monitor", "--monitor-paused", "--monitor-wait", "--quiet")
    try:
        page = browser.new_page()
        errors = watch_errors(page)
        page.goto(url_of(proc))
        page.wait_for_selector('#debug-note:text-is("paused")', timeout=WAIT_MS)  # before the first tick
        second = page.locator('.node[data-path="/main/second"]')
        second.click()
        page.locator("#break-toggle").click()
        page.wait_for_selector('.node[data-path="/main/second"].breakpoint', timeout=WAIT_MS)
        assert page.locator("#break-toggle").text_content() == "remove the breakpoint"
        page.locator("#resume").click()
        page.wait_for_selector('#debug-note:has-text("paused at breakpoint /main/second")', timeout=WAIT_MS)
        page.wait_for_selector('.node[data-path="/main/second"].paused-here', timeout=WAIT_MS)
        page.wait_for_selector('.node[data-path="/main/second"][data-status="RUNNING"]', timeout=WAIT_MS)
        assert page.locator('.node[data-path="/main/first"]').get_attribute("data-status") == "SUCCESS"
        page.locator("#resume").click()
        page.wait_for_selector('.node[data-path="/main"][data-status="SUCCESS"]', timeout=WAIT_MS)
        page.wait_for_selector('#connection:has-text("run ended")', timeout=WAIT_MS)
        assert not errors, errors
        page.close()
    finally:
        code = stop(proc, "hrc: the run has ended")
    assert code == 0


def test_the_episode_selector_moves_the_replay_to_an_episodes_start(browser, demo_log: Path):
    events = events_of(demo_log)
    starts = [i for i, e in enumerate(events) if e["event"] == "episode_start"]
    with replaying(browser, demo_log) as page:
        page.wait_for_selector('#episode option[value="2"]', state="attached", timeout=WAIT_MS)
        options = page.locator("#episode option")
        assert [options.nth(i).get_attribute("value") for i in range(options.count())] == ["0", "1", "2"]
        page.locator("#episode").select_option("1")
        page.wait_for_selector('#where:has-text("episode 1 ")', timeout=WAIT_MS)
        assert page.locator("#position").text_content() == f"event {starts[1] + 1} of {len(events)}"
        assert page.locator("#where").text_content().endswith("tick 0")


def test_each_policys_reward_curve_is_drawn(browser, tmp_path: Path):
    log = logged(tmp_path / "birdhouse.jsonl", str(TREES / "birdhouse_handover.yaml"))
    policies = {
        e["policy"] for e in events_of(log) if e["event"] == "reward" and isinstance(e["reward"], int | float)
    }
    assert len(policies) >= 2
    with replaying(browser, log) as page:
        page.wait_for_selector("#rewards figure.curve svg", timeout=WAIT_MS)
        curves = page.locator("#rewards figure.curve")
        assert {curves.nth(i).get_attribute("data-policy") for i in range(curves.count())} == policies
        for policy in policies:
            assert page.locator(f'#rewards figure.curve[data-policy="{policy}"] svg').count() == 1
