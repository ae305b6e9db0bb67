"""The person of the TLPC letter assembly (papers/001): they have orderings of the lettered parts
in mind, demonstrate them, use some more often than others, may change their mind half-way, and
accept the part the robot fetches only when it is the one they want next.

A profile (``orchestrator/hri/profiles/<name>.yaml``, ``model: tlpc``)::

    model: tlpc
    name: tlpc_01
    orderings:                   # words of the scene's letters, and how often they build each
      ROBOT: 0.5
      ROMOT: 0.3
      BOAT: 0.2
    demonstrate: [ROBOT, ROMOT, BOAT]   # what they show the robot, in order (default: orderings)
    head_start: {0: 0.3, 1: 0.5, 2: 0.2} # parts they put down themselves while the robot learns
    change_mind: 0.05            # chance, before each part, of going over to another of their
                                 # orderings that begins with what is built so far
    switch:                      # optional: from collaboration after + 1 on, these orderings
      after: 6                   # replace theirs (a new habit the robot must adapt to)
      orderings: {BEAT: 1.0}

A collaboration is one ordering built from start to end. The person's wish is what the
experiments judge against; the robot sees only the parts in the person's workspace. Docs:
``docs/participants.md``::

    person = open_participant("tlpc_01")
    person.reset(seed=3)
    person.begin()                 # 'ROBOT' (by weight), and their head start, e.g. 1
    person.wants_next(["R", "O"])      # 'B' (or, having changed their mind, 'M')
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hrc.errors import Diagnostic, Location, TreeError, is_finite, shown
from hrc.source import YMap

from .participant import Participant, profile_name

#: How long they hold a part handed to them before putting it down by their side (s): longer
#: than any verdict takes; the tree has them put it into their workspace or back first.
HOLD_TIME_S = 600.0

KEYS = ("model", "name", "orderings", "demonstrate", "head_start", "change_mind", "switch")


@dataclass(frozen=True)
class TlpcProfile:
    """A person of the letter assembly (see the module docstring for each field)."""

    name: str
    orderings: dict[str, float]
    demonstrate: tuple[str, ...]
    head_start: dict[int, float]
    change_mind: float
    switch_after: int | None
    switch_to: dict[str, float]
    #: Where each head start count is written (for warnings at its line).
    head_start_locs: dict[int, Location] = field(default_factory=dict, compare=False)


def _weights(
    doc: Any, loc: Location, what: str, letters: str | None, problems: list[Diagnostic]
) -> dict[str, float]:
    if not isinstance(doc, YMap) or not doc:
        problems.append(
            Diagnostic(loc, f"{what} must map words to how often they build them, e.g. {{ROBOT: 0.5}}")
        )
        return {}
    out: dict[str, float] = {}
    for word, weight in doc.items():
        here = doc.where(word)
        if not isinstance(word, str) or not word.isalpha() or not word.isupper():
            problems.append(Diagnostic(here, f"{what}: {shown(repr(word))} is not a word of capital letters"))
            continue
        if letters is not None:
            have, need = Counter(letters), Counter(word)
            bad = sorted(ch for ch in need if need[ch] > have[ch])
            if bad:
                problems.append(
                    Diagnostic(
                        here,
                        f"{what}.{word}: needs more parts with the letter(s) {', '.join(bad)} than there "
                        f"are ({', '.join(f'{ch}: {have[ch]}' for ch in bad)})",
                    )
                )
                continue
        ok = isinstance(weight, int | float) and not isinstance(weight, bool) and is_finite(weight)
        if not ok or weight <= 0:
            problems.append(
                Diagnostic(here, f"{what}.{word} must be a number > 0, got {shown(repr(weight))}")
            )
            continue
        out[word] = float(weight)
    return out


#: The letters of the ``lettered_blocks`` scene's fifteen parts (O twice: ROBOT needs two).
SCENE_LETTERS = "ROOBTMACEHILNSU"


def read_profile(doc: YMap, file: str, letters: str | None = SCENE_LETTERS) -> TlpcProfile:
    """Check and read a TLPC profile (``letters``: the letters of the parts, one per part; a word
    may use each as often as there are parts with it)."""
    problems: list[Diagnostic] = []
    for key in doc:
        if key not in KEYS:
            problems.append(Diagnostic(doc.where(key), f"unknown key {shown(repr(key))} in a tlpc profile"))
    orderings = _weights(doc.get("orderings"), doc.where("orderings"), "orderings", letters, problems)
    shown_words = doc.get("demonstrate", list(orderings))
    if (
        not isinstance(shown_words, list)
        or not all(isinstance(w, str) for w in shown_words)
        or not shown_words
    ):
        problems.append(Diagnostic(doc.where("demonstrate"), "demonstrate must be a list of their orderings"))
        shown_words = []
    for w in shown_words:
        if orderings and w not in orderings:
            problems.append(
                Diagnostic(doc.where("demonstrate"), f"demonstrate: {w!r} is not one of their orderings")
            )
    head = doc.get("head_start", YMap.empty(doc.where("head_start")))
    head_start: dict[int, float] = {}
    if not isinstance(head, YMap):
        problems.append(Diagnostic(doc.where("head_start"), "head_start must map part counts to chances"))
    else:
        for n, p in head.items():
            ok = isinstance(p, int | float) and not isinstance(p, bool) and is_finite(p) and 0 <= p <= 1
            if isinstance(n, bool) or not isinstance(n, int) or n < 0 or not ok:
                problems.append(
                    Diagnostic(head.where(n), f"head_start: {n!r}: {p!r} is not a count >= 0 and a chance")
                )
                continue
            head_start[n] = float(p)
        if head_start and abs(sum(head_start.values()) - 1.0) > 1e-6:
            problems.append(Diagnostic(doc.where("head_start"), "head_start's chances must add up to 1"))
    change = doc.get("change_mind", 0.0)
    if isinstance(change, bool) or not isinstance(change, int | float) or not 0 <= change <= 1:
        problems.append(
            Diagnostic(doc.where("change_mind"), f"change_mind must be a chance, got {shown(repr(change))}")
        )
        change = 0.0
    switch = doc.get("switch")
    after, switch_to = None, {}
    if switch is not None:
        if not isinstance(switch, YMap):
            problems.append(
                Diagnostic(doc.where("switch"), "switch must be {after: N, orderings: {WORD: w}}")
            )
        else:
            after = switch.get("after")
            if isinstance(after, bool) or not isinstance(after, int) or after < 0:
                problems.append(
                    Diagnostic(
                        switch.where("after"), f"switch.after must be a whole number >= 0, got {after!r}"
                    )
                )
                after = None
            switch_to = _weights(
                switch.get("orderings"), switch.where("orderings"), "switch.orderings", letters, problems
            )
    if problems:
        raise TreeError(problems)
    return TlpcProfile(
        name=profile_name(doc, file),
        orderings=orderings,
        demonstrate=tuple(shown_words),
        head_start=head_start or {1: 1.0},  # default: the first part, as the paper instructs
        head_start_locs={n: head.where(n) for n in head_start} if isinstance(head, YMap) else {},
        change_mind=float(change),
        switch_after=after,
        switch_to=switch_to,
    )


class TlpcTeacher(Participant):
    """A person who builds their orderings and accepts only the part they want next."""

    def __init__(self, profile: TlpcProfile):
        self.profile = profile
        self.name = profile.name
        self.rng = np.random.default_rng(0)
        self.collaborations = 0  # collaborations begun in this run (the switch counts them)
        self.word: str | None = None
        self.shown = 0  # orderings demonstrated in this run
        self._minded: str | None = None  # the sequence they last made up their mind at
        #: What the next collaborations are, set by an experiment's test phase: (ordering, head
        #: start) pairs taken in turn instead of drawing them; a head start of -1 is drawn from
        #: 1 to len - 1 (a random partial state to jump into), None from the profile's head_start.
        self.script: list[tuple[str, int | None]] = []

    @classmethod
    def from_profile(cls, doc: YMap, file: str) -> TlpcTeacher:
        return cls(read_profile(doc, file))

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 23]))

    def current_orderings(self) -> dict[str, float]:
        """Their orderings now (the switch's, once ``switch.after`` collaborations have passed)."""
        p = self.profile
        if p.switch_after is not None and self.collaborations > p.switch_after:
            return p.switch_to
        return p.orderings

    def demonstration(self) -> list[str] | None:
        """The next of their ``demonstrate`` orderings, as letters (None once all are shown)."""
        if self.shown >= len(self.profile.demonstrate):
            return None
        self.shown += 1
        return list(self.profile.demonstrate[self.shown - 1])

    def head_start(self) -> list[str]:
        """:meth:`begin` a collaboration; the first letters of its ordering, put down by them."""
        word, head = self.begin()
        return list(word[:head])

    def begin(self) -> tuple[str, int]:
        """A new collaboration: the ordering they build (by weight) and how many of its first parts
        they put down themselves while the robot learns."""
        self.collaborations += 1
        self._minded = None
        if self.script:
            self.word, scripted = self.script.pop(0)
            if scripted is not None and scripted < 0:
                scripted = int(self.rng.integers(1, len(self.word))) if len(self.word) > 1 else 0
            if scripted is not None:
                return self.word, min(scripted, len(self.word))
        else:
            self.word = self._draw(self.current_orderings())
        counts = sorted(self.profile.head_start)
        chances = np.array([self.profile.head_start[n] for n in counts])
        head = counts[int(self.rng.choice(len(counts), p=chances / chances.sum()))]
        return self.word, min(head, len(self.word))

    def wants_next(self, sequence: Sequence[str]) -> str | None:
        """The letter they want next after ``sequence`` (None: their ordering is complete); before
        it, with chance ``change_mind``, they go over to another ordering that begins with it (once
        per sequence: asked again at the same one, after a rejection, they want the same)."""
        if self.word is None:
            self.begin()
        assert self.word is not None
        built = "".join(sequence)
        if built != self._minded and self.rng.random() < self.profile.change_mind:
            others = {
                w: v
                for w, v in self.current_orderings().items()
                if w != self.word and w.startswith(built) and len(w) > len(built)
            }
            if others:
                self.word = self._draw(others)
        self._minded = built
        if not self.word.startswith(built) or len(built) >= len(self.word):
            return None
        return self.word[len(built)]

    def accept(self, part: str, requested: str | None) -> bool:
        return requested is not None and part == requested

    def body(self) -> Mapping[str, float]:
        """They keep a part handed to them until they have put it into their workspace or back
        (the hand's default puts a part down by their side after a second at rest)."""
        return {"hold_time_s": HOLD_TIME_S}

    def calibration(self) -> list[Diagnostic]:
        """A warning where the profile lets them begin with no part of their own: the paper's
        participants "are instructed to take the first one or few parts of their sequence"
        (papers/001 line 112)."""
        p = self.profile
        if p.head_start.get(0, 0.0) <= 0.0:
            return []
        where = p.head_start_locs.get(0, Location(p.name, 1, 1))
        return [
            Diagnostic(
                where,
                f"head_start: {p.head_start[0]:g} of their collaborations begin from an empty workspace, "
                "which the paper's instructions rule out; this teacher departs from the calibration",
                "give chances of one or more parts only, e.g. head_start: {1: 0.7, 2: 0.3} "
                "(docs/participants.md#the-tlpc-teacher-model-tlpc)",
                severity="warning",
            )
        ]

    def describe(self) -> dict[str, Any]:
        return {"participant": self.name, "model": "tlpc"}

    def _draw(self, weights: Mapping[str, float]) -> str:
        words = list(weights)
        w = np.array([weights[k] for k in words])
        return words[int(self.rng.choice(len(words), p=w / w.sum()))]
