"""Tool orientations for any approach axis of a robot's tool frame."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.skills.poses import closing_yaw, looking_along, ray_miss, top_down


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_orientations_put_the_approach_on_the_spec_axis(axis):
    down = top_down(0.3, axis)
    assert np.allclose(down[:, axis], [0.0, 0.0, -1.0])
    assert np.isclose(np.linalg.det(down), 1.0) and np.allclose(down.T @ down, np.eye(3))
    # the fingers close along the horizontal direction 0.3 rad, whatever the axis
    assert np.allclose(down[:, (axis + 2) % 3], [np.cos(0.3), np.sin(0.3), 0.0])
    direction = np.array([0.3, -0.2, -0.5])
    along = looking_along(direction, axis)
    assert np.allclose(along[:, axis], direction / np.linalg.norm(direction))
    assert np.isclose(np.linalg.det(along), 1.0)


def test_closing_yaw_turns_the_wrist_the_least():
    part = np.eye(3)  # the part's y axis along the world's y: yaw pi/2 or -pi/2
    assert np.isclose(closing_yaw(part, top_down(1.4)), np.pi / 2)
    assert np.isclose(closing_yaw(part, top_down(-1.4)) % (2 * np.pi), 3 * np.pi / 2)


def test_ray_miss_by_hand():
    # a ray along x from the origin passes 0.05 m from a point at (1, 0.05, 0)
    assert np.isclose(ray_miss(np.zeros(3), np.array([2.0, 0.0, 0.0]), np.array([1.0, 0.05, 0.0])), 0.05)
