"""Task nodes of the world around the robot: deviations that happen to the parts, and a step the
person does while the robot watches.

``deviate`` injects the eIRL paper's deviations physically and reproducibly (seeded by the
episode): a part moved out of the robot's reach, a part taken away, a grasp made to slip. It does
not make anything fail by itself: the skills fail later, with their own reasons (``unreachable``,
``object_missing``, ``grasp_missed`` / ``grasp_lost``). A part already resting on one of the
places ``leave_on`` lists (assembled by an earlier step) is left alone::

    - deviate: {parts: [heater, tray, ring], chance: 0.3}           # each part, 30 %, any kind
    - deviate: {parts: [heater], plan: {heater: out_of_reach}}       # exactly this one
    - deviate: {parts: [tray], chance: 0.3, leave_on: [place_tray]}   # unless placed already

``person_place`` is a step only the person can do (the heavy base): the person's hand takes the
part and puts it on its place; the node succeeds when the world shows it there::

    - person_place: {part: base, place: place_box}
"""

from __future__ import annotations

from typing import Any, cast

from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input, Node, Output, PortError

from .world import DeviationWorld, PersonTaskWorld, node_needs

#: The kinds of deviation ``deviate`` can inject, and the skill failure each leads to.
KINDS = {"out_of_reach": "unreachable", "taken": "object_missing", "slip": "grasp_missed or grasp_lost"}


class Deviate(Node):
    """Inject deviations into parts: each of ``parts`` gets one with probability ``chance`` (a kind
    drawn from ``kinds``), or the kind ``plan`` names for it."""

    type_name = "deviate"
    ports = (
        Input("parts", list, doc="the parts that may be affected", names="part"),
        Input("chance", float, 0.0, "probability that a part gets a deviation", minimum=0.0),
        Input("kinds", list, list(KINDS), "the kinds to draw from: " + ", ".join(KINDS)),
        Input("plan", dict, {}, "forced deviations: part -> kind (overrides chance)", names="part"),
        Input("far_place", str, "place_out_of_reach", "where an out-of-reach part is moved", names="place"),
        Input(
            "leave_on",
            list,
            [],
            "places: a part already resting on one of them is left alone (it has been assembled)",
            names="place",
        ),
        Output("injected", "the key that receives {part: kind} of what was injected"),
    )

    needs_world = (DeviationWorld,)

    def setup(self, **kwargs: Any) -> None:
        node_needs(self, DeviationWorld)

    def update(self) -> Status:
        world = cast(DeviationWorld, self.context.world)
        chance, kinds, plan = float(self.input("chance")), list(self.input("kinds")), dict(self.input("plan"))
        for kind in [*kinds, *plan.values()]:
            if kind not in KINDS:
                raise PortError(
                    f"{self.path}: unknown deviation kind {kind!r}; the kinds are {', '.join(KINDS)}"
                )
        if not 0.0 <= chance <= 1.0:
            raise PortError(f"{self.path}: 'chance' must be between 0 and 1, got {chance}")
        leave_on = [str(place) for place in self.input("leave_on")]
        if leave_on:
            _require_places(world, leave_on, self.path)
        for port, names in (("plan", list(plan)), ("parts", list(self.input("parts")))):
            unknown = [p for p in names if p not in world.parts]
            if unknown:
                known = ", ".join(world.parts)
                raise PortError(f"{self.path}: '{port}' names {unknown}, not parts of the scene ({known})")
        injected: dict[str, str] = {}
        for part in self.input("parts"):
            draw = self.rng.random()  # a draw for every part: a plan leaves the others' draws alone
            kind = plan.get(part)
            if kind is None and kinds and draw < chance:
                kind = kinds[int(self.rng.integers(len(kinds)))]
            if kind is None:
                continue
            if any(cast(PersonTaskWorld, world).on_place(part, place) for place in leave_on):
                continue  # assembled already: nothing left to deviate
            if kind == "out_of_reach":
                world.displace(part, self.input("far_place"))
            elif kind == "taken":
                world.take_away(part)
            else:
                world.make_slip(part)
            injected[part] = kind
        self.context.record.setdefault("injected", []).append(injected)
        self.output("injected", injected)
        self.feedback_message = ", ".join(f"{p}: {k}" for p, k in injected.items()) or "none"
        return Status.SUCCESS


def _require_places(world: object, places: list[str], path: str) -> None:
    """``leave_on`` needs a world that tells where a part rests, and places it has."""
    if not isinstance(world, PersonTaskWorld):
        raise PortError(
            f"{path}: 'leave_on' needs a world that can tell where a part rests; "
            f"{type(world).__name__} cannot"
        )
    unknown = [p for p in places if p not in world.places]
    if unknown:
        raise PortError(
            f"{path}: 'leave_on' names {unknown}, not places of the scene ({', '.join(world.places)})"
        )


class PersonPlace(Node):
    """The person takes ``part`` and puts it on ``place``; the robot waits, watching the world."""

    type_name = "person_place"
    ports = (
        Input("part", str, doc="the part the person places", names="part"),
        Input("place", str, doc="where it goes", names="place"),
        Input("timeout_s", float, 60.0, "how long to wait for it (simulated s)", minimum=0.0),
    )

    needs_world = (PersonTaskWorld,)

    def setup(self, **kwargs: Any) -> None:
        node_needs(self, PersonTaskWorld)

    def initialise(self) -> None:
        self.started = self.now
        self.asked = False

    def update(self) -> Status:
        world = cast(PersonTaskWorld, self.context.world)
        part, place = self.input("part"), self.input("place")
        if not self.asked:
            self.asked = True
            if part not in world.parts or place not in world.places:  # a name known only at run time
                what, name, known = (
                    ("part", part, world.parts) if part not in world.parts else ("place", place, world.places)
                )
                return self.fail(
                    FailureReason.OBJECT_MISSING,
                    f"no {what} '{name}' in the scene ({what}s: {', '.join(known)})",
                )
            if world.on_place(part, place):
                return Status.SUCCESS
            world.person_pick_place(part, place)
            return Status.RUNNING
        if not world.person_busy() and world.on_place(part, place):
            return Status.SUCCESS
        if self.now - self.started >= self.input("timeout_s"):
            return self.fail(FailureReason.TIMEOUT, f"the person did not put '{part}' on '{place}'")
        return Status.RUNNING
