"""The eIRL box assembly's deviations, injected physically: the skills find the failures themselves.

Headless and seeded; every check is on the simulated world (where the parts are, what the skills
reported). Contact physics matters for the slip and the person's placing: those run in dynamic
mode; the rest runs in both modes, or in kinematic mode where contacts are not the point.
"""

from __future__ import annotations

import io
import json

import numpy as np
import pytest

from hrc.orchestrator import Registry, load_tree_text, run
from hrc.scenes.person import PersonParams
from hrc.scenes.world import MujocoWorld

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

PHYSICS = ["kinematic", "dynamic"]
SPOTS = {"base": "place_box", "heater": "place_heater", "tray": "place_tray", "ring": "place_ring"}


def registry() -> Registry:
    """The default registry: ``deviate`` and ``person_place`` are the skills' own task nodes."""
    return Registry.default()


def run_box(root: str, world: MujocoWorld) -> tuple:
    """Run a tree in the box assembly; the result and the events of the log."""
    reg = registry()
    log = io.StringIO()
    tree = load_tree_text("version: 1\nscene: box_assembly\nroot:\n" + root, registry=reg)
    result = run(tree, world=world, registry=reg, seed=0, log=log)
    assert world.min_limit_margin >= 0.0, world.min_limit_margin  # no joint ever left its range
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    return result, events


def skills(result, type_name: str) -> list[dict]:
    return [s for s in result.episodes[0].record.get("skills", []) if s["type"] == type_name]


def pick_and_place(*parts: str) -> str:
    return "  sequence:\n" + "".join(
        f"    - pick: {{part: {p}}}\n    - place: {{part: {p}, place: {SPOTS[p]}}}\n" for p in parts
    )


def offset(world: MujocoWorld, part: str, place: str) -> float:
    """Horizontal distance of the part from the place (m)."""
    return float(np.linalg.norm(world.part_pos(part)[:2] - world.site_pos(place)[:2]))


def at_rest(world: MujocoWorld, part: str) -> bool:
    dof = world.scene.part_dofs[part]
    return float(np.abs(world.data.qvel[dof : dof + 6]).max()) < 1e-2


def upright(world: MujocoWorld, part: str) -> bool:
    """The part's z axis is within 2 degrees of vertical (it was not knocked over)."""
    return float(world.body_pose(part)[1][2, 2]) > np.cos(np.radians(2.0))


# ------------------------------------------------------------------------------ any order of the steps


@pytest.mark.parametrize("physics", PHYSICS)
@pytest.mark.parametrize("order", [("heater", "tray", "ring"), ("ring", "tray", "heater")])
def test_the_robot_places_the_parts_on_their_spots_in_any_order(physics, order):
    world = MujocoWorld("box_assembly", physics=physics)
    result, _ = run_box(pick_and_place(*order), world)
    assert result.ok, result.episodes[0].outcomes
    for part in order:
        assert offset(world, part, SPOTS[part]) <= 0.01, part
        assert world.on_place(part, SPOTS[part]) and upright(world, part)
    assert [s["part"] for s in skills(result, "place")] == list(order)


def test_fig5_the_person_puts_the_base_in_then_the_robot_the_other_parts():
    """The paper's optimal policy in dynamic physics: nothing is knocked, every part ends on its spot."""
    world = MujocoWorld("box_assembly", physics="dynamic")
    root = pick_and_place("heater", "tray", "ring").replace(
        "  sequence:\n", "  sequence:\n    - person_place: {part: base, place: place_box}\n", 1
    )
    result, events = run_box(root, world)
    assert result.ok, result.episodes[0].outcomes
    for part, place in SPOTS.items():
        assert offset(world, part, place) <= 0.01, part
        assert world.on_place(part, place) and upright(world, part) and at_rest(world, part), part
    actions = [(e["action"], e["part"]) for e in events if e.get("event") == "person"]
    assert actions == [("pick_place", "base"), ("take", "base"), ("place", "base")]


# ------------------------------------------------------------------------------------------ deviations


@pytest.mark.parametrize("physics", PHYSICS)
def test_a_part_moved_out_of_reach_makes_pick_fail_unreachable(physics):
    world = MujocoWorld("box_assembly", physics=physics)
    quat0 = world.body_pose("tray")[1]
    result, events = run_box(
        "  sequence:\n    - deviate: {parts: [tray], plan: {tray: out_of_reach}}\n"
        "    - force_success:\n        child: {pick: {part: tray}}\n    - wait: {seconds: 0.5}\n",
        world,
    )
    (pick,) = skills(result, "pick")
    assert pick["reason"] == "unreachable"
    assert offset(world, "tray", "place_out_of_reach") <= 1e-3 and world.on_place(
        "tray", "place_out_of_reach"
    )
    assert world.part_pos("tray")[2] == pytest.approx(world.rest_height("tray"), abs=1e-3)  # on the table
    np.testing.assert_allclose(world.body_pose("tray")[1], quat0, atol=1e-3)  # orientation kept
    assert at_rest(world, "tray") and world.part_present("tray")
    assert {"event": "deviation", "kind": "out_of_reach", "part": "tray", "place": "place_out_of_reach"} in [
        {k: e[k] for k in ("event", "kind", "part", "place") if k in e} for e in events
    ]


def test_parts_moved_to_the_same_place_lie_side_by_side():
    world = MujocoWorld("box_assembly", physics="dynamic")
    for part in ("heater", "tray", "ring"):
        world.displace(part, "place_out_of_reach")
    for _ in range(50):
        world.advance()
    assert world.on_place("heater", "place_out_of_reach")  # the first one is on the place
    bodies = {world.scene.part_bodies[p] for p in ("heater", "tray", "ring")}
    for part in ("heater", "tray", "ring"):
        assert world.part_pos(part)[2] == pytest.approx(world.rest_height(part), abs=1e-3), part
        assert at_rest(world, part) and upright(world, part)
        assert not {int(world.model.geom_bodyid[g]) for g in world.part_contacts(part)} & bodies, part
        assert np.linalg.norm(world.part_pos(part)) > 1.0  # still out of the robot's reach


@pytest.mark.parametrize("physics", PHYSICS)
def test_a_part_taken_away_is_missing_and_pick_fails_before_moving(physics):
    world = MujocoWorld("box_assembly", physics=physics)
    home_tool = world.tool_pose()[0]
    result, events = run_box(
        "  sequence:\n    - deviate: {parts: [ring], plan: {ring: taken}}\n    - wait: {seconds: 1.0}\n"
        "    - force_success:\n        child: {pick: {part: ring}}\n    - pick: {part: heater}\n",
        world,
    )
    first, second = skills(result, "pick")
    assert first["reason"] == "object_missing" and first["duration_s"] == 0.0 and "plans" not in first
    assert second["outcome"] == "SUCCESS"
    assert not world.part_present("ring")
    assert world.part_present("heater") and world.in_gripper("heater")  # held: present
    assert world.part_present("tray") and world.part_present("base")  # on the table
    assert world.part_pos("ring")[2] < -0.5 and at_rest(world, "ring")  # it lies still, off the table
    assert np.linalg.norm(home_tool - world.tool_pose()[0]) > 0.05  # the arm did move for the heater
    assert any(e.get("event") == "deviation" and e["kind"] == "taken" and e["part"] == "ring" for e in events)


def test_part_present_holds_in_the_box_and_in_the_persons_hand():
    world = MujocoWorld("box_assembly", physics="kinematic")
    world.person_pick_place("base", "place_box")
    while not world.in_person_hand("base"):
        world.advance()
    assert world.part_present("base")
    while world.person_busy():
        world.advance()
    assert world.on_place("base", "place_box") and world.part_present("base")


@pytest.mark.parametrize("physics", PHYSICS)
def test_a_slipping_grasp_fails_once_and_the_retry_lifts_the_part(physics):
    world = MujocoWorld("box_assembly", physics=physics)
    z0 = world.part_pos("heater")[2]
    result, events = run_box(
        "  sequence:\n    - deviate: {parts: [heater], plan: {heater: slip}}\n"
        "    - force_success:\n        child: {pick: {part: heater}}\n    - pick: {part: heater}\n",
        world,
    )
    first, second = skills(result, "pick")
    assert first["reason"] in ("grasp_missed", "grasp_lost"), first
    assert second["outcome"] == "SUCCESS" and second["lift_m"] >= 0.10
    assert world.in_gripper("heater") and world.part_pos("heater")[2] - z0 >= 0.10
    np.testing.assert_array_equal(world.model.geom_friction, world.slips.friction0)  # restored
    assert any(e.get("event") == "deviation" and e["kind"] == "slip" for e in events)


def test_reset_undoes_every_deviation():
    world = MujocoWorld("box_assembly", physics="dynamic")
    start = {p: world.part_pos(p) for p in world.parts}
    world.displace("tray", "place_out_of_reach")
    world.take_away("ring")
    world.make_slip("heater")
    world.person_pick_place("base", "place_box")
    for _ in range(20):
        world.advance()
    world.reset(0)
    for part in world.parts:
        np.testing.assert_allclose(world.part_pos(part), start[part], atol=1e-9)
        assert world.part_present(part)
    assert not world.person_busy() and world.slips.state == {}
    np.testing.assert_array_equal(world.model.geom_friction, world.slips.friction0)


def test_deviations_refuse_a_held_part_and_unknown_names():
    world = MujocoWorld("box_assembly", physics="kinematic")
    with pytest.raises(ValueError, match="no part"):
        world.take_away("lid")
    with pytest.raises(ValueError, match="no place"):
        world.displace("tray", "place_nowhere")
    world.person_pick_place("base", "place_box")
    with pytest.raises(ValueError, match="busy"):
        world.person_pick_place("heater", "place_heater")
    while not world.in_person_hand("base"):
        world.advance()
    with pytest.raises(ValueError, match="held"):
        world.take_away("base")


# ------------------------------------------------------------------------------ the person places a part


def test_the_persons_hand_moves_at_their_speeds_and_takes_before_it_places():
    world = MujocoWorld("box_assembly", physics="kinematic")
    params = PersonParams(reach_speed=0.4, retract_speed=0.25)
    world.set_person_body({"reach_speed": params.reach_speed, "retract_speed": params.retract_speed})
    world.person_pick_place("base", "place_box")
    world.pop_events()
    hand, dt, actions = world.hand.mocap_pos(), world.control_period_s, []
    while world.person_busy():
        world.advance()
        new = world.hand.mocap_pos()
        assert float(np.linalg.norm(new - hand)) / dt <= params.reach_speed + 1e-9  # never faster
        hand = new
        actions += [e["action"] for e in world.pop_events() if e.get("event") == "person"]
    assert actions == ["take", "place"]  # it takes the base, then places it
    assert np.allclose(hand, world.site_pos("person_rest"))


@pytest.mark.parametrize("physics", PHYSICS)
def test_the_person_puts_the_base_on_its_spot_and_comes_back_to_rest(physics):
    world = MujocoWorld("box_assembly", physics=physics)
    carried_above = 0.0
    world.person_pick_place("base", "place_box")
    assert world.person_busy()
    for _ in range(1000):  # 20 s at most
        world.advance()
        if world.in_person_hand("base"):
            carried_above = max(carried_above, float(world.part_pos("base")[2]))
        if not world.person_busy():
            break
    assert not world.person_busy()
    for _ in range(25):  # it stays where it was put
        world.advance()
    assert offset(world, "base", "place_box") <= 0.01 and world.on_place("base", "place_box")
    assert upright(world, "base") and at_rest(world, "base")
    assert world.part_pos("base")[2] == pytest.approx(0.01 + world.rest_height("base"), abs=2e-3)
    assert carried_above > 0.1  # lifted over the box walls (z = 0.05)
    assert np.linalg.norm(world.person_hand_pos() - world.site_pos("person_rest")) < 0.01


def test_a_handover_after_the_persons_placing_still_works():
    world = MujocoWorld("box_assembly", physics="kinematic")
    result, _ = run_box(
        "  sequence:\n    - person_place: {part: base, place: place_box}\n"
        "    - pick: {part: heater}\n    - handover: {part: heater}\n",
        world,
    )
    assert result.ok, result.episodes[0].outcomes
    assert world.in_person_hand("heater") and world.on_place("base", "place_box")
