"""The skills, checked physically in MuJoCo: where the part is, where the arm is, what was measured."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.orchestrator import load_tree, load_tree_text, run
from hrc.scenes.world import MujocoWorld

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def world():
    return MujocoWorld("workcell_demo")


def run_tree(text: str, world, **kwargs):
    result = run(load_tree_text("version: 1\nscene: workcell_demo\n" + text), world=world, **kwargs)
    # no joint ever leaves its position range, in any test episode
    assert world.min_limit_margin >= 0.0, world.min_limit_margin
    return result


def skills_of(result, type_name: str) -> list[dict]:
    return [s for s in result.episodes[0].record.get("skills", []) if s["type"] == type_name]


def test_pick_lifts_the_part_at_least_10_cm_and_holds_it(world):
    z0 = world.part_pos("block_red")[2]
    result = run_tree("root:\n  pick: {part: block_red}\n", world)
    assert result.ok, result.episodes[0].outcomes
    assert world.in_gripper("block_red")
    assert world.part_pos("block_red")[2] - z0 >= 0.10
    assert skills_of(result, "pick")[0]["lift_m"] >= 0.10


def test_the_main_job_hands_the_part_into_the_persons_hand(world):
    result = run(load_tree("pick_and_handover"), world=world)
    episode = result.episodes[0]
    assert result.ok, (episode.outcomes, episode.error)
    assert world.in_person_hand("block_red") and not world.in_gripper("block_red")
    hand = world.body_pose("person_hand")[0]
    assert np.linalg.norm(world.part_pos("block_red") - hand) < 0.08
    (handover,) = skills_of(result, "handover")
    assert handover["outcome"] == "SUCCESS" and handover["right_part"] is True
    assert handover["peak_tool_speed"] > 0 and handover["waited_s"] > 0
    assert 0 <= handover["release_distance_m"] < 0.05
    assert episode.blackboard["experience"]["drop_off_distance"] == "middle"
    assert world.min_limit_margin >= 0.0


def test_place_puts_the_part_within_1_cm_of_its_place(world):
    result = run_tree(
        "root:\n  sequence:\n    - pick: {part: block_green}\n"
        "    - place: {part: block_green, place: place_a}\n",
        world,
    )
    assert result.ok, result.episodes[0].outcomes
    assert world.on_place("block_green", "place_a", tolerance=0.01)
    assert skills_of(result, "place")[0]["place_error_m"] <= 0.01


def test_place_start_puts_the_part_back_where_it_was(world):
    result = run_tree(
        "root:\n  sequence:\n    - pick: {part: block_green}\n"
        "    - place: {part: block_green, place: place_a}\n"
        "    - pick: {part: block_green}\n    - place: {part: block_green, place: start}\n",
        world,
    )
    assert result.ok, result.episodes[0].outcomes
    back = world.part_pos("block_green")
    assert np.linalg.norm(back[:2] - world.start_pos("block_green")[:2]) <= 0.01
    assert skills_of(result, "place")[1]["place"] == "start"


def test_point_ray_passes_within_2_cm_of_the_target(world):
    for style in ("certain", "uncertain"):
        result = run_tree(f"root:\n  point: {{target: block_blue, style: {style}}}\n", world)
        assert result.ok
        (point,) = skills_of(result, "point")
        assert point["ray_miss_m"] <= 0.02
    uncertain = skills_of(result, "point")[0]["duration_s"]
    certain = skills_of(run_tree("root:\n  point: {target: block_blue}\n", world), "point")[0]["duration_s"]
    assert uncertain > certain  # the hesitation shows


def test_a_pointing_gesture_lasts_its_gesture_s_and_the_pose_is_held_its_hold_s(world):
    fast = skills_of(run_tree("root:\n  point: {target: block_blue, hold_s: 0.5}\n", world), "point")[0]
    assert 0.2 < fast["gesture_s"] < 4.0
    slow = skills_of(
        run_tree("root:\n  point: {target: block_blue, gesture_s: 5.0, hold_s: 0.5}\n", world), "point"
    )[0]
    assert slow["gesture_s"] == pytest.approx(5.0, abs=0.05)  # the motion, at the control period
    assert slow["duration_s"] == pytest.approx(slow["gesture_s"] + 0.5, abs=0.05)
    assert slow["ray_miss_m"] <= 0.02


def test_gaze_points_the_head_within_3_degrees(world):
    from hrc.skills.gaze import gaze_error_deg

    for target in ("block_red", "person_hand", "place_b"):
        result = run_tree(f"root:\n  gaze: {{target: {target}}}\n", world)
        assert result.ok
        assert (
            gaze_error_deg(
                world, world.frame(target)[0] if target != "block_red" else world.grasp_point(target)
            )
            <= 3.0
        )


def test_failure_reasons(world):
    # a literal unknown part is refused before the run (test_scene_check.py); one known only at
    # run time, through a key, fails the skill with its reason
    by_key = 'version: 1\nscene: workcell_demo\nroot:\n  pick: {part: "{p}"}\n'
    result = run(
        load_tree_text(by_key, blackboard_keys=["p"]),
        world=world,
        blackboard={"p": "no_such_part"},
    )
    assert result.episodes[0].outcomes["pick"]["reasons"] == {"object_missing": 1}
    result = run_tree("root:\n  move_to: {target: place_a, offset: [2.0, 0, 0]}\n", world)
    assert result.episodes[0].outcomes["move_to"]["reasons"] == {"unreachable": 1}
    result = run_tree("root:\n  place: {part: block_red, place: place_b}\n", world)  # nothing held
    assert result.episodes[0].outcomes["place"]["reasons"] == {"object_missing": 1}
    result = run_tree(
        "root:\n  sequence:\n    - pick: {part: block_red}\n"
        "    - handover: {part: block_red, max_wait_s: 0.2}\n",
        world,
    )
    assert result.episodes[0].outcomes["handover"]["reasons"] == {"timeout": 1}


def test_a_halted_skill_brakes_within_its_limits(world):
    result = run_tree(
        "root:\n  timeout:\n    seconds: 0.6\n    child: {move_to: {target: place_b, speed: 1.0}}\n", world
    )
    (move,) = skills_of(result, "move_to")
    assert move["outcome"] == "HALTED" and "braked_at_s" in move
    brake = world.trajectory
    limits = world.robot.limits
    dt = 0.001
    samples = [brake.sample(t) for t in np.arange(0.0, brake.duration + dt, dt)]
    qd = np.array([s[1] for s in samples])
    qdd = np.array([s[2] for s in samples])
    assert np.all(np.abs(qdd) <= limits.acceleration * 1.001)
    jerk = np.diff(qdd, axis=0) / dt
    assert np.all(np.abs(jerk) <= limits.jerk * 1.01)
    assert np.allclose(qd[-1], 0.0, atol=1e-6)
    # the brake starts from the commanded state: no jump in the commanded velocity
    assert np.linalg.norm(qd[0]) > 0.05


def test_kinematic_mode_runs_the_same_tree(tmp_path):
    world = MujocoWorld("workcell_demo", physics="kinematic")
    result = run(load_tree("pick_and_handover"), world=world)
    assert result.ok, result.episodes[0].outcomes
    assert world.in_person_hand("block_red")
    assert world.min_limit_margin >= 0.0


def nudge_registry():
    from hrc.orchestrator import Input, Node, Registry, Status

    class NudgePart(Node):
        """Move a part by ``offset`` (m) once, ``at`` simulated seconds after it starts."""

        type_name = "nudge_part"
        ports = (Input("part", str), Input("offset", list), Input("at", float, 0.0))

        def initialise(self):
            self.due = self.now + self.input("at")

        def update(self):
            if self.now < self.due - 1e-9:
                return Status.RUNNING
            world, part = self.world, self.input("part")
            adr = world.scene.part_qpos[part]
            world.data.qpos[adr : adr + 3] += self.input("offset")
            dof = world.model.jnt_dofadr[world.model.body_jntadr[world.scene.part_bodies[part]]]
            world.data.qvel[dof : dof + 6] = 0
            return Status.SUCCESS

    registry = Registry.default().copy()
    registry.register(NudgePart)
    return registry


def run_with_nudge(text: str, world):
    registry = nudge_registry()
    tree = load_tree_text("version: 1\nscene: workcell_demo\n" + text, registry=registry)
    return run(tree, world=world, registry=registry)


def test_grasp_missed_when_the_part_moved_away_during_the_approach(world):
    result = run_with_nudge(
        "root:\n  parallel:\n    - pick: {part: block_red}\n"
        "    - nudge_part: {part: block_red, offset: [0.0, 0.15, 0.0], at: 1.0}\n",
        world,
    )
    assert result.episodes[0].outcomes["pick"]["reasons"] == {"grasp_missed": 1}


def test_grasp_lost_when_the_part_is_pulled_out_while_carrying(world):
    result = run_with_nudge(
        "root:\n  sequence:\n    - pick: {part: block_red}\n    - parallel:\n"
        "        - move_to: {target: place_b, offset: [0, 0, 0.2]}\n"
        "        - nudge_part: {part: block_red, offset: [0.0, 0.2, 0.0], at: 0.2}\n",
        world,
    )
    assert result.episodes[0].outcomes["move_to"]["reasons"] == {"grasp_lost": 1}


def test_collision_with_the_table_stops_the_arm(world):
    result = run_tree("root:\n  move_to: {target: place_a, offset: [0, 0, 0.02]}\n", world)
    assert result.ok  # just above the table is fine
    result = run_tree("root:\n  move_to: {target: place_a, offset: [0, 0, -0.03]}\n", world)
    assert result.episodes[0].outcomes["move_to"]["reasons"] == {"collision": 1}


def test_the_readme_example():
    world = MujocoWorld("workcell_demo")
    result = run(load_tree("pick_and_handover"), world=world, seed=1)
    assert result.ok and world.in_person_hand("block_red")
    handover = next(s for s in result.episodes[0].record["skills"] if s["type"] == "handover")
    assert handover["right_part"] and handover["peak_tool_speed"] < 1.0


def test_run_opens_the_trees_scene_by_itself():
    result = run(load_tree("pick_and_handover"))
    assert result.ok and result.world["world"] == "MujocoWorld" and result.world["scene"] == "workcell_demo"


@pytest.mark.parametrize("distance", ["close", "middle", "far"])
def test_handover_at_every_drop_off_distance(world, distance):
    result = run_tree(
        f"root:\n  sequence:\n    - pick: {{part: block_blue}}\n"
        f"    - handover: {{part: block_blue, drop_off_distance: {distance}}}\n",
        world,
    )
    assert result.ok, result.episodes[0].outcomes
    assert world.in_person_hand("block_blue")
    (handover,) = skills_of(result, "handover")
    assert handover["drop_off_distance"] == distance


def test_a_skill_after_a_halted_one_starts_from_rest_and_each_run_is_recorded_once(world):
    result = run_tree(
        "root:\n  sequence:\n    - force_success:\n        child:\n          timeout:\n"
        "            seconds: 0.4\n            child: {move_to: {target: place_b, speed: 1.0}}\n"
        "    - go_home\n",
        world,
    )
    assert result.ok
    types = [(s["type"], s["outcome"]) for s in result.episodes[0].record["skills"]]
    assert types == [("move_to", "HALTED"), ("go_home", "SUCCESS")]


def test_pick_when_the_gripper_is_full(world):
    result = run_tree(
        "root:\n  sequence:\n    - pick: {part: block_red}\n    - pick: {part: block_red}\n"
        "    - pick: {part: block_green}\n",
        world,
    )
    outcomes = result.episodes[0].outcomes["pick"]
    assert outcomes["SUCCESS"] == 2 and outcomes["reasons"] == {"gripper_full": 1}
