"""The teacher of the transparent TD learning task (papers/003): they have a sequence of five
balls in mind and move a joystick in [-100, 100] while the robot acts, from what they see it do.

What they react to is what the robot measurably shows (the tree's ``robot_cues``): the ball the
head looks at (``gaze``), the ball the arm points at (``pointing``), the ball the hand hovers in
front of while it hesitates (``hand``). The habits are those Sec. V-B measured:

- without an anticipatory gaze they can tell the robot's choice only from the pointing gesture,
  so their feedback comes at its end; with one, it starts during the gaze;
- they react after a delay (``reaction_s``), move the stick to near full scale (``peak``), hold
  it (``hold_s``), and let it go back to neutral (``release_s``): the stick is used as a +-1
  signal, and most readings are near zero;
- during an uncertain, hesitating movement their feedback is negative, weakly for a right choice
  and strongly for a wrong one (``hesitation``);
- with chance ``wrong_feedback`` per action they give the opposite of what the action deserves
  on purpose (Sec. V-C traces the wrong feedback to the reward window, not to such flips: the
  shipped teachers flip at most 0.03 of actions);
- they answer an anticipatory gaze later than a pointing (``gaze_reaction_s``: Fig. 6's weak
  feedback during the gaze), take longer to turn the stick from negative to positive
  (``reverse_s``: "more time is required to turn negative feedback into positive feedback"), and
  with chance ``carry`` hold a move until the next thing they judge, into the next action (Sec.
  VI-B: the gaze's feedback "strongly influenced by the previous movement by the robot");
- the stick is one continuous signal: a move begun for one action is still held, or on its way
  back, when the next action begins.

A profile (``orchestrator/hri/profiles/<name>.yaml``, ``model: td_teacher``)::

    model: td_teacher
    name: td_01
    sequence: [ball_red, ball_blue, ball_green, ball_yellow, ball_purple]
    reaction_s: {mean: 0.45, sd: 0.1}
    rise_s: 0.25
    peak: [75, 100]
    hold_s: {mean: 2.5, sd: 0.6}
    release_s: 0.3
    hesitation: {right: -10, wrong: -25}
    wrong_feedback: 0.02
    gaze_reaction_s: {mean: 1.2, sd: 0.3}   # default: as reaction_s
    reverse_s: 0.5                          # default 0
    carry: 0.3                              # default 0

The sequence is what the experiment judges the robot against; the robot never reads it. Docs:
``docs/participants.md``::

    teacher = open_participant("td_01")
    teacher.reset(seed=0)
    teacher.joystick_begin(0.0)
    teacher.joystick({"step": 0, "gaze": "ball_red", "pointing": None, "hand": None}, 0.0)   # 0.0
    teacher.joystick({"step": 0, "gaze": "ball_red", "pointing": None, "hand": None}, 1.0)   # ~ +90
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hrc.errors import Diagnostic, Location, TreeError, is_finite, shown
from hrc.source import YMap

from .participant import Participant, profile_name

KEYS = (
    "model",
    "name",
    "sequence",
    "reaction_s",
    "rise_s",
    "peak",
    "hold_s",
    "release_s",
    "hesitation",
    "wrong_feedback",
    "gaze_reaction_s",
    "reverse_s",
    "carry",
)


#: The most deliberate sign errors a calibrated teacher makes (issue 26; papers/003 line 248).
MAX_FLIPS = 0.03


@dataclass(frozen=True)
class TdTeacherProfile:
    """A teacher of the pointing sequence (see the module docstring for each field)."""

    name: str
    sequence: tuple[str, ...]
    reaction_s: tuple[float, float]  # mean, sd
    rise_s: float
    peak: tuple[float, float]  # low, high
    hold_s: tuple[float, float]  # mean, sd
    release_s: float
    hesitation: tuple[float, float]  # right, wrong
    wrong_feedback: float
    sequence_at: Location | None = None  # where the profile file gives the sequence
    gaze_reaction_s: tuple[float, float] | None = None  # mean, sd; None: as reaction_s
    reverse_s: float = 0.0
    carry: float = 0.0
    wrong_feedback_at: Location | None = None


def _number(
    doc: YMap, key: str, default: float, low: float, high: float, problems: list[Diagnostic]
) -> float:
    value = doc.get(key, default)
    ok = isinstance(value, int | float) and not isinstance(value, bool) and is_finite(value)
    if not ok or not low <= value <= high:
        problems.append(
            Diagnostic(
                doc.where(key), f"{key} must be a number from {low:g} to {high:g}, got {shown(repr(value))}"
            )
        )
        return default
    return float(value)


def _mean_sd(
    doc: YMap, key: str, default: tuple[float, float], problems: list[Diagnostic]
) -> tuple[float, float]:
    value = doc.get(key)
    if value is None:
        return default
    if not isinstance(value, YMap):
        problems.append(Diagnostic(doc.where(key), f"{key} must be {{mean: S, sd: S}} in seconds"))
        return default
    mean = _number(value, "mean", default[0], 0.0, 30.0, problems)
    sd = _number(value, "sd", default[1], 0.0, 10.0, problems)
    return mean, sd


def read_profile(doc: YMap, file: str) -> TdTeacherProfile:
    """Check and read a ``td_teacher`` profile; every problem is reported at its line."""
    problems: list[Diagnostic] = []
    for key in doc:
        if key not in KEYS:
            problems.append(
                Diagnostic(doc.where(key), f"unknown key {shown(repr(key))} in a td_teacher profile")
            )
    seq = doc.get("sequence")
    if not isinstance(seq, list) or not seq or not all(isinstance(b, str) and b for b in seq):
        problems.append(
            Diagnostic(
                doc.where("sequence"), "sequence must be a list of the balls in order, e.g. [ball_red, ...]"
            )
        )
        seq = []
    peak = doc.get("peak", [75, 100])
    if (
        not isinstance(peak, list)
        or len(peak) != 2
        or not all(isinstance(p, int | float) and not isinstance(p, bool) and is_finite(p) for p in peak)
        or not 0 < peak[0] <= peak[1] <= 100
    ):
        problems.append(
            Diagnostic(doc.where("peak"), f"peak must be [low, high] within (0, 100], got {peak!r}")
        )
        peak = [75, 100]
    hes = doc.get("hesitation", YMap.empty(doc.where("hesitation")))
    if not isinstance(hes, YMap):
        problems.append(Diagnostic(doc.where("hesitation"), "hesitation must be {right: F, wrong: F}"))
        hes = YMap.empty(doc.where("hesitation"))
    right = _number(hes, "right", -10.0, -100.0, 100.0, problems)
    wrong = _number(hes, "wrong", -25.0, -100.0, 100.0, problems)
    profile = TdTeacherProfile(
        name=profile_name(doc, file),
        sequence=tuple(seq),
        sequence_at=doc.where("sequence"),
        reaction_s=_mean_sd(doc, "reaction_s", (0.45, 0.1), problems),
        rise_s=_number(doc, "rise_s", 0.25, 0.0, 5.0, problems),
        peak=(float(peak[0]), float(peak[1])),
        hold_s=_mean_sd(doc, "hold_s", (2.0, 0.6), problems),
        release_s=_number(doc, "release_s", 0.3, 0.0, 5.0, problems),
        hesitation=(right, wrong),
        wrong_feedback=_number(doc, "wrong_feedback", 0.0, 0.0, 1.0, problems),
        gaze_reaction_s=_mean_sd(doc, "gaze_reaction_s", (0.0, 0.0), problems)
        if "gaze_reaction_s" in doc
        else None,
        reverse_s=_number(doc, "reverse_s", 0.0, 0.0, 10.0, problems),
        carry=_number(doc, "carry", 0.0, 0.0, 1.0, problems),
        wrong_feedback_at=doc.where("wrong_feedback"),
    )
    if problems:
        raise TreeError(problems)
    return profile


@dataclass
class _Response:
    """One move of the stick: from ``start`` (s) it goes from ``origin`` to ``target`` in
    ``rise`` s, holds ``hold`` s (None: for as long as the cue lasts) and goes back to 0 in
    ``release`` s."""

    start: float
    origin: float
    target: float
    rise: float
    hold: float | None
    release: float
    before: _Response | None = None  # the move it follows: the stick does that until ``start``

    def value(self, t: float) -> float:
        dt = t - self.start
        if dt <= 0.0:
            return self.before.value(t) if self.before is not None else self.origin
        if dt < self.rise:
            return self.origin + (self.target - self.origin) * dt / self.rise
        if self.hold is None or dt < self.rise + self.hold:
            return self.target
        back = dt - self.rise - self.hold
        if back < self.release:
            return self.target * (1.0 - back / self.release)
        return 0.0


class TdTeacher(Participant):
    """A teacher who judges each pointing against their sequence and moves the joystick."""

    def __init__(self, profile: TdTeacherProfile):
        self.profile = profile
        self.name = profile.name
        self.rng = np.random.default_rng(0)
        self.response: _Response | None = None
        self.judged: tuple[str, str] | None = None  # (what they judge from, the ball)
        self.flip = False
        self.delay = profile.reaction_s[0]
        self.peak = profile.peak[1]
        self.hold = profile.hold_s[0]
        self.gaze_delay = (profile.gaze_reaction_s or profile.reaction_s)[0]
        self.carried = False  # this action's move is held until the next thing they judge
        self.confirmed = False  # a pointing has confirmed the gaze being judged
        self.last = 0.0
        #: For each action begun, whether they gave it the wrong sign on purpose (their
        #: ``wrong_feedback``): what an experiment compares the rewards' wrong signs with.
        self.flips: list[bool] = []

    @classmethod
    def from_profile(cls, doc: YMap, file: str) -> TdTeacher:
        return cls(read_profile(doc, file))

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 31]))

    def correct(self, step: int) -> str:
        """The ball they want at ``step`` (the sequence repeats past its end)."""
        return self.profile.sequence[step % len(self.profile.sequence)]

    def joystick_begin(self, t: float) -> None:
        """A new action: something new to judge. The stick is where their last move left it
        (still held, or on its way back to neutral): the feedback is continuous (Sec. VI-B: "the
        feedback recorded during the gazing movement was strongly influenced by the previous
        movement by the robot")."""
        p = self.profile
        self.judged = None
        self.flip = bool(self.rng.random() < p.wrong_feedback)
        self.flips.append(self.flip)
        self.delay = max(0.05, float(self.rng.normal(*p.reaction_s)))
        self.peak = float(self.rng.uniform(*p.peak))
        self.hold = max(0.1, float(self.rng.normal(*p.hold_s)))
        # Drawn only when the profile has them, so that a profile without them draws as before:
        if p.gaze_reaction_s is not None:
            self.gaze_delay = max(0.05, float(self.rng.normal(*p.gaze_reaction_s)))
        if p.carry > 0.0:
            self.carried = bool(self.rng.random() < p.carry)

    def joystick(self, seen: Mapping[str, Any], t: float) -> float:
        step = seen.get("step")
        if not isinstance(step, int) or isinstance(step, bool):
            return self.last
        want = self.correct(step)
        cue: tuple[str, str] | None = None
        for kind in ("pointing", "gaze", "hand"):  # the clearest cue they have
            ball = seen.get(kind)
            if isinstance(ball, str):
                cue = (kind, ball)
                break
        if (
            cue is not None
            and cue != self.judged
            and not (self.judged is not None and self.judged[0] != "hand" and cue[1] == self.judged[1])
        ):  # something new to judge (a gaze then a pointing at the same ball is one judgement)
            self.judged, self.confirmed = cue, False
            right = cue[1] == want
            p = self.profile
            if cue[0] == "hand":
                target, hold = p.hesitation[0 if right else 1], None
            else:
                target, hold = (self.peak if right else -self.peak), None if self.carried else self.hold
            if self.flip:
                target = -target
            delay = self.gaze_delay if cue[0] == "gaze" and p.gaze_reaction_s is not None else self.delay
            self._move(t + delay, target, hold)
        elif (
            cue is not None
            and cue[0] == "pointing"
            and self.judged is not None
            and self.judged[0] == "gaze"
            and self.response is not None
            and self.response.start > t + self.delay
            and not self.confirmed
        ):  # the pointing confirms the gaze they had not answered yet: they answer now
            self.confirmed = True
            self._move(t + self.delay, self.response.target, self.response.hold)
        self.last = (
            float(np.clip(self.response.value(t), -100.0, 100.0)) if self.response is not None else 0.0
        )
        return self.last

    def _move(self, start: float, target: float, hold: float | None) -> None:
        """Begin a move of the stick to ``target`` at ``start`` (from wherever it is then)."""
        before = self.response
        if before is not None and before.start > start:
            before = before.before  # a move that had not begun yet is replaced
        origin = before.value(start) if before is not None else 0.0
        if origin < 0.0 < target:
            start += self.profile.reverse_s  # slower to turn negative feedback into positive (Sec. V-B)
            origin = before.value(start) if before is not None else 0.0
        if before is not None:
            before.before = None  # only the last move before this one matters now
        self.response = _Response(
            start, origin, target, self.profile.rise_s, hold, self.profile.release_s, before
        )

    def describe(self) -> dict[str, Any]:
        return {"participant": self.name, "model": "td_teacher"}

    def calibration(self) -> list[Diagnostic]:
        """A warning when they flip the sign of more than 0.03 of actions on purpose: the paper
        traces its wrong feedback to the reward window (Sec. V-C, papers/003 line 248)."""
        p = self.profile
        if p.wrong_feedback <= MAX_FLIPS:
            return []
        return [
            Diagnostic(
                p.wrong_feedback_at or Location(p.name, 1, 1),
                f"wrong_feedback: {p.wrong_feedback:g} of the actions get the wrong sign on purpose, above "
                f"{MAX_FLIPS:g}; the paper's wrong feedback came from the reward window, and this teacher "
                "departs from the calibration",
                "at most 0.03; wrong signs then come from the timing (docs/participants.md)",
                severity="warning",
            )
        ]


def check_sequence(profile: TdTeacherProfile, balls: Sequence[str]) -> None:
    """Raise a :class:`TreeError` at the profile's ``sequence:`` when it names a ball that is not
    one of ``balls`` (the scene's): such a teacher would call every pointing wrong."""
    bad = [b for b in profile.sequence if b not in balls]
    if bad:
        where = profile.sequence_at or Location(profile.name, 1, 1)
        message = f"sequence: {', '.join(bad)} not among the balls ({', '.join(balls)})"
        raise TreeError([Diagnostic(where, message)])
