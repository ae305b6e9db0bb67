"""A real person at the live monitor's page in the simulated participant's place
(``hrc run TREE --participant web``): each question a tree asks of its participant is shown on the
page, the run waits for the answer, and the answer goes on into the tree as a simulated
participant's would. From Python, around a :class:`~hrc.orchestrator.runner.Runner`::

    hub = live_hub(tree, world)
    server = start_server(hub)                 # print(server.url): the page the person opens
    person = WebParticipant()
    person.attach(hub)                         # takes the page's {"type": "person", ...} messages
    watcher = LiveWatcher(hub, speed=1.0)      # a person watches: real time
    Runner(tree, world, provide={PARTICIPANT: person},
           on_event=watcher.on_event, on_tick=watcher.on_tick).run()

What the pages are told is the hub's state ``person`` (sent whenever it changes, so that a page
that reloads sees the open question again)::

    {"answered": 3,                            # questions answered so far
     "question": {"id": 4, "kind": "choose",   # the method that asks (request, react, choose, ...)
                  "title": "...", "text": "...",
                  "options": ["retry", "giveup"],   # or "input": "text" / "letters" / "letter"
                  "cards": True, "details": ["..."], "empty": "what an empty answer means",
                  "error": "why the last answer was refused", "tries": 1},
     "joystick": {"step": 2, "seen": {"gaze": "ball_red", ...}, "since": 12.3}}

A page answers ``{"type": "person", "id": 4, "answer": "retry"}`` (an option, or its number from
1; a text for an ``input``) and moves the stick with ``{"type": "person", "stick": -40}``. The
answer is checked on the run's thread; a wrong one puts an ``error`` into the question, which
waits on. The run waits in slices of :data:`SLICE_S` (a signal's handler ends the wait as it
ends a tick), then tells the hub that it was held up on the wall clock (:meth:`Hub.held`): the
pacing counts on from there. A real person answers on the wall clock: simulated time stands
still while they think (:meth:`response_time_s` is 0); the report's ``world.answers`` keeps how
long each answer took (:attr:`WebParticipant.answers`).

The joystick (paper 003) is read as it is, never waited for: :meth:`WebParticipant.joystick` is
the last value a page sent, in [-100, 100], and 0 while no page is connected (a page that went
away lets go of the stick).
"""

from __future__ import annotations

import math
import sys
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any, TypeVar

from hrc.errors import ParticipantError

from ..hri.participant import EMOTIONS, GESTURES, INTENTIONS, Participant
from ..stopping import STOP
from .hub import Hub

#: How long one wait for an answer lasts before it looks again (a signal's handler runs between two).
SLICE_S = 0.1
#: The longest text a person's answer may be (a sentence to the robot, a word of letters).
MAX_TEXT = 500
#: The joystick's range (paper 003).
STICK_MIN, STICK_MAX = -100.0, 100.0

T = TypeVar("T")


class Refused(ValueError):
    """An answer that does not answer the question; the message says what would."""


def plain(value: Any) -> Any:
    """``value`` made JSON-ready for the page: text, numbers, booleans, None, lists and mappings
    of them (anything else as its text; a non-finite number as its text too)::

        plain({"state": ("base",), "t": 1.5})      # {'state': ['base'], 't': 1.5}
    """
    if value is None or isinstance(value, str | bool | int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    return str(value)


def option_of(options: Sequence[str]) -> Callable[[object], str]:
    """The check of an answer among ``options``: one of them, or its number from 1::

    option_of(["like", "dislike"])(2)          # 'dislike'
    """

    def check(answer: object) -> str:
        if isinstance(answer, str) and answer in options:
            return answer
        if isinstance(answer, int) and not isinstance(answer, bool) and 1 <= answer <= len(options):
            return options[answer - 1]
        raise Refused(
            f"pick one of the {len(options)} options (a number from 1 to {len(options)}, or its name)"
        )

    return check


def text_of(answer: object) -> str:
    """A sentence, as typed (without the spaces around it); at most :data:`MAX_TEXT` characters."""
    if not isinstance(answer, str):
        raise Refused("type a sentence")
    text = answer.strip()
    if len(text) > MAX_TEXT:
        raise Refused(f"that is {len(text)} characters long; say it in at most {MAX_TEXT}")
    if any(not ch.isprintable() for ch in text):
        raise Refused("type plain text (no control characters)")
    return text


def letters_of(answer: object) -> list[str]:
    """A word of the letters A to Z (small ones made capital), as its letters; empty: none::

    letters_of("robot")                        # ['R', 'O', 'B', 'O', 'T']
    """
    if not isinstance(answer, str):
        raise Refused("type letters, e.g. ROBOT")
    word = answer.strip().upper()
    if len(word) > MAX_TEXT or not all("A" <= ch <= "Z" for ch in word):
        raise Refused("type the letters A to Z only, e.g. ROBOT")
    return list(word)


def letter_of(answer: object) -> str | None:
    """One letter A to Z (a small one made capital); empty: None."""
    letters = letters_of(answer)
    if len(letters) > 1:
        raise Refused("type one letter (or nothing, when the word is complete)")
    return letters[0] if letters else None


class WebParticipant(Participant):
    """A person at the live monitor's page: asked there what a simulated participant is asked
    (see the module docstring for what the page is told and sends back). At a handover the
    world's simulated hand takes the part asked for, as for the terminal's person
    (:meth:`hand_accepts` stays None: the world asks it at every physics step of an offer); TLPC's
    accept or reject of the part handed over is asked after it (:meth:`accept`)::

        person = WebParticipant()
        person.attach(hub)
        person.wait_for_question(timeout=5.0)      # the open question (a test's or a tool's view)
    """

    name = "web"

    def __init__(self) -> None:
        self.hub: Hub | None = None
        self._lock = threading.Lock()
        self._changed = threading.Condition(self._lock)  # a question opened or closed
        self._arrived = threading.Event()  # an answer to the open question came
        self._question: dict[str, Any] | None = None
        self._answer: object = None
        self._last_id = 0
        self.answered = 0
        #: Each question answered: its ``episode``, ``kind``, the wall ``seconds`` from the
        #: question to the answer taken, and how many answers were ``refused`` before it (the
        #: report's ``world.answers``: simulated time stands still while the person answers).
        self.answers: list[dict[str, Any]] = []
        self._episode = -1
        self._stick = 0.0  # the last value a page sent
        self._joystick: dict[str, Any] | None = None  # what the page shows of the robot's action
        self._wanted: tuple[tuple[str, ...], str | None] | None = None  # the last letter asked for
        self.closed = False

    # -- the hub ---------------------------------------------------------------------------------
    def attach(self, hub: Hub) -> None:
        """Take ``hub``'s ``person`` messages from the pages, and show the panel on them."""
        self.hub = hub
        hub.on_command("person", self.command)
        self._publish()

    def close(self) -> None:
        """No more questions: an open one fails (:class:`~hrc.errors.ParticipantError`), and
        :meth:`wait_for_question` returns None."""
        with self._changed:
            self.closed = True
            self._changed.notify_all()
        self._arrived.set()

    def command(self, message: dict[str, Any]) -> None:
        """A page's message (on the server's thread): ``stick`` moves the joystick, ``id`` and
        ``answer`` answer the open question (an answer to another one is ignored)."""
        stick = message.get("stick")
        if isinstance(stick, int | float) and not isinstance(stick, bool) and math.isfinite(stick):
            self._stick = min(STICK_MAX, max(STICK_MIN, float(stick)))
        qid = message.get("id")
        if "answer" not in message or isinstance(qid, bool) or not isinstance(qid, int):
            return
        with self._lock:
            if self._question is None or self._question["id"] != qid:
                return
            self._answer = message["answer"]
        self._arrived.set()

    @property
    def question(self) -> dict[str, Any] | None:
        """A copy of the open question (None: none is open)."""
        with self._lock:
            return dict(self._question) if self._question is not None else None

    def wait_for_question(
        self, after: int | tuple[int, int] = 0, timeout: float = 10.0
    ) -> dict[str, Any] | None:
        """The open question once it is newer than ``after``, waiting up to ``timeout`` wall
        seconds; None when none came (or :meth:`close` was called). ``after`` is the id of the
        last question seen (a question with a greater one), or ``(id, tries)`` (that question
        again once an answer to it was refused, or a later one)::

            q = person.wait_for_question()                     # the first question
            hub.command({"type": "person", "id": q["id"], "answer": "maybe"})
            q = person.wait_for_question((q["id"], q["tries"]))  # refused: q["error"] says why
        """
        seen = (after, sys.maxsize) if isinstance(after, int) else after

        def newer() -> bool:
            q = self._question
            return q is not None and (q["id"], q["tries"]) > seen

        with self._changed:
            self._changed.wait_for(lambda: self.closed or newer(), timeout)
            return dict(self._question) if newer() and self._question is not None else None

    def _publish(self) -> None:
        if self.hub is None:
            return
        with self._lock:
            state: dict[str, Any] = {"answered": self.answered}
            if self._question is not None:
                state["question"] = dict(self._question)  # a snapshot: the error may change later
            if self._joystick is not None:
                state["joystick"] = dict(self._joystick)
        self.hub.set_state(person=state)

    # -- asking ----------------------------------------------------------------------------------
    def _ask(self, kind: str, text: str, check: Callable[[object], T], **fields: Any) -> T:
        """Open a question, wait for an answer that ``check`` takes (it raises :class:`Refused`
        with what would do), close the question and return what ``check`` made of the answer."""
        hub = self.hub
        if hub is None:
            raise ParticipantError("the web participant is not attached to a monitor's hub (attach(hub))")
        with self._changed:
            self._last_id += 1
            question = {"id": self._last_id, "kind": kind, "text": text, **plain(fields), "tries": 0}
            self._question, self._answer = question, None
            self._arrived.clear()
            self._changed.notify_all()
        self._publish()
        asked_at = time.monotonic()
        try:
            while True:
                answer = self._wait_for_answer(hub)
                try:
                    value = check(answer)
                except Refused as refused:
                    with self._changed:
                        self._question = {**question, "error": str(refused), "tries": question["tries"] + 1}
                        question = self._question
                        self._changed.notify_all()
                    self._publish()
                    continue
                seconds = round(time.monotonic() - asked_at, 3)
                with self._lock:
                    self.answered += 1
                    self.answers.append(
                        {
                            "episode": max(self._episode, 0),
                            "kind": kind,
                            "seconds": seconds,
                            "refused": question["tries"],
                        }
                    )
                return value
        finally:
            with self._changed:
                self._question = None
                self._changed.notify_all()
            self._publish()
            hub.held()  # the wall clock ran on while simulated time stood still

    def _wait_for_answer(self, hub: Hub) -> object:
        while True:
            if self._arrived.wait(SLICE_S):
                with self._lock:
                    self._arrived.clear()
                    if not self.closed:
                        return self._answer
            if STOP.requested is not None:  # a signal came while the person thought
                raise STOP.requested
            if self.closed or hub.closing:
                raise ParticipantError("the monitor closed before the person at the page answered")

    def _options(self, kind: str, text: str, options: Sequence[str], **fields: Any) -> str:
        return self._ask(kind, text, option_of(list(options)), options=list(options), **fields)

    # -- the participant's questions ---------------------------------------------------------------
    def reset(self, seed: int) -> None:
        self._episode += 1
        self._wanted = None

    def response_time_s(self, question: str) -> float:
        return 0.0  # a real person answers on the wall clock

    def request(self, parts: Sequence[str]) -> str | None:
        if not parts:
            return None
        return self._options("request", "Which part do you want next?", parts, title="Your next part")

    def react(self, experience: Mapping[str, Any]) -> str:
        done = [f"{k} {v}" for k, v in experience.items() if v is not None]
        text = f"The robot handed over a part ({', '.join(done)}). How do you feel?"
        return self._options("react", text, EMOTIONS, title="How do you feel?", details=done)

    def choose(self, situation: Mapping[str, Any], options: Sequence[str]) -> str:
        what = situation.get("deviation", "a problem")
        step = situation.get("step", "this step")
        done = ", ".join(situation.get("state") or []) or "nothing yet"
        title = f"Deviation at step '{step}': {what}"
        return self._options(
            "choose",
            "What should the robot do? Pick a card:",
            options,
            title=title,
            details=[f"done so far: {done}"],
            cards=True,
        )

    def judge(self, situation: Mapping[str, Any], done: str) -> bool:
        step = situation.get("step", "the step")
        text = f"The robot handled the deviation at '{step}' by: {done}. Did you like it?"
        return self._options("judge", text, ("like", "dislike"), title="Did you like it?") == "like"

    def intend(self, situation: Mapping[str, Any]) -> str:
        shown = [f"{k}: {v if v is not None else 'nothing'}" for k, v in situation.items()]
        text = f"({', '.join(shown)}) What do you want the robot to do now?"
        return self._options("intend", text, INTENTIONS, title="What do you want?", details=shown)

    def express(self, intention: str) -> dict[str, Any]:
        utterance = self._ask(
            "express",
            "What do you say to the robot?",
            text_of,
            title="Say it",
            input="text",
            field="utterance",
            empty="you say nothing",
        )
        shown: dict[str, Any] = {"utterance": utterance}
        for modality, names in GESTURES.items():
            text = f"Which {modality} gesture do you make?"
            picked = self._options("express", text, names, title="Show it", field=modality)
            shown[modality] = names.index(picked)
        return shown

    def recognised(self, modality: str, true_class: int) -> int:
        return true_class  # picked on the page, so read as it is

    def feedback(self, meant: str, done: str) -> str | None:
        text = f"The robot did: {done}. What do you say to it?"
        said = self._ask(
            "feedback", text, text_of, title="Tell the robot", input="text", empty="you say nothing"
        )
        return said or None

    def demonstration(self) -> list[str] | None:
        text = "Demonstrate an ordering: type its letters (e.g. ROBOT)"
        word = self._ask(
            "demonstration",
            text,
            letters_of,
            title="Show an ordering",
            input="letters",
            empty="you have shown all your orderings",
        )
        return word or None

    def head_start(self) -> list[str]:
        self._wanted = None  # a new word
        text = "A new word: type the letters you put down yourself first"
        return self._ask(
            "head_start",
            text,
            letters_of,
            title="A new word",
            input="letters",
            empty="you put down no part yourself",
        )

    def wants_next(self, sequence: Sequence[str]) -> str | None:
        """Asked once per sequence: asked again at the same one (the part was rejected, or the
        tree checks twice), they want the same letter."""
        if self._wanted is not None and self._wanted[0] == tuple(sequence):
            return self._wanted[1]
        built = "".join(sequence) or "(empty)"
        letter = self._ask(
            "wants_next",
            f"Your workspace reads {built}. Which letter next?",
            letter_of,
            title="Your next letter",
            input="letter",
            empty="the word is complete",
            sequence=list(sequence),
        )
        self._wanted = (tuple(sequence), letter)
        return letter

    def accept(self, part: str, requested: str | None) -> bool:
        """The robot hands them ``part``: they accept it (into their workspace) or reject it (it
        goes back), whatever they said they wanted (``requested``)."""
        wanted = f"you want {requested} next" if requested is not None else "you asked for none"
        text = f"The robot hands you {part} ({wanted}). Do you accept it?"
        picked = self._options("accept", text, ("accept", "reject"), title="Accept the part?", part=part)
        return picked == "accept"

    def joystick_begin(self, t: float) -> None:
        """A robot action begins: the page shows the stick (a real stick stays where the person
        holds it: nothing is reset)."""
        self._joystick = {"since": round(t, 6), "step": None, "seen": {}}
        self._publish()

    def joystick(self, seen: Mapping[str, Any], t: float) -> float:
        """The stick as the page last sent it, in [-100, 100] (0 while no page is connected); the
        page is told the step and what the robot shows whenever that changes."""
        shown = plain(dict(seen))
        step = shown.pop("step", None)
        if (
            self._joystick is None
            or self._joystick.get("seen") != shown
            or self._joystick.get("step") != step
        ):
            since = self._joystick["since"] if self._joystick is not None else round(t, 6)
            self._joystick = {"since": since, "step": step, "seen": shown}
            self._publish()
        if self.hub is None or self.hub.clients <= 0:
            return 0.0
        return self._stick

    def describe(self) -> dict[str, Any]:
        return {
            "participant": self.name,
            "model": "web",
            "answered": self.answered,
            "answers": list(self.answers),
        }
