"""The person's body: the human model of ``example-robot-data`` (``human_description``, a 1.79 m
ISB-convention body of STL meshes), standing across the table at x = 1.45, facing -x (a scene
may stand them nearer or farther with the numeric ``hrc_person_x``, :func:`stand_person`).

Two copies are made of it. The scene's copy (:func:`add_person`, which
:func:`hrc.scenes.scene_names.scene_spec` calls for every scene with a person) has no joints:
its bodies are posed every control period by :class:`~hrc.scenes.person_arm.PersonArm`, which
writes their frames into the model, so that the person adds no degree of freedom to the physics.
The IK's copy (:func:`person_ik_model`) keeps the joints of :data:`IK_JOINTS` — a lean at the
hips, the lumbar spine, the right arm from the clavicle to the wrist and the left arm — and no
meshes::

    spec = mujoco.MjSpec.from_file("scenes/workcell_demo.xml")
    add_person(spec)                      # the body, every name prefixed "person_"
    model = spec.compile()
    model.body("person_right_hand"), model.geom("person_torso"), model.site("person_right_palm")
    ik = person_ik_model()                # the person alone, 19 hinge joints, for the arms' IK

How the URDF is made a person of the workcell (the robots' builder,
:mod:`hrc.skills.motion.robot_build`, cannot compile it: its ``*_virtual`` links are massless
moving bodies, which MuJoCo refuses without ``boundmass``):

1. its meshes are found in the installed package; MuJoCo compiles it with ``boundmass`` and
   ``boundinertia`` for those links;
2. a root link ``stance`` on the hip axis carries the legs, and a hinge ``lean`` between it and
   the pelvis tilts the whole upper body forward about that axis — how a person standing at a
   table reaches across it — while the legs stay upright on the floor;
3. its geoms are named (``torso``, ``head``, ``right_forearm`` ...), coloured (skin, shirt,
   trousers, shoes) and made non-colliding; the arms' geoms have ``conaffinity`` 4, a bit
   that no geom's ``contype`` has — they touch nothing, but MuJoCo keeps their convex hulls, so
   that :meth:`PersonArm.clearance <hrc.scenes.person_arm.PersonArm.clearance>` can measure how
   far the arm is from the table, the parts and the robot;
4. the site ``right_palm`` is put at the palm's centre, 1.25 cm inside the palm (as the
   ``person_palm`` box of the mocap hand): its z axis is the palm's normal, its x axis points
   from the fingers to the wrist (the frame of the mocap body ``person_hand``);
5. the joints nobody moves are fixed at zero: the legs straight, the neck and head upright.

The ISB frames: x forward, y up, z to the right. In the workcell the person faces -x, so their
up is +z and their right is +y.
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable

import mujoco

from hrc.errors import SceneError
from hrc.skills.motion.robot_build import RobotBuildError, package_share, simplified_mesh

#: The URDF, as ``PACKAGE/path`` in the package's share folder.
HUMAN_URDF = "example-robot-data/robots/human_description/robots/human.urdf"
#: Every name of the person's body, joints, geoms and sites starts with it.
PREFIX = "person_"
#: The bit of ``conaffinity`` that the right arm's geoms have and no geom's ``contype`` has.
ARM_CHECK_BIT = 4
#: The hip axis in the pelvis frame (ISB: x forward, y up, z right): where ``lean`` turns.
HIP_AXIS = (0.023, -0.1, 0.0)
#: The soles are this far below the hip axis (m), the floor is at z = -0.75 and the pelvis at x = 1.45.
SOLE_BELOW_HIP = 0.956
FLOOR_Z = -0.75
PELVIS_X = 1.45
#: The ``stance`` frame in the world: on the hip axis, the ISB axes turned so that the person faces
#: -x (their x is the world's -x, their y the world's z, their z the world's y).
STANCE_POS = (PELVIS_X - HIP_AXIS[0], 0.0, FLOOR_Z + SOLE_BELOW_HIP)
STANCE_QUAT = (0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5))
#: The MJCF numeric with which a scene stands the person elsewhere (their pelvis's x, m): the
#: table's far edge, the hand's rest and the person's body move with them (:func:`stand_person`).
PERSON_X_NUMERIC = "hrc_person_x"
#: Where the person may stand (pelvis x, m): at least a forearm from the robot's base, at most
#: where the workcell's table still reaches them.
PERSON_X_RANGE = (0.9, 1.6)
#: What moves with the person (workcell.xml): the hand and its rest, and the table's far legs.
_MOVES_WITH_PERSON = (
    ("body", "person_hand"),
    ("site", "person_rest"),
    ("geom", "table_leg_3"),
    ("geom", "table_leg_4"),
)

#: The joints the IK moves (unprefixed): the hips' lean, the lumbar spine's flexion and side bend
#: and the thoracic twist (the trunk); the right arm from the clavicle to the wrist (the hand that
#: works); the left arm from the shoulder to the wrist (the hand that rests on the table).
TRUNK_JOINTS = ("lean", "middle_lumbar_Z", "middle_lumbar_X", "middle_thoracic_Y")
RIGHT_ARM_JOINTS = (
    "right_clavicle_joint_X",
    "right_shoulder_Z",
    "right_shoulder_X",
    "right_shoulder_Y",
    "right_elbow_Z",
    "right_elbow_Y",
    "right_wrist_Z",
    "right_wrist_X",
)
LEFT_ARM_JOINTS = tuple(
    f"left_{name}"
    for name in ("shoulder_Z", "shoulder_X", "shoulder_Y", "elbow_Z", "elbow_Y", "wrist_Z", "wrist_X")
)
#: Every joint of the IK's copy, in its qpos order.
IK_JOINTS = TRUNK_JOINTS + RIGHT_ARM_JOINTS + LEFT_ARM_JOINTS

#: The palm frame in a hand's frame (sites ``right_palm``, ``left_palm``): at the palm's centre,
#: 1.25 cm inside the palm surface (x = 0.039 at the mesh's palm); z = the palm's normal (the
#: hand's +x), x = towards the wrist (+y).
PALM_POS = (0.0265, -0.085, 0.0)
PALM_QUAT = (0.5, 0.5, 0.5, 0.5)

_SKIN, _SHIRT, _TROUSERS, _SHOES = (
    (0.87, 0.7, 0.58, 1.0),
    (0.25, 0.38, 0.6, 1.0),
    (0.2, 0.2, 0.25, 1.0),
    (0.12, 0.1, 0.09, 1.0),
)
#: The geoms of an arm (after ``left_`` or ``right_``): what :meth:`PersonArm.clearance` measures.
_ARM_GEOMS = {"shoulder", "upper_arm", "elbow", "forearm", "hand"}
#: The name and colour of each link's geoms, in the URDF's order of its <visual> elements.
_GEOMS: dict[str, tuple[tuple[str, tuple[float, float, float, float]], ...]] = {
    "middle_pelvis": (("pelvis", _TROUSERS),),
    "middle_abdomen": (("abdomen", _SHIRT),),
    "middle_thorax": (("torso", _SHIRT),),
    "middle_head": (("head", _SKIN), ("neck", _SKIN)),
    **{
        f"{side}_{link}": tuple((f"{side}_{name}", colour) for name, colour in geoms)
        for side in ("left", "right")
        for link, geoms in (
            ("upperleg", (("thigh", _TROUSERS),)),
            ("lowerleg", (("shin", _TROUSERS), ("knee", _TROUSERS))),
            ("foot", (("foot", _SHOES),)),
            ("upperarm", (("shoulder", _SHIRT), ("upper_arm", _SHIRT))),
            ("lowerarm", (("forearm", _SKIN), ("elbow", _SKIN))),
            ("hand", (("hand", _SKIN),)),
        )
    },
}


def _urdf_text() -> str:
    """The URDF with its meshes by absolute path, the ``stance`` root and the ``lean`` hinge."""
    try:
        share = package_share(HUMAN_URDF.split("/", 1)[0])
    except RobotBuildError as exc:
        raise SceneError(f"the person's body needs the human model: {exc}") from None
    path = share / HUMAN_URDF
    if not path.is_file():
        raise SceneError(f"the person's body: {path} not found")
    robot = ET.parse(path).getroot()
    for visual in robot.iter("visual"):  # drawn meshes simplified (a video frame's cost), once, cached
        for mesh in visual.iter("mesh"):
            name = mesh.get("filename", "")
            if name.startswith("package://") and name.lower().endswith(".stl"):
                scale = max(abs(float(v)) for v in mesh.get("scale", "1 1 1").split())
                mesh.set("filename", str(simplified_mesh(share / name[len("package://") :], scale)))
    for mesh in robot.iter("mesh"):
        name = mesh.get("filename", "")
        if name.startswith("package://"):
            mesh.set("filename", str(share / name[len("package://") :]))
    for joint in robot.iter("joint"):  # the legs hang from the stance, on the hip axis
        parent, origin = joint.find("parent"), joint.find("origin")
        if (
            parent is None
            or parent.get("link") != "middle_pelvis"
            or not joint.get("name", "").endswith("hip_Z")
        ):
            continue
        parent.set("link", "stance")
        if origin is not None:
            xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
            origin.set("xyz", " ".join(repr(a - b) for a, b in zip(xyz, HIP_AXIS, strict=True)))
    ET.SubElement(robot, "link", name="stance")
    ET.SubElement(robot, "link", name="hips")
    lean = ET.SubElement(robot, "joint", name="lean", type="revolute")
    ET.SubElement(lean, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(lean, "axis", xyz="0 0 -1")  # positive: the upper body tilts forward
    ET.SubElement(lean, "parent", link="stance")
    ET.SubElement(lean, "child", link="hips")
    ET.SubElement(lean, "limit", effort="100", velocity="3", lower="-0.1", upper="1.4")
    fixed = ET.SubElement(robot, "joint", name="hips_pelvis", type="fixed")
    ET.SubElement(fixed, "origin", xyz=" ".join(repr(-v) for v in HIP_AXIS), rpy="0 0 0")
    ET.SubElement(fixed, "parent", link="hips")
    ET.SubElement(fixed, "child", link="middle_pelvis")
    options = ET.Element("mujoco")
    ET.SubElement(options, "compiler", discardvisual="false", fusestatic="false", strippath="false",
                  boundmass="0.001", boundinertia="1e-6")  # fmt: skip
    robot.insert(0, options)
    return ET.tostring(robot, encoding="unicode")


@functools.lru_cache(maxsize=1)
def _cached_urdf_text() -> str:
    return _urdf_text()


def person_spec(joints: Iterable[str] = (), meshes: bool = True) -> mujoco.MjSpec:
    """The person's body as an MjSpec (names without the prefix), standing in its own frame (the
    ``stance`` body at the origin, ISB axes): only ``joints`` move, every other joint is fixed at
    zero; ``meshes=False`` leaves the geoms out (a model for kinematics)."""
    keep = set(joints)
    try:
        spec = mujoco.MjSpec.from_string(_cached_urdf_text())
    except ValueError as exc:
        raise SceneError(f"MuJoCo cannot compile the human model {HUMAN_URDF}: {exc}") from None
    spec.modelname = "person"
    missing = keep - {j.name for j in spec.joints}
    if missing:
        raise SceneError(f"the human model has no joints {sorted(missing)}")
    for joint in list(spec.joints):
        if joint.name in keep:
            continue
        spec.delete(joint)  # fixed where it stands: knees straight, the neck and head upright
    for body in spec.bodies:
        geoms = list(body.geoms)
        if not meshes:
            for geom in geoms:
                spec.delete(geom)
            continue
        names = _GEOMS.get(body.name, ())
        if len(names) != len(geoms):
            raise SceneError(
                f"the human model's link '{body.name}' has {len(geoms)} geoms, expected {len(names)}"
            )
        for geom, (name, rgba) in zip(geoms, names, strict=True):
            geom.name, geom.rgba, geom.group = name, rgba, 1
            geom.contype, geom.conaffinity = 0, ARM_CHECK_BIT if name.split("_", 1)[-1] in _ARM_GEOMS else 0
            geom.material = ""
    for side in ("right", "left"):
        spec.body(f"{side}_hand").add_site(
            name=f"{side}_palm", pos=list(PALM_POS), quat=list(PALM_QUAT), size=[0.008, 0.008, 0.008],
            group=4, rgba=[1.0, 0.3, 0.3, 0.6],
        )  # fmt: skip
    for material in list(spec.materials):
        spec.delete(material)
    if not meshes:
        for mesh in list(spec.meshes):
            spec.delete(mesh)
    return spec


def person_x(source: mujoco.MjSpec | mujoco.MjModel) -> float:
    """Where the person's pelvis stands along x (m): the scene's numeric ``hrc_person_x``, or
    :data:`PELVIS_X`. Raises :class:`SceneError` for a value outside :data:`PERSON_X_RANGE`::

        person_x(model)      # 1.45 in most scenes, 1.1 in jenga.xml
    """
    if isinstance(source, mujoco.MjSpec):
        values = [list(n.data) for n in source.numerics if n.name == PERSON_X_NUMERIC]
    else:
        found = mujoco.mj_name2id(source, mujoco.mjtObj.mjOBJ_NUMERIC, PERSON_X_NUMERIC)
        values = [] if found < 0 else [source.numeric(found).data.tolist()]
    if not values:
        return PELVIS_X
    low, high = PERSON_X_RANGE
    if len(values[0]) != 1 or not low <= values[0][0] <= high:
        raise SceneError(
            f"numeric '{PERSON_X_NUMERIC}' is {values[0]}: expected one number, the person's pelvis x in "
            f"[{low}, {high}] m (the robot's base is at x = 0, the workcell's person at {PELVIS_X})"
        )
    return float(values[0][0])


def stance_pos(pelvis_x: float) -> tuple[float, float, float]:
    """The ``stance`` frame's position for a person whose pelvis is at ``pelvis_x``."""
    return (pelvis_x - HIP_AXIS[0], STANCE_POS[1], STANCE_POS[2])


def stand_person(spec: mujoco.MjSpec) -> float:
    """Move what stands with the person (the hand, its rest, the table's far edge and legs) by
    where the scene stands them (:func:`person_x`), before :func:`add_person`; returns their x.
    The table keeps its near edge: it ends 0.15 m before their pelvis, as in the workcell."""
    x = person_x(spec)
    shift = x - PELVIS_X
    if shift == 0.0:
        return x
    for kind, name in _MOVES_WITH_PERSON:
        element = getattr(spec, kind)(name)
        if element is not None:
            element.pos[0] += shift
    table = spec.geom("table")
    if table is not None:
        near, far = table.pos[0] - table.size[0], table.pos[0] + table.size[0] + shift
        table.pos[0], table.size[0] = (near + far) / 2, (far - near) / 2
    return x


def add_person(spec: mujoco.MjSpec) -> None:
    """Put the person's body into a scene's spec, standing across the table where the scene puts
    them (see the module's docstring and :func:`person_x`); every name gets the prefix
    ``person_``. Raises :class:`SceneError` if the scene has one already or the human model cannot
    be read."""
    if any(b.name == f"{PREFIX}stance" for b in spec.bodies):
        raise SceneError("the scene has a person's body already (a body 'person_stance')")
    frame = spec.worldbody.add_frame(pos=list(stance_pos(person_x(spec))), quat=list(STANCE_QUAT))
    spec.attach(person_spec(), prefix=PREFIX, frame=frame)


@functools.lru_cache(maxsize=4)
def person_ik_model(pelvis_x: float = PELVIS_X) -> mujoco.MjModel:
    """The person alone where they stand in the workcell (world coordinates as in a scene, the
    pelvis at ``pelvis_x``), the joints of :data:`IK_JOINTS` free, no geoms: the model
    :class:`PersonArm`'s IK works on. Shared: do not modify it."""
    spec = mujoco.MjSpec()
    spec.modelname = "person_ik"
    frame = spec.worldbody.add_frame(pos=list(stance_pos(pelvis_x)), quat=list(STANCE_QUAT))
    spec.attach(person_spec(IK_JOINTS, meshes=False), prefix=PREFIX, frame=frame)
    return spec.compile()
