"""Choosing the robot from the command line: ``hrc validate`` says which robot a tree's scene
runs, ``hrc run --robot NAME`` puts another robot in the scene's robot slot, and a robot that
does not exist or does not fit the scene is refused with exit code 2 and a message, no traceback."""

from __future__ import annotations

import json

from cli_run import hrc


def test_validate_names_the_robot_of_each_trees_scene(capsys):
    code, out, err = hrc(capsys, "validate", "trees/jenga_tower.yaml", "trees/pointing_sequence.yaml")
    assert code == 0, err
    assert "trees/jenga_tower.yaml: ok (" in out and "scene jenga, robot xarm7)" in out
    assert "scene coloured_balls, robot icub)" in out


def test_run_with_another_robot_in_the_slot(capsys, tmp_path):
    report = tmp_path / "r.json"
    code, out, err = hrc(
        capsys, "run", "trees/pick_and_handover.yaml", "--robot", "xarm7", "--physics", "kinematic",
        "--report", str(report),
    )  # fmt: skip
    assert code == 0, err
    assert "1/1 episodes succeeded" in out
    assert json.loads(report.read_text())["world"]["robot"] == "xarm7"


def test_an_unknown_robot_is_refused_with_the_shipped_ones(capsys):
    code, _, err = hrc(capsys, "run", "trees/pick_and_handover.yaml", "--robot", "nosuch")
    assert code == 2 and "Traceback" not in err
    assert "no robot 'nosuch'; shipped robots: icub, panda, panda_dh, ur10, xarm7" in err


def test_a_robot_that_brings_a_head_does_not_fit_a_scene_with_one(capsys):
    code, _, err = hrc(capsys, "run", "trees/pick_and_handover.yaml", "--robot", "icub")
    assert code == 2 and "Traceback" not in err
    assert "robot 'icub' does not fit this scene: repeated name 'head_pan'" in err
    assert "goes in a scene without common/head.xml" in err


def test_robot_needs_a_scene(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text("version: 1\nroot: {always_success: {}}\n")
    code, _, err = hrc(capsys, "run", str(tree), "--robot", "panda")
    assert code == 2 and "--robot needs a scene" in err
