"""The web participant (``--participant web``, orchestrator/monitor/person.py) without a browser:
a run on a thread asks its questions through the hub, the test's thread answers them as a page
would (``hub.command({"type": "person", ...})``), and the run goes on with the answers.

Nothing waits on the wall clock but for a question or the run's end, each with a timeout, so a
bug fails instead of hanging. The page in a real browser is tests/test_monitor_person_browser.py.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from hrc.errors import ParticipantError
from hrc.orchestrator import MemoryWorld, load_tree, load_tree_text
from hrc.orchestrator.hri.participant import (
    GESTURES,
    PARTICIPANT,
    InteractiveParticipant,
    Participant,
    check_participant,
)
from hrc.orchestrator.monitor import Hub, LiveWatcher, live_hub
from hrc.orchestrator.monitor.person import WebParticipant, plain
from hrc.orchestrator.runner import Runner, RunResult, tree_node_types
from hrc.orchestrator.stopping import STOP, Stopped
from hrc.orchestrator.treefile import shipped_trees
from hrc.scenes.world import MujocoWorld

try:  # the monitor's server, for the websocket test (the test extra has it)
    from starlette.testclient import TestClient

    from hrc.orchestrator.monitor.server import build_app
except ImportError:  # pragma: no cover - without the extra only that test is skipped
    TestClient = None  # type: ignore[assignment,misc]

#: The longest the test waits for a question, or for the run to end, in wall seconds.
WAIT_S = 60.0
STATIC = Path(__file__).parents[1] / "orchestrator" / "monitor" / "static"

#: What a page answers: the question -> the answers it sends, in turn (each but the last is
#: expected to be refused).
Answers = Callable[[dict[str, Any]], list[object]]


class WebRun:
    """A run of ``tree`` on a thread with a web participant on a hub that a page watches."""

    def __init__(self, tree: Any, world: object, **runner: Any) -> None:
        self.hub = live_hub(tree, world)
        self.hub.connect()  # a page is open: the stick is read from it
        self.hub.camera_fps = 0.0  # and has turned the camera off: no frames to render
        self.person = WebParticipant()
        self.person.attach(self.hub)
        self.events: list[dict[str, Any]] = []
        self.asked: list[dict[str, Any]] = []  # every question, as first shown
        self.refused: list[dict[str, Any]] = []  # the questions as shown after a refused answer
        watcher = LiveWatcher(self.hub)
        self.on_event: Callable[[dict[str, Any]], None] = lambda event: None

        def on_event(event: dict[str, Any]) -> None:
            watcher.on_event(event)
            self.events.append(event)
            self.on_event(event)

        self.runner = Runner(
            tree,
            world,
            provide={PARTICIPANT: self.person},
            on_event=on_event,
            on_tick=watcher.on_tick,
            **runner,
        )
        self.result: RunResult | None = None
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, name="web-run", daemon=True)

    def _run(self) -> None:
        try:
            self.result = self.runner.run(1, 0)
        except BaseException as exc:
            self.error = exc
        finally:
            self.person.close()  # no more questions: the answering loop ends

    def play(self, answers: Answers) -> RunResult:
        """Start the run and answer every question until it ends."""
        self.thread.start()
        last = 0
        while (q := self.person.wait_for_question(last, timeout=WAIT_S)) is not None:
            self.asked.append(q)
            *wrong, right = answers(q)
            for answer in wrong:
                self.hub.command({"type": "person", "id": q["id"], "answer": answer})
                again = self.person.wait_for_question((q["id"], q["tries"]), timeout=WAIT_S)
                assert again is not None and again["id"] == q["id"], f"{answer!r} was not refused: {q}"
                self.refused.append(again)
                q = again
            self.hub.command({"type": "person", "id": q["id"], "answer": right})
            last = q["id"]
        self.thread.join(WAIT_S)
        assert not self.thread.is_alive(), f"the run did not end; the open question: {self.person.question}"
        assert self.error is None, self.error
        assert self.result is not None
        return self.result

    def kinds(self) -> list[str]:
        return [q["kind"] for q in self.asked]


def scene_run(name: str, **runner: Any) -> WebRun:
    tree = load_tree(name)
    return WebRun(tree, MujocoWorld(tree.scene, physics="kinematic"), **runner)


# -- the interface ----------------------------------------------------------------------------------
def test_it_implements_every_method_the_terminal_participant_does():
    own = {n for n, f in vars(InteractiveParticipant).items() if callable(f) and hasattr(Participant, n)}
    assert own - {"__init__"} <= {n for n in vars(WebParticipant) if hasattr(Participant, n)}
    assert {"accept"} <= set(vars(WebParticipant))  # TLPC's accept or reject is asked at the page


@pytest.mark.parametrize("name", shipped_trees())
def test_every_shipped_tree_accepts_the_web_participant(name):
    check_participant(WebParticipant(), tree_node_types(load_tree(name)))


def test_a_question_is_in_the_hubs_state_until_answered_and_a_wrong_answer_waits_on():
    hub = Hub()
    person = WebParticipant()
    person.attach(hub)
    assert hub.current_state()[0]["person"] == {"answered": 0}  # the panel shows before any question
    got: list[object] = []
    asking = threading.Thread(target=lambda: got.append(person.request(["base", "roof"])), daemon=True)
    asking.start()
    q = person.wait_for_question(timeout=WAIT_S)
    assert q is not None and hub.current_state()[0]["person"]["question"] == q  # a page that reloads sees it
    assert (
        q["kind"] == "request"
        and q["options"] == ["base", "roof"]
        and q["text"] == "Which part do you want next?"
    )
    hub.command({"type": "person", "id": q["id"] + 1, "answer": "base"})  # another question's: ignored
    hub.command({"type": "person", "id": True, "answer": "base"})  # not an id
    hub.command({"type": "person", "id": q["id"], "answer": "perch"})
    again = person.wait_for_question((q["id"], 0), timeout=WAIT_S)
    assert again is not None and again["tries"] == 1
    assert again["error"] == "pick one of the 2 options (a number from 1 to 2, or its name)"
    assert hub.current_state()[0]["person"]["question"]["error"] == again["error"]
    held = hub.held_seq
    hub.command({"type": "person", "id": q["id"], "answer": 2})  # its number, as the terminal takes it
    asking.join(WAIT_S)
    assert got == ["roof"]
    assert hub.current_state()[0]["person"] == {"answered": 1}  # the question is taken away
    assert hub.held_seq == held + 1  # the run was held on the wall clock: the pacing counts on from here
    assert person.response_time_s("request") == 0.0


def test_a_signal_ends_the_wait_and_a_closed_monitor_fails_the_question():
    hub = Hub()
    person = WebParticipant()
    person.attach(hub)
    raised: list[BaseException] = []

    def ask() -> None:
        try:
            person.judge({"step": "heater"}, "retry")
        except BaseException as exc:
            raised.append(exc)

    asking = threading.Thread(target=ask, daemon=True)
    asking.start()
    assert person.wait_for_question(timeout=WAIT_S) is not None
    STOP.requested = Stopped(signal.SIGINT)  # as the handler records Ctrl-C
    try:
        asking.join(WAIT_S)
    finally:
        STOP.requested = None
    assert not asking.is_alive() and isinstance(raised[0], Stopped)
    asking = threading.Thread(target=ask, daemon=True)
    asking.start()
    assert person.wait_for_question(1, timeout=WAIT_S) is not None
    person.close()
    asking.join(WAIT_S)
    assert isinstance(raised[1], ParticipantError) and "closed" in str(raised[1])
    with pytest.raises(ParticipantError, match="not attached"):
        WebParticipant().request(["base"])


def test_the_stick_reads_what_the_page_sent_clamped_and_zero_without_a_page():
    hub = Hub()
    person = WebParticipant()
    person.attach(hub)
    person.joystick_begin(1.0)
    hub.command({"type": "person", "stick": 40})
    assert person.joystick({"step": 0, "gaze": None}, 1.0) == 0.0  # no page connected: let go
    hub.connect()
    assert person.joystick({"step": 0, "gaze": None}, 1.0) == 40.0
    for sent, read in (
        (250, 100.0),
        (-1e9, -100.0),
        ("left", -100.0),
        (float("nan"), -100.0),
        (True, -100.0),
    ):
        hub.command({"type": "person", "stick": sent})
        assert person.joystick({"step": 0, "gaze": None}, 1.01) == read
    person.joystick({"step": 3, "gaze": "ball_red", "pointing": None}, 1.02)
    shown = hub.current_state()[0]["person"]["joystick"]
    assert shown == {"since": 1.0, "step": 3, "seen": {"gaze": "ball_red", "pointing": None}}
    assert plain({"a": (1, float("inf")), "b": Path("x")}) == {"a": [1, "inf"], "b": "x"}


def test_a_page_reads_the_question_over_the_websocket_again_after_a_reload_and_answers_it():
    if TestClient is None:
        pytest.skip("the monitor's extra (starlette, httpx2) is not installed")
    hub = Hub({"mode": "live", "tree": None, "cameras": []})
    person = WebParticipant()
    person.attach(hub)
    got: list[object] = []
    asking = threading.Thread(target=lambda: got.append(person.feedback("stop", "stop")), daemon=True)
    asking.start()
    q = person.wait_for_question(timeout=WAIT_S)
    assert q is not None and q["input"] == "text" and q["empty"] == "you say nothing"

    def question_on_a_page(ws: Any) -> dict[str, Any]:
        while (msg := ws.receive_json())["type"] != "monitor":
            pass
        return msg["person"]["question"]

    with TestClient(build_app(hub)) as client:
        with client.websocket_connect("/ws") as ws:
            assert question_on_a_page(ws) == q
        with client.websocket_connect("/ws") as ws:  # the page reloaded: the question is there again
            assert question_on_a_page(ws) == q
            ws.send_json({"type": "person", "id": q["id"], "answer": "  good job  "})
            asking.join(WAIT_S)
    assert got == ["good job"]


def test_the_page_sets_no_html_from_the_run():
    script = (STATIC / "person.js").read_text()
    assert "innerHTML" not in script and "insertAdjacentHTML" not in script and "eval(" not in script
    for id_ in ("person-question", "person-text", "person-send", "person-stick", "person-error"):
        assert f'"{id_}"' in script, id_
    assert '<div class="panel" id="person"' in (STATIC / "index.html").read_text()


# -- each paper's person at the page ------------------------------------------------------------------
def test_eirl_the_person_picks_a_card_and_likes_what_the_robot_did():
    run = scene_run("box_assembly", blackboard={"deviation_plan": {"heater": "slip"}})

    def answers(q: dict[str, Any]) -> list[object]:
        if q["kind"] == "choose":
            return ["a card that is not there", "pick_place tray"]
        assert q["kind"] == "judge"
        return ["maybe", 1]  # like, by its number

    result = run.play(answers)
    assert run.kinds() == ["choose", "judge"]
    cards, judged = run.asked
    assert cards["cards"] and cards["options"] == ["retry", "pick_place tray", "pick_place ring", "giveup"]
    assert cards["title"] == "Deviation at step 'heater': grasp_missed"
    assert cards["details"] == ["done so far: base"]
    assert judged["options"] == ["like", "dislike"] and "by: pick_place tray" in judged["text"]
    assert [q["error"].split(" (")[0] for q in run.refused] == [
        "pick one of the 4 options",
        "pick one of the 2 options",
    ]
    assert result.ok
    (entry,) = result.episodes[0].record["deviations"]
    assert entry["action"] == "pick_place tray" and entry["asked"] == 1 and entry["liked"]
    # the report says who answered, and how (the wall seconds each answer took, not asserted)
    assert result.world["participant"] == "web" and result.world["answered"] == 2
    answers = result.world["answers"]
    assert [(a["episode"], a["kind"], a["refused"]) for a in answers] == [(0, "choose", 1), (0, "judge", 1)]
    assert all(isinstance(a["seconds"], float) and a["seconds"] >= 0 for a in answers)


def test_erao_the_person_asks_for_the_parts_and_says_how_they_feel():
    run = scene_run("birdhouse_handover")
    asked_for: list[str] = []

    def answers(q: dict[str, Any]) -> list[object]:
        if q["kind"] == "request":
            asked_for.append(q["options"][-1])
            return (
                ["a part not on the table", q["options"][-1]] if len(asked_for) == 1 else [q["options"][-1]]
            )
        assert q["kind"] == "react" and q["options"] == [
            "anger",
            "disgust",
            "fear",
            "happiness",
            "neutral",
            "sadness",
            "surprise",
        ]
        return ["joy", "happiness"] if len(asked_for) == 1 else ["neutral"]

    result = run.play(answers)
    first_feeling = run.asked[1]
    assert "peak_tool_speed" in first_feeling["text"] and first_feeling["text"].endswith("How do you feel?")
    assert any(
        line.startswith("right_part ") for line in first_feeling["details"]
    )  # what the robot measurably did
    assert result.ok and len(asked_for) == 8
    assert asked_for[0] == "perch"  # the last of the eight: asked first
    requested = [
        e["part"] for e in run.events if e.get("event") == "participant" and e.get("action") == "request"
    ]
    assert requested == asked_for
    assert result.episodes[0].record["emotions"] == ["happiness"] + ["neutral"] * 7


def test_tlpc_the_person_demonstrates_begins_wants_and_accepts_or_rejects_the_part():
    run = scene_run("letter_assembly", blackboard={"pretrain_steps": 50})
    word = "BOAT"  # they demonstrate BEAT, then build BOAT: the robot offers E, and more, first
    shown = []
    wants: list[str | None] = []  # what the person said they want next, in turn
    offers: list[str] = []

    def answers(q: dict[str, Any]) -> list[object]:
        kind = q["kind"]
        if kind == "demonstration":
            shown.append(q)
            return ["BE4T", "beat"] if len(shown) == 1 else [""]  # then: all shown
        if kind == "head_start":
            return ["b"]
        if kind == "wants_next":
            built = "".join(q["sequence"])
            wants.append(word[len(built)] if len(built) < len(word) else None)
            return ["OA", wants[-1] or ""]
        assert kind == "accept" and q["options"] == ["accept", "reject"]
        assert q["text"] == f"The robot hands you {q['part']} (you want {wants[-1]} next). Do you accept it?"
        offers.append(q["part"])
        return ["accept" if q["part"] == wants[-1] else "reject"]  # the person decides: by the letter

    result = run.play(answers)
    assert result.ok
    record = result.episodes[0].record
    assert record["demonstrations"] == ["BEAT"] and record["head_starts"][0]["letters"] == "B"
    verdicts = record["verdicts"]
    assert [v["letter"] for v in verdicts] == offers and offers[0] == "E"  # as demonstrated
    assert [v["accepted"] for v in verdicts] == [v["letter"] == v["wanted"] for v in verdicts]
    assert not verdicts[0]["accepted"] and "".join(v["letter"] for v in verdicts if v["accepted"]) == "OAT"
    # asked once per state of the workspace: after a rejection only whether to accept is asked
    assert wants == ["O", "A", "T", None]  # after B, BO, BOA; BOAT is complete
    errors = {q["kind"]: q["error"] for q in run.refused}
    assert errors == {
        "demonstration": "type the letters A to Z only, e.g. ROBOT",
        "wants_next": "type one letter (or nothing, when the word is complete)",
    }


def test_mrlc_the_person_means_says_shows_and_answers_with_a_sentence():
    run = scene_run("jenga_tower", time_limit_s=20.0)
    rounds: list[str] = []

    def answers(q: dict[str, Any]) -> list[object]:
        kind, field = q["kind"], q.get("field")
        if kind == "intend":
            rounds.append("give_block")
            return ["a wish", "give_block"]
        if kind == "express" and field == "utterance":
            return ["hand me\x07 the block", "hand me the block"]
        if kind == "express":
            assert q["options"] == list(GESTURES[field])
            return [99, "raise a hand"] if field == "body" else [4]  # the hand's fourth: open palm
        assert kind == "feedback"
        return [""] if len(rounds) == 1 else ["good job"]  # silence, then a sentence

    result = run.play(answers)
    assert len(rounds) >= 2, "the time limit ended the run before a second round"
    record = result.episodes[0].record
    first = record["intentions"][0]
    assert first == {
        "meant": "give_block",
        "utterance": "hand me the block",
        "speech": 4,  # Table 1's keywords: "hand me the block"
        "body_shown": 4,
        "body": 4,  # read as it was picked
        "hand_shown": 3,
        "hand": 3,
    }
    assert record["feedback"][0]["sentence"] is None and record["feedback"][1]["sentence"] == "good job"
    assert record["feedback"][1]["reward"] == 10.0  # a positive sentence: Eq. 2's +10
    assert run.kinds()[:5] == ["intend", "express", "express", "express", "feedback"]
    assert {q["kind"] for q in run.refused} == {"intend", "express"}


def test_transparency_the_joystick_the_page_sends_is_what_the_joystick_node_samples():
    run = scene_run("pointing_sequence")
    sent = [100, -50, 25.5, 250, "forward"]  # 250 is clamped; a word is not a position: the stick stays
    actions = iter(sent)

    def on_event(event: dict[str, Any]) -> None:
        if event.get("event") == "decision":  # the robot's action begins: the person moves the stick
            run.hub.command({"type": "person", "stick": next(actions)})

    run.on_event = on_event
    result = run.play(lambda q: pytest.fail(f"the transparency tree asked {q}"))
    assert result.ok
    readings = [r["readings"] for r in result.episodes[0].record["joystick_rewards"]]
    assert [set(r) for r in readings] == [{100.0}, {-50.0}, {25.5}, {100.0}, {100.0}]
    assert all(len(r) > 100 for r in readings)  # 100 Hz over each action of seconds
    stick = run.hub.current_state()[0]["person"]["joystick"]
    assert stick["step"] == 4 and set(stick["seen"]) == {"gaze", "pointing", "hand"}
    assert stick["seen"]["pointing"] and stick["seen"]["pointing"].startswith("ball_")


def test_a_small_tree_runs_on_the_plain_clock_with_the_joystick_and_a_question_inside_it():
    tree = load_tree_text(
        """\
version: 1
name: stick
blackboard: {parts: [go, stay], step: 2, gaze: ball_red}
root:
  joystick:
    sees: {step: "{step}", gaze: "{gaze}"}
    samples: feedback
    child:
      sequence:
        - wait: {seconds: 0.2}
        - request_part: {parts: "{parts}", part: wanted}
        - wait: {seconds: 0.2}
"""
    )
    run = WebRun(tree, MemoryWorld())

    def answers(q: dict[str, Any]) -> list[object]:
        assert run.hub.current_state()[0]["person"]["joystick"]["seen"] == {"gaze": "ball_red"}
        run.hub.command({"type": "person", "stick": -70})  # moved while the question is open
        return ["stay"]

    result = run.play(answers)
    samples = result.episodes[0].blackboard["feedback"]
    values = [v for _, v in samples]
    assert values[0] == 0.0 and values[-1] == -70.0 and set(values) == {0.0, -70.0}
    assert result.episodes[0].blackboard["wanted"] == "stay"
