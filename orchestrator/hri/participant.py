"""The participant interface: what the robot can observe of a person and the questions it can ask.

A participant is either simulated — a model with its parameters in a profile file, reacting to
what the robot measurably did — or a real person at the terminal (:class:`InteractiveParticipant`).
Trees reach it through participant nodes (``request_part``, ``react``) and the ``recover`` node
(``choose`` a handling action, ``judge`` it: like or dislike); the run has one::

    hrc run trees/birdhouse_handover.yaml --participant cautious      # a shipped profile
    hrc run trees/birdhouse_handover.yaml --participant my_profile.yaml
    hrc run trees/birdhouse_handover.yaml --participant interactive   # you, at the terminal

Simulated models register through the ``hrc_orchestrator.participants`` entry-point group under
the name a profile's ``model:`` gives.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Callable, Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any, Protocol, TextIO, runtime_checkable

from hrc.errors import Diagnostic, InputError, Location, ParticipantError, TreeError, shown
from hrc.source import YMap, load_yaml_file

from ..context_key import ContextKey

PARTICIPANTS_ENTRY_POINT_GROUP = "hrc_orchestrator.participants"

#: The shipped profiles (``--participant cautious`` is ``PROFILES_DIR / "cautious.yaml"``).
PROFILES_DIR = Path(__file__).resolve().parent / "profiles"

#: The real people a run can have instead of a profile, as the messages name them.
PEOPLE = "'interactive' at the terminal, or 'web' at the monitor's page with hrc run --participant web"

#: The seven emotions the ERAO paper recognises, in its order.
EMOTIONS = ("anger", "disgust", "fear", "happiness", "neutral", "sadness", "surprise")

#: MRLC's intentions (Table 2) and gestures (Fig. 3 body, Fig. 4 hand; class 0: none), as the
#: interactive participant offers them.
INTENTIONS = ("stop", "give_block", "pick_block", "take_from_user", "put_aside", "put_on_tower")
GESTURES = {
    "body": ("none", "cross arms", "point to the pile", "point to the tower", "raise a hand"),
    "hand": (
        "none",
        "fingers bent up",
        "fingers bent down",
        "open palm",
        "index finger up",
        "pick up a block",
    ),
}


@runtime_checkable
class PersonBodyWorld(Protocol):
    """A world with a simulated person's body, which moves as the participant's profile says."""

    def set_person_body(self, body: Mapping[str, float]) -> None:
        """Move the person's hand with these values (see :meth:`Participant.body`)."""
        ...


@runtime_checkable
class PersonAcceptWorld(Protocol):
    """A world whose simulated person decides at the handover whether to take a part."""

    def set_person_accepts(self, accepts: Callable[[str, str | None], bool] | None) -> None:
        """The person takes an offered part when ``accepts(part, requested)`` (see
        :meth:`Participant.hand_accepts`); None: only the part they asked for."""
        ...


class Participant:
    """What a tree can observe of, and ask, a person."""

    name: str = "participant"

    def reset(self, seed: int) -> None:
        """A new episode begins; all the episode's randomness derives from ``seed``."""

    def request(self, parts: Sequence[str]) -> str | None:
        """The part the person asks for next (by voice in the paper), among ``parts``; None: none."""
        raise ParticipantError(f"participant model {type(self).__name__} does not ask for parts")

    def react(self, experience: Mapping[str, Any]) -> str:
        """The person's emotion (one of :data:`EMOTIONS`) after what the robot did, as measured —
        as the robot perceives it (a simulated person's emotion may be misrecognised)."""
        raise ParticipantError(f"participant model {type(self).__name__} does not report emotions")

    def felt(self) -> str | None:
        """The emotion the person truly felt at the last :meth:`react`, when the model knows it
        apart from the one it reported; None: what :meth:`react` returned is all there is."""
        return None

    def choose(self, situation: Mapping[str, Any], options: Sequence[str]) -> str:
        """The option the person selects among ``options`` (the eIRL paper's interaction cards).

        ``situation`` says what happened, e.g. ``{"step": "heater", "deviation": "unreachable",
        "state": ["base"]}``.
        """
        raise ParticipantError(f"participant model {type(self).__name__} cannot choose among options")

    def judge(self, situation: Mapping[str, Any], done: str) -> bool:
        """Whether the person likes (True) or dislikes (False) what the robot did, ``done``."""
        raise ParticipantError(f"participant model {type(self).__name__} cannot like or dislike")

    def response_time_s(self, question: str) -> float:
        """Simulated seconds the person takes to answer ``question`` ("choose", "judge", ...); the
        robot waits that long. A real person answers on the wall clock: 0."""
        return 0.0

    def intend(self, situation: Mapping[str, Any]) -> str:
        """The intention the person means now, given what they see of the task (MRLC's Jenga)."""
        raise ParticipantError(f"participant model {type(self).__name__} does not mean intentions")

    def express(self, intention: str) -> dict[str, Any]:
        """What they say (``utterance``) and the gesture classes they make (``body``, ``hand``)."""
        raise ParticipantError(f"participant model {type(self).__name__} does not express intentions")

    def recognised(self, modality: str, true_class: int) -> int:
        """What the robot's classifier of ``modality`` reads of a gesture of ``true_class``."""
        raise ParticipantError(f"participant model {type(self).__name__} has no gesture recognition")

    def feedback(self, meant: str, done: str) -> str | None:
        """What they say after the robot acted on ``done`` when they meant ``meant``; None: silence."""
        raise ParticipantError(f"participant model {type(self).__name__} gives no spoken feedback")

    def demonstration(self) -> list[str] | None:
        """The next ordering the person demonstrates, as the letters of its parts in order (TLPC's
        teaching phase); None: they have shown all they will."""
        raise ParticipantError(f"participant model {type(self).__name__} does not demonstrate orderings")

    def head_start(self) -> list[str]:
        """A new collaboration begins: the letters of the parts the person puts down themselves
        first, while the robot gets ready (TLPC's learning phase; empty: none)."""
        raise ParticipantError(f"participant model {type(self).__name__} does not build orderings")

    def wants_next(self, sequence: Sequence[str]) -> str | None:
        """The letter the person wants next after ``sequence`` (the letters in their workspace);
        None: their ordering is complete."""
        raise ParticipantError(f"participant model {type(self).__name__} does not build orderings")

    def joystick_begin(self, t: float) -> None:
        """A robot action begins at ``t`` (s): the person's feedback on it starts from neutral."""
        raise ParticipantError(f"participant model {type(self).__name__} has no joystick")

    def joystick(self, seen: Mapping[str, Any], t: float) -> float:
        """The person's joystick at time ``t`` (s, 100 Hz samples within the action), in
        [-100, 100], given what they ``seen`` of the robot so far (paper 003: ``step``, the step
        of the sequence the robot is at, and the targets the robot's ``gaze``, ``pointing`` and
        ``hand`` show, each None when they show none)."""
        raise ParticipantError(f"participant model {type(self).__name__} has no joystick")

    def accept(self, part: str, requested: str | None) -> bool:
        """Whether the person accepts ``part`` when they asked for ``requested``."""
        return requested is None or part == requested

    def hand_accepts(self) -> Callable[[str, str | None], bool] | None:
        """What the world's simulated person takes when the robot holds a part out, as
        ``accepts(part, requested)`` (usually :meth:`accept`); None, the default: the part they
        asked for (any part when they asked for none)."""
        return None

    def body(self) -> Mapping[str, float]:
        """How the person's hand moves, as their profile's ``body:`` section says (``reach_speed``,
        ``retract_speed`` in m/s, ``reaction_time_s``); empty: as the world's person moves by default."""
        return {}

    def describe(self) -> dict[str, Any]:
        return {"participant": self.name, "model": type(self).__name__}

    def calibration(self) -> list[Diagnostic]:
        """Where this profile departs from its model's calibration to the paper's people, each a
        warning at the profile's line (an MRLC phrase the sentiment reader misreads, a TLPC
        teacher with no head start, ...); empty: none, or a model without one. Experiments log
        them and record them in ``figures.json`` (``participants[].calibration``)."""
        return []


#: The run's participant, shared with the nodes of every episode (see :mod:`.participant_section`).
PARTICIPANT: ContextKey[Participant] = ContextKey("participant")


#: What the participant nodes ask of a participant: node type -> the methods it calls.
NEEDS: dict[str, tuple[str, ...]] = {
    "request_part": ("request",),
    "react": ("react",),
    "recover": ("choose", "judge"),
    "perceive": ("intend", "express", "recognised"),
    "spoken_feedback": ("feedback",),
    "person_demonstrates": ("demonstration",),
    "person_begins": ("head_start",),
    "person_done": ("wants_next",),
    "person_verdict": ("wants_next",),
    "joystick": ("joystick_begin", "joystick"),
}


def check_participant(participant: Participant, node_types: set[str]) -> None:
    """Raise :class:`ParticipantError` when a tree with ``node_types`` needs what ``participant``
    cannot do (its model does not implement the method), before anything runs."""
    cls = type(participant)
    for node_type in sorted(node_types):
        missing = [m for m in NEEDS.get(node_type, ()) if getattr(cls, m) is getattr(Participant, m)]
        if missing:
            raise ParticipantError(
                f"participant '{participant.name}' ({cls.__name__}) cannot {' or '.join(missing)}, which the "
                f"tree's '{node_type}' nodes need; pick a participant of a model that does "
                f"(shipped profiles: {', '.join(shipped_profiles())}; {PEOPLE})"
            )


class InteractiveParticipant(Participant):
    """A real person at the terminal: they type which part they want and how they feel, how a
    deviation should be handled, and (MRLC) what they mean, say and show and what they think of
    what the robot did. Their gestures are read as typed."""

    name = "interactive"

    def __init__(self, stdin: TextIO | None = None, stdout: TextIO | None = None):
        self.stdin = stdin or sys.stdin
        self.stdout = stdout or sys.stdout
        self._wanted: tuple[tuple[str, ...], str | None] | None = None  # the last letter asked for
        self._stick: float | None = None  # the joystick's position in this action (None: not asked yet)

    def _ask(self, question: str, options: Sequence[str]) -> str:
        while True:
            self.stdout.write(question + "\n")
            for i, option in enumerate(options, 1):
                self.stdout.write(f"  {i}. {option}\n")
            self.stdout.write("> ")
            self.stdout.flush()
            line = self.stdin.readline()
            if line == "":
                raise ParticipantError("the interactive participant closed the input")
            answer = line.strip()
            if answer.isdigit() and 1 <= int(answer) <= len(options):
                return options[int(answer) - 1]
            if answer in options:
                return answer
            self.stdout.write(f"please type a number from 1 to {len(options)}, or a name from the list\n")

    def _line(self, question: str) -> str:
        self.stdout.write(question + "\n> ")
        self.stdout.flush()
        line = self.stdin.readline()
        if line == "":
            raise ParticipantError("the interactive participant closed the input")
        return line.strip()

    def request(self, parts: Sequence[str]) -> str | None:
        if not parts:
            return None
        return self._ask("Which part do you want next?", list(parts))

    def react(self, experience: Mapping[str, Any]) -> str:
        shown = ", ".join(f"{k} {v}" for k, v in experience.items() if v is not None)
        return self._ask(f"The robot handed over a part ({shown}). How do you feel?", list(EMOTIONS))

    def choose(self, situation: Mapping[str, Any], options: Sequence[str]) -> str:
        what = situation.get("deviation", "a problem")
        step = situation.get("step", "this step")
        done = ", ".join(situation.get("state") or []) or "nothing yet"
        self.stdout.write(f"\n=== Deviation at step '{step}': {what} (done so far: {done}) ===\n")
        cards = [f"[ {option} ]  Execute" for option in options]
        picked = self._ask("What should the robot do? Pick a card:", cards)
        return options[cards.index(picked)]

    def intend(self, situation: Mapping[str, Any]) -> str:
        shown = ", ".join(f"{k}: {v if v is not None else 'nothing'}" for k, v in situation.items())
        return self._ask(f"\n({shown}) What do you want the robot to do now?", list(INTENTIONS))

    def express(self, intention: str) -> dict[str, Any]:
        utterance = self._line("What do you say to the robot?")
        shown = {}
        for modality, names in GESTURES.items():
            picked = self._ask(f"Which {modality} gesture do you make?", list(names))
            shown[modality] = names.index(picked)
        return {"utterance": utterance, **shown}

    def recognised(self, modality: str, true_class: int) -> int:
        return true_class  # typed, so read as it is

    def feedback(self, meant: str, done: str) -> str | None:
        said = self._line(f"The robot did: {done}. What do you say to it? (nothing: press Enter)")
        return said or None

    def demonstration(self) -> list[str] | None:
        word = self._line("Demonstrate an ordering: type its letters (e.g. ROBOT); press Enter when done")
        return list(word.upper()) or None

    def head_start(self) -> list[str]:
        self._wanted = None  # a new word
        word = self._line("A new word: type the letters you put down yourself first (Enter: none)")
        return list(word.upper())

    def wants_next(self, sequence: Sequence[str]) -> str | None:
        """Asked once per sequence: asked again at the same one (the part was rejected, or the
        tree checks twice), they want the same letter."""
        if self._wanted is not None and self._wanted[0] == tuple(sequence):
            return self._wanted[1]
        built = "".join(sequence) or "(empty)"
        letter = self._line(f"Your workspace reads {built}. Which letter next? (Enter: the word is complete)")
        self._wanted = (tuple(sequence), letter.upper()[:1] or None)
        return self._wanted[1]

    def joystick_begin(self, t: float) -> None:
        self._stick = None

    def joystick(self, seen: Mapping[str, Any], t: float) -> float:
        """The terminal's slider: once the robot shows which ball it means (its gaze or its
        pointing), the person types where they put the stick (-100 to 100); it stays there until
        the action ends. Before that, the stick is at 0."""
        if self._stick is None:
            ball = seen.get("gaze") or seen.get("pointing")
            if not isinstance(ball, str):
                return 0.0
            step = seen.get("step")
            while self._stick is None:
                text = self._line(
                    f"Step {step}: the robot shows {ball}. Joystick, -100 (wrong) to 100 (right); Enter: 0"
                )
                try:
                    value = float(text) if text else 0.0
                except ValueError:
                    value = float("nan")
                if -100.0 <= value <= 100.0:
                    self._stick = value
                else:
                    self.stdout.write("please type a number from -100 to 100\n")
        return self._stick

    def judge(self, situation: Mapping[str, Any], done: str) -> bool:
        step = situation.get("step", "the step")
        answer = self._ask(
            f"The robot handled the deviation at '{step}' by: {done}. Did you like it?", ["like", "dislike"]
        )
        return answer == "like"


def _models() -> dict[str, metadata.EntryPoint]:
    return {e.name: e for e in metadata.entry_points(group=PARTICIPANTS_ENTRY_POINT_GROUP)}


def profiles_dir() -> Path:
    """The folder of the shipped participant profiles (``orchestrator/hri/profiles``)."""
    return PROFILES_DIR


def shipped_profiles() -> list[str]:
    return sorted(p.stem for p in profiles_dir().glob("*.yaml"))


def profiles_by_model() -> dict[str, list[str]]:
    """The shipped profiles by their ``model:`` (``{"eirl": ["alex", ...], "erao": [...]}``);
    a profile that cannot be read is left out (opening it says why)."""
    found: dict[str, list[str]] = {}
    for name in shipped_profiles():
        try:
            doc = load_yaml_file(profiles_dir() / f"{name}.yaml")
        except InputError:
            continue
        model = doc.get("model") if isinstance(doc, YMap) else None
        if isinstance(model, str):
            found.setdefault(model, []).append(name)
    return dict(sorted(found.items()))


#: A participant's name names their folders and rows in an experiment's output and is printed:
#: a plain file name of letters, digits, '_', '-' and '.', not starting with '.' (so never '..').
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")


def profile_name(doc: YMap, file: str) -> str:
    """A profile's ``name:``, checked where it is read; without one, the file's stem (any other
    character made ``_``). Raises a :class:`TreeError` at the line of a name that is not a plain
    file name (:data:`NAME_PATTERN`)::

        profile_name(doc, "people/alice.yaml")   # 'alice' (no name:), or the name the file gives
    """
    if "name" not in doc or doc.get("name") is None:
        stem = re.sub(r"[^A-Za-z0-9_.-]", "_", Path(file).stem).lstrip(".")[:64]
        return stem if NAME_PATTERN.fullmatch(stem) else "participant"
    value = doc.get("name")
    if not isinstance(value, str) or not NAME_PATTERN.fullmatch(value):
        raise TreeError(
            [
                Diagnostic(
                    doc.where("name"),
                    f"'name' must be a plain name of at most 64 letters, digits, '_', '-' or '.' "
                    f"(not starting with '.'), got {shown(repr(value))}",
                    "it names the participant's folders and figures: e.g. name: alice_2",
                )
            ]
        )
    return value


def open_participant(name_or_file: str) -> Participant:
    """``interactive``, a shipped profile by name, or a profile file; its ``model:`` picks the model."""
    if name_or_file == "interactive":
        return InteractiveParticipant()
    path = Path(name_or_file)
    if not (path.suffix in (".yaml", ".yml") or path.exists()):
        path = profiles_dir() / f"{name_or_file}.yaml"
    if not path.is_file():
        known = ", ".join(shipped_profiles()) or "none"
        raise ParticipantError(
            f"participant '{name_or_file}' not found (shipped profiles: {known}; {PEOPLE})"
        )
    doc = load_yaml_file(path)
    if not isinstance(doc, YMap) or not isinstance(doc.get("model"), str):
        raise TreeError([Diagnostic(Location(str(path), 1, 1), "a participant profile needs 'model: NAME'")])
    models = _models()
    model = doc["model"]
    if model not in models:
        raise TreeError(
            [
                Diagnostic(
                    doc.where("model"),
                    f"unknown participant model '{model}'",
                    "installed models: " + (", ".join(sorted(models)) or "none"),
                )
            ]
        )
    return models[model].load().from_profile(doc, str(path))
