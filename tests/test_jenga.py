"""The Jenga tower of MRLC (paper 004) in MuJoCo: the robot's skills for Table 2's six intentions
and the person's own share (Sec. 3.6), checked physically — where each block ends up, what the
gripper and the person's hand hold, whether the tower stands, how the arm stops."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from hrc.errors import TreeError
from hrc.orchestrator import Node, Registry, Status, load_tree_text, run
from hrc.orchestrator.treefile import load_tree
from hrc.scenes.world import MujocoWorld
from hrc.skills.motion import planner_for
from hrc.skills.tower import TowerLayout, in_slot, part_yaw, tower_blocks, yaw_error

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

#: Table 2's six intentions, each a branch of real skills (what a Jenga tree's `choose` picks from).
INTENTIONS = """
subtrees:
  stop_now:                                      # 1: the robot stops immediately
    root: {stop: {hold_s: 0.2}}
  give_block:                                    # 2: the robot takes a block and gives it to the user
    root:
      sequence:
        - tower_state: {next_block: block}
        - pick: {part: "{block}"}
        - handover: {part: "{block}"}
  pick_block:                                    # 3: the robot actively picks up a block
    root:
      sequence:
        - tower_state: {next_block: block}
        - pick: {part: "{block}"}
  take_from_user:                                # 4: the robot takes the block from the user
    root: {receive: {holding: block}}
  put_aside:                                     # 5: put aside the block the robot holds
    root:
      sequence:
        - tower_state: {gripper_holds: block}
        - place: {part: "{block}", place: place_aside}
  put_on_tower:                                  # 6: put the block the robot holds on the tower
    ports: {slot: {direction: out}}
    root:
      sequence:
        - tower_state: {gripper_holds: block}
        - stack: {part: "{block}", placed_slot: slot}
"""


def jenga_registry() -> Registry:
    from hrc.orchestrator import Input

    class Kick(Node):
        """Start a fast arm motion and succeed at once, leaving the arm moving (no brake)."""

        type_name = "kick"

        def update(self):
            world = self.context.world
            goal = world.robot.home + np.array([0.9, 0.3, -0.6, 0.5, 0.8, -0.4, 0.9])
            world.follow(planner_for(world.robot).to_joints(world.reference_state()[0], goal, 1.0).trajectory)
            return Status.SUCCESS

    class Shove(Node):
        """Push a part with a force (N) for ``duration_s``, ``at`` seconds after it starts (dynamics)."""

        type_name = "shove"
        ports = (Input("part", str), Input("force", list), Input("at", float), Input("duration_s", float))

        def initialise(self):
            self.due = self.now + self.input("at")

        def update(self):
            world = self.context.world
            body = world.scene.part_bodies[self.input("part")]
            if self.now < self.due - 1e-9:
                return Status.RUNNING
            if self.now < self.due + self.input("duration_s") - 1e-9:
                world.data.xfrc_applied[body, :3] = self.input("force")
                return Status.RUNNING
            world.data.xfrc_applied[body] = 0.0
            return Status.SUCCESS

    class TurnInHand(Node):
        """Turn the part the person holds a quarter turn about its y axis in their palm, as a knock
        would (the hand's weld takes the new pose), and succeed once it has turned."""

        type_name = "turn_in_hand"
        ports = (Input("part", str),)

        def initialise(self):
            world, part = self.context.world, self.input("part")
            hand = world.lookups.body_pose("person_hand")
            rel = np.linalg.inv(_matrix(*hand)) @ world.lookups.part_matrix(part)
            quarter = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # about y
            rel[:3, :3] = rel[:3, :3] @ quarter
            world.hand.physics.hand_grasps(part, rel)
            self.due = self.now + 0.3

        def update(self):
            return Status.RUNNING if self.now < self.due - 1e-9 else Status.SUCCESS

    registry = Registry.default().copy()
    registry.register(Kick)
    registry.register(Shove)
    registry.register(TurnInHand)
    return registry


def _matrix(pos, rot):
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rot, pos
    return out


REGISTRY = jenga_registry()


def run_tree(world: MujocoWorld, root: str, subtrees: str = INTENTIONS):
    text = f"version: 1\nscene: jenga\n{subtrees}\nroot:\n{root}"
    result = run(load_tree_text(text, registry=REGISTRY), world=world, registry=REGISTRY)
    assert world.min_limit_margin >= 0.0, world.min_limit_margin  # no joint ever left its range
    return result, result.episodes[0]


def skills_of(episode, type_name: str) -> list[dict]:
    return [s for s in episode.record.get("skills", []) if s["type"] == type_name]


@pytest.fixture(scope="module")
def dynamic():
    return MujocoWorld("jenga", physics="dynamic")


@pytest.fixture(scope="module")
def kinematic():
    return MujocoWorld("jenga", physics="kinematic")


def assert_in_slot(world: MujocoWorld, block: str, n: int, tolerance: float = 0.005) -> None:
    centre, yaw = TowerLayout(world.site_pos("place_tower")).slot(n)
    pos = world.part_pos(block)
    assert np.linalg.norm(pos[:2] - centre[:2]) <= tolerance, (block, pos, centre)
    assert abs(pos[2] - centre[2]) <= 0.003, (block, pos, centre)  # resting on the layer below
    assert yaw_error(part_yaw(world, block), yaw) <= math.radians(5.0), block
    assert not world.in_gripper(block) and not world.in_person_hand(block)


# -- the layout ------------------------------------------------------------------------------------
def test_the_layout_is_a_standard_jenga_tower():
    layout = TowerLayout(np.array([0.5, -0.2, 0.0]))
    layer0 = [layout.slot(n) for n in range(3)]
    layer1 = [layout.slot(n) for n in range(3, 6)]
    # three blocks side by side, across their length, 1.5 cm layers, each turned 90° from the one below
    assert [round(c[1], 4) for c, _ in layer0] == [-0.2, -0.226, -0.174]
    assert {round(c[0], 4) for c, _ in layer0} == {0.5} and {y for _, y in layer0} == {0.0}
    assert [round(c[0], 4) for c, _ in layer1] == [0.5, 0.526, 0.474]
    assert {y for _, y in layer1} == {math.pi / 2}
    assert [round(c[2], 4) for c, _ in layer0 + layer1] == [0.0075] * 3 + [0.0225] * 3
    assert layout.slot(6)[1] == 0.0 and round(layout.slot(6)[0][2], 4) == 0.0375


# -- intention 6: building the tower -----------------------------------------------------------
def test_stacked_blocks_stand_in_a_jenga_layout_with_physics(dynamic):
    root = "  sequence:\n" + "".join(
        f"    - pick: {{part: jenga_{i}}}\n    - put_on_tower: {{}}\n" for i in (1, 2, 3, 4)
    )
    root += "    - tower_state: {on_tower: tower, next_slot: next, pile: pile}\n"
    result, episode = run_tree(dynamic, root)
    assert result.ok, (episode.outcomes, episode.error)
    for n, block in enumerate(["jenga_1", "jenga_2", "jenga_3", "jenga_4"]):
        assert_in_slot(dynamic, block, n)
    stacks = skills_of(episode, "stack")
    assert [s["slot"] for s in stacks] == [0, 1, 2, 3]  # read from the scene each time
    assert max(s["place_error_m"] for s in stacks) <= 0.003
    assert max(s["tower_moved_m"] for s in stacks) <= 0.002  # the blocks below stayed put
    board = episode.blackboard
    assert board["tower"] == ["jenga_1", "jenga_2", "jenga_3", "jenga_4"] and board["next"] == 4
    assert board["pile"] == [f"jenga_{i}" for i in range(5, 13)]


def test_the_twelve_blocks_make_a_four_layer_tower(kinematic):
    blocks = [f"jenga_{i}" for i in range(1, 13)]
    root = "  sequence:\n" + "".join(
        f"    - pick: {{part: {b}}}\n    - stack: {{part: {b}}}\n" for b in blocks
    )
    root += "    - tower_state: {on_tower: tower, next_slot: next, pile: pile, next_block: block}\n"
    result, episode = run_tree(kinematic, root)
    assert result.ok, (episode.outcomes, episode.error)
    for n, block in enumerate(blocks):
        assert_in_slot(kinematic, block, n, tolerance=0.001)
    board = episode.blackboard
    assert board["tower"] == blocks and board["next"] == 12 and board["pile"] == [] and board["block"] is None
    assert kinematic.part_pos("jenga_12")[2] == pytest.approx(3.5 * 0.015 + 0.002, abs=1e-4)


def test_a_tower_shoved_while_a_block_is_stacked_fails_tower_knocked_with_physics(dynamic):
    # half a newton for 40 ms against the tower's first block while the arm brings the second
    _, episode = run_tree(
        dynamic,
        "  sequence:\n    - pick: {part: jenga_1}\n    - stack: {part: jenga_1}\n"
        "    - pick: {part: jenga_2}\n    - parallel:\n        - stack: {part: jenga_2}\n"
        "        - shove: {part: jenga_1, force: [0.0, -0.5, 0.0], at: 0.5, duration_s: 0.04}\n",
    )
    (_, second) = skills_of(episode, "stack")
    assert second["reason"] == "tower_knocked", second
    assert "moved jenga_1 of the tower" in second["message"] and second["tower_moved_m"] > 0.005


def test_a_block_stacked_over_an_empty_layer_falls_misplaced_with_physics(dynamic):
    _, episode = run_tree(
        dynamic, "  sequence:\n    - pick: {part: jenga_5}\n    - stack: {part: jenga_5, slot: 3}\n"
    )
    (stack,) = skills_of(episode, "stack")
    assert stack["reason"] == "misplaced" and "from slot 3 of the tower" in stack["message"]
    assert dynamic.part_pos("jenga_5")[2] < 0.012  # it fell onto the table


def test_a_block_the_person_puts_over_an_empty_layer_falls_misplaced_with_physics(dynamic):
    _, episode = run_tree(dynamic, "  person_stack: {part: jenga_4, slot: 3}\n")
    assert episode.outcomes["person_stack"]["reasons"] == {"misplaced": 1}
    assert dynamic.part_pos("jenga_4")[2] < 0.012 and not dynamic.in_person_hand("jenga_4")


def test_a_block_turned_on_its_edge_in_the_hand_goes_down_flat_and_one_on_its_edge_is_in_no_slot(dynamic):
    _, episode = run_tree(
        dynamic,
        "  sequence:\n    - person_fetch: {part: jenga_1}\n    - turn_in_hand: {part: jenga_1}\n"
        "    - tower_state: {person_holds: held}\n    - person_stack: {part: jenga_1, slot: 0}\n"
        "    - tower_state: {next_slot: next}\n",
    )
    assert episode.blackboard["held"] == "jenga_1"
    assert episode.outcomes["person_stack"]["SUCCESS"] == 1, episode.outcomes
    assert_in_slot(dynamic, "jenga_1", 0)
    assert abs(dynamic.body_pose("jenga_1")[1][2, 2]) > math.cos(math.radians(3.0))  # flat
    assert episode.blackboard["next"] == 1
    # the same block on its edge, where it stood in the slot: 5 mm higher, and in no slot
    layout = TowerLayout(dynamic.site_pos("place_tower"))
    centre, _ = layout.slot(0)
    body = dynamic.scene.part_bodies["jenga_1"]
    adr = dynamic.model.jnt_qposadr[dynamic.model.body_jntadr[body]]
    rot = dynamic.body_pose("jenga_1")[1] @ np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rot.ravel())
    dynamic.data.qpos[adr : adr + 7] = [*centre[:2], centre[2] + 0.0049, *quat]
    mujoco.mj_forward(dynamic.model, dynamic.data)
    assert not in_slot(dynamic, layout, "jenga_1", 0)


@pytest.mark.parametrize(
    "root, reason, message",
    [
        ("    - stack: {part: jenga_1}\n", "object_missing", "'jenga_1' is not in the gripper"),
        (
            "    - pick: {part: jenga_1}\n    - stack: {part: jenga_1}\n"
            "    - pick: {part: jenga_2}\n    - stack: {part: jenga_2, slot: 0}\n",
            "misplaced",
            "slot 0 of the tower holds 'jenga_1'",
        ),
    ],
)
def test_stack_fails_with_a_clear_reason(kinematic, root, reason, message):
    _, episode = run_tree(kinematic, "  sequence:\n" + root)
    failed = [s for s in skills_of(episode, "stack") if s["outcome"] == "FAILURE"]
    assert failed[0]["reason"] == reason and message in failed[0]["message"], failed


def test_a_tower_or_slot_that_cannot_be_is_an_error_at_load_time():
    with pytest.raises(TreeError) as bad:
        load_tree_text(
            "version: 1\nscene: jenga\nroot:\n  sequence:\n    - stack: {part: jenga_1, tower: place_a}\n"
            "    - person_stack: {part: jenga_2, slot: -2}\n",
            registry=REGISTRY,
        )
    text = str(bad.value)
    assert "<string>:5:37: error: no place 'place_a' in scene 'jenga'" in text and "did you mean" in text
    assert "<string>:6:43: error: bad value integer -2 for port 'slot' of 'person_stack'" in text
    assert "expected a value >= -1" in text


# -- intention 4 and the person's share ---------------------------------------------------------
def test_the_person_holds_a_block_out_and_the_robot_takes_it_with_physics(dynamic):
    result, episode = run_tree(
        dynamic,
        "  sequence:\n    - person_fetch: {part: jenga_7}\n    - tower_state: {person_holds: offered}\n"
        "    - take_from_user: {}\n    - tower_state: {person_holds: after, gripper_holds: gripped}\n",
    )
    assert result.ok, (episode.outcomes, episode.error)
    board = episode.blackboard
    assert board["offered"] == "jenga_7" and board["after"] is None and board["gripped"] == "jenga_7"
    assert dynamic.in_gripper("jenga_7") and not dynamic.in_person_hand("jenga_7")
    # it was taken where the person held it out (the handover region) and lifted 10 cm
    assert np.linalg.norm(dynamic.part_pos("jenga_7")[:2] - dynamic.site_pos("handover_region")[:2]) < 0.02
    assert dynamic.part_pos("jenga_7")[2] > dynamic.site_pos("handover_region")[2] + 0.1
    assert np.linalg.norm(dynamic.person_hand_pos() - dynamic.site_pos("handover_region")) > 0.05


def test_the_person_holds_the_block_out_on_their_palm(kinematic):
    result, _episode = run_tree(kinematic, "  person_fetch: {part: jenga_7}\n")
    assert result.ok
    palm, block = kinematic.person_hand_pos(), kinematic.part_pos("jenga_7")
    np.testing.assert_allclose(palm, kinematic.site_pos("handover_region"), atol=1e-9)
    # level, on the hand's fingers (taken with the hand tipped 20°, it is held out tipped back)
    assert abs(kinematic.lookups.part_matrix("jenga_7")[2, 2]) > 0.9999
    in_hand = kinematic.hand.mocap_matrix().T @ (block - palm)
    assert 0.02 <= in_hand[2] <= 0.04 and np.linalg.norm(in_hand[:2]) <= 0.02
    assert kinematic.in_person_hand("jenga_7") and kinematic.person_holding_out() == "jenga_7"


def test_receive_fails_when_the_persons_hand_is_empty(kinematic):
    _, episode = run_tree(kinematic, "  take_from_user: {}\n")
    (receive,) = skills_of(episode, "receive")
    assert receive["reason"] == "object_missing" and receive["message"] == "the person's hand is empty"
    assert receive["duration_s"] == 0.0 and not any(kinematic.in_gripper(p) for p in kinematic.parts)


def test_robot_and_person_build_the_tower_together_with_physics(dynamic):
    # the person puts a block from the pile on the tower, then the one the robot handed them
    result, episode = run_tree(
        dynamic,
        "  sequence:\n    - person_stack: {part: jenga_10, placed_slot: first}\n"
        "    - give_block: {}\n    - person_stack: {part: jenga_1, placed_slot: second}\n"
        "    - pick_block: {}\n    - put_on_tower: {slot: slot}\n"
        "    - tower_state: {on_tower: tower, next_slot: next}\n",
    )
    assert result.ok, (episode.outcomes, episode.error)
    board = episode.blackboard
    assert (board["first"], board["second"], board["slot"]) == (0, 1, 2)
    assert board["tower"] == ["jenga_10", "jenga_1", "jenga_2"] and board["next"] == 3
    for n, block in enumerate(board["tower"]):
        assert_in_slot(dynamic, block, n)


# -- intention 1: stop ----------------------------------------------------------------------------
def test_stop_brakes_within_the_limits_and_holds_still_with_physics(dynamic):
    result, episode = run_tree(
        dynamic, "  sequence:\n    - kick\n    - wait: {seconds: 0.3}\n    - stop_now: {}\n"
    )
    assert result.ok
    (stop,) = skills_of(episode, "stop")
    assert stop["from_speed_rad_s"] > 0.5  # it stopped an arm in full motion
    brake, limits = dynamic.trajectory, dynamic.robot.limits
    dt = 0.001
    _q, qd, qdd = brake.sample_many(np.arange(0.0, brake.duration + dt, dt))
    assert np.all(np.abs(qd) <= limits.velocity * 1.001)
    assert np.all(np.abs(qdd) <= limits.acceleration * 1.001)
    assert np.all(np.abs(np.diff(qdd, axis=0) / dt) <= limits.jerk * 1.01)
    assert not qd[-1].any() and not qdd[-1].any()
    # the quickest stop: at full deceleration plus the jerk ramps, and the arm at rest after it
    bound = np.max(np.abs(qd[0]) / limits.acceleration + 3 * limits.acceleration / limits.jerk)
    assert 0.0 < stop["stop_s"] <= bound + 0.03, stop
    arm = dynamic.data.qvel[dynamic.scene.robot.arm_qvel]
    assert np.abs(arm).max() < 0.01, arm
    np.testing.assert_allclose(dynamic.robot_q(), brake.q_end, atol=2e-3)


def test_stop_after_a_halted_skill_carries_its_brake_to_rest(kinematic):
    # a choose switching to intention 1 halts the running branch: its skill brakes, stop holds
    root = (
        "  sequence:\n    - force_success:\n        child:\n          timeout:\n            seconds: 0.4\n"
        "            child: {move_to: {target: place_aside, speed: 1.0}}\n    - stop_now: {}\n"
    )
    result, episode = run_tree(kinematic, root)
    assert result.ok
    (move,) = skills_of(episode, "move_to")
    (stop,) = skills_of(episode, "stop")
    assert move["outcome"] == "HALTED" and move["braked_at_s"] == pytest.approx(0.4)
    assert stop["from_speed_rad_s"] > 0.3 and 0.0 < stop["stop_s"] < 0.3
    _, qd, qdd = kinematic.trajectory.sample(kinematic.trajectory.duration)
    assert not qd.any() and not qdd.any()


def test_stop_at_rest_only_holds(kinematic):
    result, episode = run_tree(kinematic, "  stop_now: {}\n")
    (stop,) = skills_of(episode, "stop")
    assert result.ok and stop["from_speed_rad_s"] == 0.0 and stop["stop_s"] == 0.0
    np.testing.assert_allclose(kinematic.robot_q(), kinematic.robot.home)


# -- Table 2: each intention's branch, and what it leaves in the world --------------------------
SETUP = {  # what the world is like when the intention comes (the rounds before it)
    1: "    - kick\n    - wait: {seconds: 0.3}\n",
    2: "",
    3: "",
    4: "    - person_fetch: {part: jenga_12}\n",
    5: "    - pick: {part: jenga_1}\n",
    6: "    - pick: {part: jenga_1}\n    - put_on_tower: {slot: first}\n    - pick: {part: jenga_2}\n",
}
BRANCHES = {
    1: "stop_now: {}",
    2: "give_block: {}",
    3: "pick_block: {}",
    4: "take_from_user: {}",
    5: "put_aside: {}",
    6: "put_on_tower: {slot: slot}",
}


@pytest.mark.parametrize("intention", sorted(BRANCHES))
def test_each_intention_of_table_2_does_what_it_says_with_physics(dynamic, intention):
    result, episode = run_tree(dynamic, f"  sequence:\n{SETUP[intention]}    - {BRANCHES[intention]}\n")
    assert result.ok, (episode.outcomes, episode.error)
    w = dynamic
    gripped = [p for p in w.parts if w.in_gripper(p)]
    in_hand = [p for p in w.parts if w.in_person_hand(p)]
    if intention == 1:  # stopped: at rest, nothing picked up
        assert np.abs(w.data.qvel[w.scene.robot.arm_qvel]).max() < 0.01 and gripped == in_hand == []
    elif intention == 2:  # the first block of the pile is in the person's hand
        assert in_hand == ["jenga_1"] and gripped == []
    elif intention == 3:  # it is in the gripper, lifted
        assert gripped == ["jenga_1"] and w.part_pos("jenga_1")[2] > 0.1
    elif intention == 4:  # the block the person held out is in the gripper, their hand empty
        assert gripped == ["jenga_12"] and in_hand == []
    elif intention == 5:  # the held block lies at place_aside
        assert gripped == [] and w.on_place("jenga_1", "place_aside", tolerance=0.01)
    else:  # on the tower beside the first, which still stands
        assert gripped == [] and episode.blackboard["slot"] == 1
        assert_in_slot(w, "jenga_1", 0)
        assert_in_slot(w, "jenga_2", 1)
    untouched = {1: 12, 2: 11, 3: 11, 4: 11, 5: 11, 6: 10}[intention]  # the rest of the pile stays put
    still = [p for p in w.parts if np.linalg.norm(w.part_pos(p) - w.start_pos(p)) < 1e-3]
    assert len(still) == untouched, still


def test_the_shipped_tree_builds_the_whole_tower_with_physics():
    """``hrc run jenga_tower`` as shipped (seed 0, dynamic physics): the untrained policy, the
    person fetching, stacking and handing blocks, the robot's skills — twelve blocks in their slots."""
    world = MujocoWorld("jenga", physics="dynamic")
    result = run(load_tree("jenga_tower"), world=world, seed=0)
    episode = result.episodes[0]
    assert result.ok, (episode.failure, episode.error)
    layout = TowerLayout(world.site_pos("place_tower"))
    assert sorted(tower_blocks(world, layout)) == list(range(12))  # every slot holds a block


def test_a_person_holding_a_block_out_keeps_their_hand_out_of_the_robots_way_until_it_comes_for_it():
    """While the robot picks and puts aside another block, the hand with the block held out goes
    back towards the person (never inside the robot); when the robot comes to take it, the hand
    holds it out where the robot takes it."""
    world = MujocoWorld("jenga", physics="kinematic")
    scratch, advance, seen = mujoco.MjData(world.model), world.advance, []

    def measured() -> None:
        advance()
        mujoco.mj_copyData(scratch, world.model, world.data)
        mujoco.mj_kinematics(world.model, scratch)
        held = [p for p in world.parts if world.in_person_hand(p) or world.in_gripper(p)]
        hand = world.data.mocap_pos[world.scene.person_mocap]
        clear = world.arm.clearance(scratch, held)[0]
        seen.append((world.time_s, clear, float(np.linalg.norm(hand - region))))

    region = world.site_pos("handover_region")
    world.advance = measured  # type: ignore[method-assign]
    result, episode = run_tree(
        world,
        "  sequence:\n    - person_fetch: {part: jenga_1}\n    - pick: {part: jenga_2}\n"
        "    - place: {part: jenga_2, place: place_aside}\n    - go_home: {}\n"
        "    - receive: {holding: got}\n",
    )
    assert result.ok, (episode.outcomes, episode.error)
    assert episode.blackboard["got"] == "jenga_1" and world.in_gripper("jenga_1")
    assert min(c for _, c, _ in seen) >= -0.0002  # the arm and hand never inside the robot
    pick = skills_of(episode, "pick")[0]
    during = [d for t, _, d in seen if pick["t_start"] + 0.5 <= t <= pick["t_start"] + pick["duration_s"]]
    assert min(during) > 0.1  # away from where they hold it out while the robot picks
    receive = skills_of(episode, "receive")[0]
    assert receive["waited_s"] < 2.0
