"""Building a robot's MJCF from a URDF (hrc.skills.motion.robot_build) and converting COLLADA
meshes (hrc.skills.motion.meshes), on small files written here: what the build keeps, adds and
refuses, and that the cache is used and never half-written."""

from __future__ import annotations

import math
import struct
from pathlib import Path

import mujoco
import numpy as np
import pytest

from hrc.errors import RobotSpecError
from hrc.skills.motion import read_robot_spec
from hrc.skills.motion.meshes import convert_collada
from hrc.skills.motion.robot_build import RobotBuildError, RobotDescription, build_robot_mjcf

#: A two-material COLLADA triangle pair (a 1 cm square), y up, with a node transform moving it 1 m in x.
DAE = """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Y_UP</up_axis></asset>
  <library_effects>
    <effect id="red-fx"><profile_COMMON><technique sid="common"><phong>
      <diffuse><color sid="diffuse">1 0 0 1</color></diffuse></phong></technique></profile_COMMON></effect>
    <effect id="blue-fx"><profile_COMMON><technique sid="common"><phong>
      <diffuse><color sid="diffuse">0 0 1 1</color></diffuse></phong></technique></profile_COMMON></effect>
  </library_effects>
  <library_materials>
    <material id="red" name="red"><instance_effect url="#red-fx"/></material>
    <material id="blue" name="blue"><instance_effect url="#blue-fx"/></material>
  </library_materials>
  <library_geometries>
    <geometry id="g" name="g"><mesh>
      <source id="g-pos">
        <float_array id="g-pos-a" count="15">0 0 0 0.01 0 0 0.01 0.01 0 0 0.01 0 0 0 0.01</float_array>
        <technique_common><accessor source="#g-pos-a" count="5" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="g-v"><input semantic="POSITION" source="#g-pos"/></vertices>
      <triangles material="red" count="4"><input semantic="VERTEX" source="#g-v" offset="0"/>
        <p>0 1 2 0 2 3 0 1 4 1 2 4</p></triangles>
      <triangles material="blue" count="4"><input semantic="VERTEX" source="#g-v" offset="0"/>
        <p>0 3 4 2 3 4 0 2 4 1 3 4</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <matrix>1 0 0 1 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
    <instance_geometry url="#g"><bind_material><technique_common>
      <instance_material symbol="red" target="#red"/><instance_material symbol="blue" target="#blue"/>
    </technique_common></bind_material></instance_geometry>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"""

#: A two-link arm: a base, one revolute joint turned by rpy (0, 0, pi/3), a massless frame link.
URDF = """<?xml version="1.0"?>
<robot name="tiny">
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><mesh filename="package://tiny/meshes/part.dae"/></geometry></visual>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.0471975511965976"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/><dynamics damping="5" friction="1"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0.1 0 0" rpy="0 0.3 0"/><mass value="0.5"/>
      <inertia ixx="0.001" iyy="0.002" izz="0.0025" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.02 0.02"/></geometry></collision>
  </link>
  <joint name="flange_fixed" type="fixed">
    <parent link="arm"/><child link="flange"/><origin xyz="0.2 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
"""

ADDITIONS = """<mujoco>
  <worldbody>
    <attach body="flange"><site name="tool" pos="0.01 0 0"/></attach>
    <edit joint="j1" range="-1 1"/>
  </worldbody>
  <actuator>
    <position name="a1" joint="j1" kp="100" kv="10" ctrlrange="-1 1" forcerange="-10 10"/>
  </actuator>
</mujoco>
"""


@pytest.fixture
def package(tmp_path, monkeypatch):
    """A package 'tiny' in a share folder of its own (HRC_ROBOT_DATA), and a fresh cache."""
    share = tmp_path / "share"
    (share / "tiny" / "meshes").mkdir(parents=True)
    (share / "tiny" / "robot.urdf").write_text(URDF)
    (share / "tiny" / "meshes" / "part.dae").write_text(DAE)
    (tmp_path / "additions.xml").write_text(ADDITIONS)
    monkeypatch.setenv("HRC_ROBOT_DATA", str(share))
    monkeypatch.setenv("HRC_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr("hrc.skills.motion.robot_build.package_version", lambda name: "0")
    return tmp_path


def _stl_triangles(path: Path) -> int:
    data = path.read_bytes()
    return struct.unpack("<I", data[80:84])[0]


def _stl_vertices(path: Path) -> np.ndarray:
    """The vertices of a binary STL file, as written (MuJoCo would recentre them)."""
    records = np.frombuffer(
        path.read_bytes()[84:], dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]
    )
    return records["v"].reshape(-1, 3).astype(float)


def test_a_collada_mesh_becomes_one_stl_per_colour_turned_z_up(tmp_path):
    source = tmp_path / "part.dae"
    source.write_text(DAE)
    parts = convert_collada(source, tmp_path, "part")
    assert sorted(p.rgba for p in parts) == [(0.0, 0.0, 1.0, 1.0), (1.0, 0.0, 0.0, 1.0)]
    for part in parts:
        assert _stl_triangles(part.file) == 4
        vertices = _stl_vertices(part.file)
        # the node's 1 m in x, then y up turned to z up: the file's y is z here, its z is -y
        assert vertices[:, 0].min() == pytest.approx(1.0, abs=1e-6)
        assert vertices[:, 2].max() == pytest.approx(0.01, abs=1e-6)  # the file's y extent
        assert vertices[:, 1].min() == pytest.approx(-0.01, abs=1e-6)  # the file's z extent
    merged = convert_collada(source, tmp_path, "col", merge=True)
    assert len(merged) == 1 and _stl_triangles(merged[0].file) == 8


def test_a_urdf_is_built_into_a_workcell_robot(package):
    description = RobotDescription(
        urdf="tiny/robot.urdf", additions=package / "additions.xml", home=(("j1", 0.5),), armature=0.05
    )
    path = build_robot_mjcf(description, "tiny")
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    arm = model.body("arm").id
    assert model.body_gravcomp[arm] == 1.0 and model.body_gravcomp[model.body("base").id] == 0.0
    j1 = model.joint("j1").id
    np.testing.assert_allclose(model.jnt_range[j1], [-1, 1])  # the edit
    assert model.dof_armature[j1] == pytest.approx(0.05)
    assert model.dof_damping[j1] == 0.0 and model.dof_frictionloss[j1] == 0.0  # the URDF's gone
    assert model.actuator("a1").trnid[0] == j1
    np.testing.assert_allclose(model.key("home").qpos, [0.5])
    # the joint's rpy written in full precision: the arm's frame turned by exactly pi/3
    mujoco.mj_kinematics(model, data)
    angle = math.atan2(data.xmat[arm][3], data.xmat[arm][0])
    assert angle == pytest.approx(math.pi / 3, abs=1e-12)
    # the tool site the additions attached, at the flange's end
    reach = 0.2 + 0.01  # the flange 0.2 m along the arm, the tool 1 cm beyond
    expected = [reach * math.cos(math.pi / 3), reach * math.sin(math.pi / 3), 0.1]
    np.testing.assert_allclose(data.site_xpos[model.site("tool").id], expected, atol=1e-12)
    # visual geoms (one per colour of the COLLADA mesh) do not collide; collision geoms do, with parts
    visual = [g for g in range(model.ngeom) if model.geom_group[g] == 2]
    colliding = [g for g in range(model.ngeom) if model.geom_group[g] == 3]
    assert len(visual) == 2 and len(colliding) == 2
    assert all(model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0 for g in visual)
    assert all(model.geom_contype[g] == 2 and model.geom_conaffinity[g] == 1 for g in colliding)
    # the URDF's inertial, turned by its rpy: the same principal moments
    moments = sorted(model.body_inertia[arm])
    np.testing.assert_allclose(moments, [0.001, 0.002, 0.0025], rtol=1e-9)


def test_the_cache_is_used_and_a_change_builds_anew(package):
    description = RobotDescription(urdf="tiny/robot.urdf", additions=package / "additions.xml")
    first = build_robot_mjcf(description, "tiny")
    stamp = first.stat().st_mtime_ns
    assert build_robot_mjcf(description, "tiny") == first and first.stat().st_mtime_ns == stamp
    (package / "additions.xml").write_text(ADDITIONS.replace('kp="100"', 'kp="200"'))
    second = build_robot_mjcf(description, "tiny")
    assert second != first and first.is_file()
    leftovers = [p.name for p in (package / "cache" / "robots").iterdir() if p.name.startswith(".")]
    assert leftovers == []  # no half-built folder is left behind


def test_what_cannot_be_built_says_why(package):
    with pytest.raises(RobotBuildError, match=r"URDF .*nowhere\.urdf not found"):
        build_robot_mjcf(RobotDescription(urdf="tiny/nowhere.urdf"), "tiny")
    (package / "bad.xml").write_text('<mujoco><worldbody><attach body="hand"/></worldbody></mujoco>')
    with pytest.raises(RobotBuildError, match=r'attach body="LINK".*naming links of the URDF'):
        build_robot_mjcf(RobotDescription(urdf="tiny/robot.urdf", additions=package / "bad.xml"), "tiny")
    with pytest.raises(RobotBuildError, match="no link 'leg' to drop"):
        build_robot_mjcf(RobotDescription(urdf="tiny/robot.urdf", drop_links=("leg",)), "tiny")
    assert not list((package / "cache" / "robots").glob(".tiny-*"))


def test_a_spec_whose_urdf_is_missing_is_refused_at_its_line(package):
    spec = package / "tiny.yaml"
    spec.write_text(
        "name: tiny\nmodel:\n  urdf: tiny/missing.urdf\narm:\n  joints: [j1]\n  actuators: [a1]\n"
        "  home: [0]\n  limits: {velocity: [1], acceleration: [1], jerk: [1], torque: [10]}\n"
        "tool: {site: tool}\ngripper: {joints: [j1], actuators: [a1], open: 0, closed: 0, pads: [p], "
        "max_force: 1}\n"
    )
    with pytest.raises(RobotSpecError) as info:
        read_robot_spec(spec)
    assert f"{spec}:3:9: error: robot 'tiny': URDF" in str(info.value)
    assert "missing.urdf not found" in str(info.value)
