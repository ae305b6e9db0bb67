"""The ERAO experiment's person (:mod:`hrc.orchestrator.experiments.erao`): the participant as
the experiment watches it, and what their profile says of a handover.

- :class:`Observed`: every reaction recorded with the world's clock (the emotion felt and the
  one recognised, the settings the handover ran with);
- :class:`Reinjected`: the fair test's person, put in each emotion of a script in turn;
- :func:`within_stated`: what the robot did stays within the tolerances the profile file states;
- :func:`negative_chances`: the chance of a negative emotion from the profile's own equations.

::

    observed = Observed(open_participant("cautious"), world)
    ...  # run the tree with observed as its PARTICIPANT
    felt = [r["felt"] for r in observed.records]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hrc.orchestrator.hri.erao_participant import DISCOMFORTS, EraoParticipant, EraoProfile
from hrc.orchestrator.hri.participant import Participant
from hrc.orchestrator.world import World
from hrc.policies.erao import EMOTIONS, NEGATIVE

# -- the participant as the experiment watches it -----------------------------------------------


class Observed(Participant):
    """A participant whose every reaction is recorded with the world's clock: the emotion truly
    felt and the one recognised, and the settings the handover ran with. ``most`` handovers per
    episode at most (then they ask for nothing more: the episode ends)."""

    def __init__(self, person: Participant, world: World, most: int | None = None):
        self.person, self.world, self.most = person, world, most
        self.name = person.name
        self.records: list[dict[str, Any]] = []
        self.asked = 0
        self._untimed = 0  # records of the episode in progress (their at_s comes at its end)

    def timed(self, clock: float) -> None:
        """The episode that just ended began at ``clock`` (s): its handovers get their run time."""
        for r in self.records[self._untimed :]:
            r["at_s"] = clock + r["t"]
        self._untimed = len(self.records)

    def reset(self, seed: int) -> None:
        self.person.reset(seed)
        self.asked = 0

    def body(self) -> Mapping[str, float]:
        return self.person.body()

    def request(self, parts: Sequence[str]) -> str | None:
        if self.most is not None and self.asked >= self.most:
            return None
        self.asked += 1
        return self.person.request(parts)

    def react(self, experience: Mapping[str, Any]) -> str:
        seen = self.person.react(experience)
        self.records.append(
            {
                "t": float(self.world.time_s),
                "felt": self.person.felt() or seen,
                "seen": seen,
                "speed": "stop" if float(experience.get("halt_s") or 0.0) > 0 else experience.get("speed"),
                "drop_off": experience.get("drop_off_distance"),
                "delay": experience.get("delay_s"),
                "experience": dict(experience),
            }
        )
        return seen

    def felt(self) -> str | None:
        return self.person.felt()

    def describe(self) -> dict[str, Any]:
        return self.person.describe()


class Reinjected(Participant):
    """The test phase's person: before each handover they are put in the next state of
    ``script`` (:meth:`EraoParticipant.assume`), and the robot is shown that state; their true
    reaction to the handover is recorded with what the robot did, judged against the tolerances
    their profile states. They ask for one part per episode (one test situation), and for
    nothing once the script is done."""

    def __init__(self, person: EraoParticipant, script: list[str]):
        self.person, self.script = person, script
        self.name = person.name
        self.index = 0
        self.asked = False  # asked for this episode's part
        self.records: list[dict[str, Any]] = []
        person.assume(script[0])

    @property
    def finished(self) -> bool:
        return self.index >= len(self.script)

    def reset(self, seed: int) -> None:
        self.person.reset(seed)
        self.asked = False

    def body(self) -> Mapping[str, float]:
        return self.person.body()

    def request(self, parts: Sequence[str]) -> str | None:
        if self.finished or self.asked:
            return None
        self.asked = True
        return self.person.request(parts)

    def react(self, experience: Mapping[str, Any]) -> str:
        self.person.react(experience)
        felt = self.person.felt() or "neutral"
        self.records.append(
            {
                "state": self.script[self.index],
                "felt": felt,
                "within_stated": within_stated(self.person, experience),
                "halt_s": float(experience.get("halt_s") or 0.0),
                "right_part": bool(experience.get("right_part", True)),
            }
        )
        self.index += 1
        if self.finished:
            return felt
        self.person.assume(self.script[self.index])  # the next test situation
        return self.script[self.index]

    def felt(self) -> str | None:
        return self.records[-1]["felt"] if self.records else None

    def describe(self) -> dict[str, Any]:
        return self.person.describe()


def within_stated(person: EraoParticipant, experience: Mapping[str, Any]) -> bool:
    """What the robot measurably did stays within every tolerance the profile file states."""
    p = person.profile
    speed = float(experience.get("peak_tool_speed") or 0.0)
    reach = float(experience.get("reach_m") or 0.0)
    waited = float(experience.get("waited_s") or 0.0)
    return (
        speed <= p.comfort_speed + p.speed_tolerance
        and abs(reach - p.preferred_reach) <= p.reach_tolerance
        and waited <= p.patience_s + p.wait_tolerance_s
        and bool(experience.get("right_part", True))
    )


def _script(seed: int, per_emotion: int) -> list[str]:
    """Every emotion ``per_emotion`` times, each round in an order shuffled by the seed."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, 13]))
    script: list[str] = []
    for _ in range(per_emotion):
        script.extend(EMOTIONS[i] for i in rng.permutation(len(EMOTIONS)))
    return script


# -- what a profile can reach ----------------------------------------------------------------------


def negative_chances(profile: EraoProfile, experiences: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Per handover of a run of ``experiences`` (from nothing carried): the emotion the profile's
    equations give without the day-to-day noise, and the chance of a negative emotion with it.

    P1-P4 give the fresh discomforts, P8 what is carried, P5 the total D with its noise
    eps ~ N(0, sigma_n^2); by P6-P7 the emotion is negative when D + eps >= theta_n, some term is
    above 0 and the largest term is felt as a negative emotion: that chance is
    P(eps >= theta_n - D) = erfc((theta_n - D) / (sigma_n sqrt 2)) / 2.
    """
    person = EraoParticipant(profile)
    carried = dict.fromkeys(DISCOMFORTS, 0.0)
    out = []
    for experience in experiences:
        fresh = person.discomfort(experience)  # Eqs. P1-P4
        terms = {k: max(fresh[k], profile.carry_over * carried[k]) for k in DISCOMFORTS}  # Eq. P8
        carried = terms
        total = sum(terms.values())  # Eq. P5 without its noise
        strongest = max(DISCOMFORTS, key=lambda k: terms[k])  # Eq. P7 (ties: the first, as feel())
        felt_as = profile.emotions[strongest] if terms[strongest] > 0 else "neutral"
        if total < profile.happy_below:  # Eq. P6
            emotion = "happiness"
        elif total < profile.negative_above:
            emotion = "neutral"
        else:
            emotion = felt_as
        if felt_as not in NEGATIVE:
            chance = 0.0
        elif profile.noise == 0.0:
            chance = 1.0 if total >= profile.negative_above else 0.0
        else:
            chance = 0.5 * math.erfc((profile.negative_above - total) / (profile.noise * math.sqrt(2.0)))
        out.append({"emotion": emotion, "negative_chance": chance, "discomfort": round(total, 4)})
    return out
