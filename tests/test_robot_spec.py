"""Robot specs: the shipped Panda loads; a broken spec names the file, the line and the bad value."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.scenes.robot import RobotSpecError, load_robot_spec


def test_the_panda_spec():
    spec = load_robot_spec("panda")
    assert spec.arm_joints == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert spec.tool_site == "tool" and spec.approach_axis == 2
    assert spec.limits.velocity.tolist() == [2.175] * 4 + [2.61] * 3
    assert spec.limits.jerk[1] == 3750 and spec.limits.torque[4] == 12
    assert spec.mjcf_path.is_file() and spec.urdf_path is not None and spec.urdf_path.name == "panda.urdf"


def test_a_hand_written_robot_spec_names_its_mjcf():
    spec = load_robot_spec("panda_dh")
    assert spec.arm_joints == tuple(f"joint{i}" for i in range(1, 8))
    assert spec.mjcf_path.name == "panda_dh.xml" and spec.urdf_path is None


def test_speed_scaling_makes_motions_proportionally_slower():
    limits = load_robot_spec("panda").limits.scaled(0.5)
    base = load_robot_spec("panda").limits
    assert np.allclose(limits.velocity, base.velocity * 0.5)
    assert np.allclose(limits.acceleration, base.acceleration * 0.25)
    assert np.allclose(limits.jerk, base.jerk * 0.125)


def test_a_broken_spec_lists_every_problem(tmp_path):
    good = load_robot_spec("panda_dh").file.read_text()
    broken = good.replace(
        "velocity: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]", "velocity: [2.175, 2.175]"
    )
    broken = broken.replace("mjcf: panda_dh.xml", "mjcf: nowhere.xml").replace(
        "approach_axis: z", "approach_axis: w"
    )
    path = tmp_path / "robot.yaml"
    path.write_text(broken)
    with pytest.raises(RobotSpecError) as info:
        load_robot_spec(path)
    text = str(info.value)
    assert f"{path}:4:7: error: MJCF file 'nowhere.xml' not found" in text
    assert "'velocity' must be a list of 7 positive numbers, got [2.175, 2.175]" in text
    assert "approach_axis must be x, y or z, got 'w'" in text


def test_the_motion_stack_reads_a_spec_file_by_path_and_shares_one_planner_per_robot(tmp_path):
    from hrc.skills.motion import planner_for, read_robot_spec

    spec = load_robot_spec("panda")
    again = read_robot_spec(spec.file)
    assert again.identity() == spec.identity() and planner_for(again) is planner_for(spec)
    path = tmp_path / "bad.yaml"
    path.write_text("name: [unclosed\n")
    with pytest.raises(RobotSpecError, match=rf"{path}:2:1: error: YAML syntax error"):
        read_robot_spec(path)
