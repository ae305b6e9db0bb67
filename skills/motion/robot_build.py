"""A robot's MJCF built from its URDF: the robot descriptions of ``example-robot-data``, compiled by
MuJoCo, completed with what a URDF does not say (actuators, the tool site, finger pads, a gripper)
and kept in a cache.

A spec file names the URDF and an *additions* file beside it::

    model:
      urdf: example-robot-data/robots/panda_description/urdf/panda.urdf
      additions: panda_additions.xml     # MJCF merged into the URDF's model
      drop_collisions: [panda_leftfinger, panda_rightfinger]
      armature: 0.1

:func:`build_robot_mjcf` turns that into one MJCF file::

    path = build_robot_mjcf(description, "panda")   # ~/.cache/hrc/robots/panda-<hash>/panda.xml

What it does, in order:

1. reads the URDF, resolving ``package://NAME/...`` (and a leading ``NAME/``) to the share folder
   of the installed package (``example-robot-data`` installs it under ``cmeel.prefix/share``);
2. converts the meshes MuJoCo cannot read (COLLADA) into STL, a visual mesh one file per colour,
   and simplifies every visual mesh (STL ones too) to 1.5 mm (:mod:`hrc.skills.motion.meshes`);
   drops the collision geometry of ``drop_collisions``;
3. lets MuJoCo compile the URDF (visual geoms kept, fixed links kept as bodies), and writes it as
   MJCF;
4. makes it a robot of the workcell: every moving body gravity-compensated (``gravcomp="1"``),
   every joint given ``armature`` and no damping or friction (the URDFs' values are simulator
   tuning, not the manufacturer's), collision geoms ``contype="2" conaffinity="1"`` (they touch
   parts, table and fixtures, not each other) in group 3, visual geoms non-colliding in group 2;
5. merges the additions: their ``<default>`` classes, assets, actuators, contacts and so on go
   into the model's sections, the children of each ``<attach body="LINK">`` into the body
   ``LINK`` (a site, a pad geom, a whole gripper), and each ``<edit joint="NAME" .../>`` (or
   ``body``, ``geom``, ``site``) sets attributes of an element of the URDF's model.

The result is cached under a hash of everything it is made of (the installed package's place
too: the model refers to the package's STL meshes where they are), so a robot is built once per
environment (about a second for the Panda, two for the iCub); concurrent builds of one robot each
write their own folder and the first to finish is kept.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, distribution
from importlib.metadata import version as package_version
from pathlib import Path

import mujoco
import numpy as np

from .meshes import DEFAULT_RGBA, VISUAL_CELL_M, convert_collada

#: Bumped whenever the build's output changes for the same inputs.
BUILD_VERSION = 7

#: Sections of an additions file merged into the model's section of the same name.
_SECTIONS = ("asset", "contact", "equality", "tendon", "actuator", "sensor", "keyframe")


class RobotBuildError(Exception):
    """A robot's URDF or additions cannot be built into an MJCF file."""


@dataclass(frozen=True)
class RobotDescription:
    """Where a robot's model comes from: a URDF of an installed package plus additions.

    Attributes:
        urdf: ``PACKAGE/path/inside/its/share/folder.urdf``.
        additions: The additions MJCF file, or None.
        drop_collisions: Links whose URDF collision geometry is dropped (the additions replace it).
        drop_links: Links left out of MuJoCo's model, each with everything below it (a massless
            frame whose name a scene uses, such as the UR10's ``base``; the iCub's legs);
            pinocchio still has them (they hang below the arm, so no arm torque changes).
        base: Where the robot's root link stands in the world (m), and ``base_yaw`` its turn
            about the vertical (rad); pinocchio's model is moved there too.
        armature: Rotor inertia of every joint, kg m² (MuJoCo and pinocchio both count it).
        rgba: Colour of a visual mesh that names none.
        home: (joint, position) pairs of the spec's home and open gripper: the model's keyframe
            ``home`` (a scene's key ``home``, which MuJoCo pads with the scene's own qpos0).
    """

    urdf: str
    additions: Path | None = None
    drop_collisions: tuple[str, ...] = ()
    drop_links: tuple[str, ...] = ()
    base: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_yaw: float = 0.0
    armature: float = 0.1
    rgba: tuple[float, float, float, float] = DEFAULT_RGBA
    home: tuple[tuple[str, float], ...] = ()

    @property
    def package(self) -> str:
        return self.urdf.split("/", 1)[0]

    def urdf_path(self) -> Path:
        """The URDF file of the installed package."""
        return package_share(self.package) / self.urdf


def package_share(package: str) -> Path:
    """The share folder holding a package's files: ``<share>/<package>`` is its root.

    ``example-robot-data`` is a cmeel wheel: its files are under ``cmeel.prefix/share`` of the
    environment. ``HRC_ROBOT_DATA`` overrides where the package is looked for."""
    override = os.environ.get("HRC_ROBOT_DATA")
    if override:
        return Path(override)
    try:
        share = Path(str(distribution(package).locate_file("cmeel.prefix/share")))
    except PackageNotFoundError:
        raise RobotBuildError(
            f"the robot descriptions need the package '{package}' (pip install {package})"
        ) from None
    if not (share / package).is_dir():
        raise RobotBuildError(f"package '{package}' is installed but has no {share / package}")
    return share


def cache_root() -> Path:
    """Where built robots are kept: ``HRC_CACHE``, else ``$XDG_CACHE_HOME/hrc``, else ``~/.cache/hrc``."""
    if os.environ.get("HRC_CACHE"):
        return Path(os.environ["HRC_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "hrc"


def simplified_mesh(source: Path, scale: float = 1.0) -> Path:
    """A visual STL mesh simplified to :data:`~hrc.skills.motion.meshes.VISUAL_CELL_M` (the mesh
    drawn at ``scale``), converted once and kept in the cache (``meshes/HASH.stl``): for a model
    built without :func:`build_robot_mjcf` (the person's body). The source's content and place
    make the hash."""
    cell = VISUAL_CELL_M / (abs(scale) or 1.0)
    digest = hashlib.sha256(f"{BUILD_VERSION} {cell} {source}".encode() + source.read_bytes())
    folder = cache_root() / "meshes"
    target = folder / f"{digest.hexdigest()[:16]}.stl"
    if target.is_file():
        return target
    folder.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=".mesh-", dir=folder))
    try:
        (part, *_) = convert_collada(source, work, "mesh", cell=cell)  # one colour: an STL has one
        os.replace(part.file, target)  # atomic; a concurrent conversion writes the same bytes
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return target


def _resolve(filename: str, urdf: Path, share: Path) -> Path:
    if filename.startswith("package://"):
        return share / filename[len("package://") :]
    if filename.startswith("file://"):
        return Path(filename[len("file://") :])
    path = Path(filename)
    return path if path.is_absolute() else urdf.parent / path


def _key(description: RobotDescription, name: str) -> str:
    digest = hashlib.sha256()
    urdf = description.urdf_path()
    digest.update(
        f"{BUILD_VERSION} {name} {mujoco.__version__} {package_version(description.package)}".encode()
    )
    digest.update(str(urdf).encode())  # the built model refers to the package's meshes where they are
    digest.update(urdf.read_bytes())
    if description.additions is not None:
        digest.update(description.additions.read_bytes())
    d = description
    settings = (
        d.drop_collisions,
        d.drop_links,
        d.base,
        d.base_yaw,
        d.armature,
        d.rgba,
        d.home,
        VISUAL_CELL_M,
    )
    digest.update(repr(settings).encode())
    return digest.hexdigest()[:16]


def build_robot_mjcf(description: RobotDescription, name: str) -> Path:
    """The robot's MJCF file, built from its URDF and additions unless the cache has it."""
    urdf = description.urdf_path()
    if not urdf.is_file():
        raise RobotBuildError(f"robot '{name}': URDF {urdf} not found")
    if description.additions is not None and not description.additions.is_file():
        raise RobotBuildError(f"robot '{name}': additions file {description.additions} not found")
    root = cache_root() / "robots"
    final = root / f"{name}-{_key(description, name)}"
    target = final / f"{name}.xml"
    if target.is_file():
        return target
    root.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=root))
    try:
        xml = _build(description, name, urdf, work)  # refers to its meshes in ``work``, by absolute path
        (work / f"{name}.xml").write_text(xml.replace(str(work), str(final)), encoding="utf-8")
        try:
            os.rename(work, final)  # atomic: a half-built robot is never seen under its name
        except OSError:
            if not target.is_file():  # not a concurrent build that finished first
                raise
    finally:
        if work.exists():
            shutil.rmtree(work, ignore_errors=True)
    return target


def _urdf_for_mujoco(description: RobotDescription, urdf: Path, work: Path) -> tuple[str, ET.Element]:
    """The URDF with its meshes converted and referred to by absolute path in the build folder's
    final place, its dropped collisions gone, and the compiler options MuJoCo needs."""
    share = package_share(description.package)
    tree = ET.parse(urdf)
    robot = tree.getroot()
    drop = set(description.drop_collisions)
    _drop_links(robot, description.drop_links, urdf)
    _positive_inertias(robot)
    converted: dict[tuple[Path, bool], list[tuple[Path, tuple[float, ...]]]] = {}
    for link in robot.iter("link"):
        lname = link.get("name", "")
        for kind in ("visual", "collision"):
            for element in list(link.findall(kind)):
                if kind == "collision" and lname in drop:
                    link.remove(element)
                    continue
                mesh = element.find("geometry/mesh")
                if mesh is None:
                    continue
                source = _resolve(mesh.get("filename", ""), urdf, share)
                if not source.is_file():
                    raise RobotBuildError(f"{urdf}: link '{lname}' names mesh {source}, which is missing")
                if source.suffix.lower() != ".dae" and (
                    kind == "collision" or source.suffix.lower() != ".stl"
                ):
                    mesh.set("filename", str(source))  # a collision mesh MuJoCo reads as it is
                    continue
                merge = kind == "collision"
                key = (source, merge)
                if key not in converted:
                    stem = f"{source.parent.name}_{source.stem}" + ("_collision" if merge else "")
                    scale = max(abs(float(v)) for v in mesh.get("scale", "1 1 1").split()) or 1.0
                    parts = convert_collada(source, work, stem, merge=merge, cell=VISUAL_CELL_M / scale)
                    converted[key] = [(p.file, p.rgba) for p in parts]
                index = list(link).index(element)
                link.remove(element)
                for k, (file, rgba) in enumerate(converted[key]):
                    copy = ET.fromstring(ET.tostring(element))
                    copy_mesh = copy.find("geometry/mesh")
                    assert copy_mesh is not None
                    copy_mesh.set("filename", str(file))
                    if not merge and source.suffix.lower() == ".dae":  # an STL keeps the URDF's colour
                        for old in copy.findall("material"):
                            copy.remove(old)
                        material = ET.SubElement(copy, "material", name=f"{lname}_{kind}_{k}")
                        ET.SubElement(material, "color", rgba=" ".join(f"{c:g}" for c in rgba))
                    link.insert(index + k, copy)
    options = ET.Element("mujoco")
    ET.SubElement(
        options,
        "compiler",
        discardvisual="false",
        fusestatic="false",
        strippath="false",
        balanceinertia="true",
        boundmass=f"{MIN_MASS:g}",
        boundinertia=f"{MIN_INERTIA:g}",
    )
    robot.insert(0, options)
    return ET.tostring(robot, encoding="unicode"), robot


def _drop_links(robot: ET.Element, links: tuple[str, ...], urdf: Path) -> None:
    """Leave links out of the URDF, each with every link below it (the joints to them too)."""
    children: dict[str, list[str]] = {}
    for joint in robot.iter("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is not None and child is not None:
            children.setdefault(parent.get("link", ""), []).append(child.get("link", ""))
    names = {link.get("name") for link in robot.iter("link")}
    gone: set[str] = set()
    todo = list(links)
    while todo:
        link = todo.pop()
        if link not in names:
            raise RobotBuildError(f"{urdf}: no link '{link}' to drop")
        gone.add(link)
        todo.extend(children.get(link, []))
    for element in list(robot):
        child = element.find("child")
        if (element.tag == "link" and element.get("name") in gone) or (
            element.tag == "joint" and child is not None and child.get("link") in gone
        ):
            robot.remove(element)
    for element in list(robot):  # transmissions and the like naming a dropped joint go too
        if element.tag not in ("link", "joint", "material", "mujoco") and any(
            j.get("name") not in {e.get("name") for e in robot.iter("joint")} for j in element.iter("joint")
        ):
            robot.remove(element)


#: The smallest principal moment a link keeps, kg m²: a URDF inertia that is not positive definite
#: (the iCub's head) is given its nearest one with its eigenvalues raised to this.
MIN_INERTIA = 1e-6
#: The smallest mass a moving link has in MuJoCo, kg (MuJoCo refuses a massless body with a joint:
#: the iCub's wrists); pinocchio keeps the URDF's, a difference of at most g x 1 g x the lever.
MIN_MASS = 1e-3


def _positive_inertias(robot: ET.Element) -> None:
    """Make every link's inertia tensor positive definite, as MuJoCo requires (its gravity and
    centre of mass, which are the torques at rest, do not change)."""
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    for inertia in robot.iter("inertia"):
        i = {k: float(inertia.get(k, "0")) for k in keys}
        tensor = np.array(
            [[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]], [i["ixz"], i["iyz"], i["izz"]]]
        )
        values, vectors = np.linalg.eigh(tensor)
        if values.min() >= MIN_INERTIA or not tensor.any():
            continue
        fixed = vectors @ np.diag(np.maximum(values, MIN_INERTIA)) @ vectors.T
        for k, (a, b) in zip(keys, ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)), strict=True):
            inertia.set(k, repr(float(fixed[a, b])))


def _fmt(values: tuple[float, ...]) -> str:
    return " ".join(f"{v:g}" for v in values)


def _exact(values: list[float] | tuple[float, ...]) -> str:
    return " ".join(repr(float(v)) for v in values)


def _origin(element: ET.Element | None) -> tuple[list[float], list[float]]:
    """A URDF ``<origin>``'s position and its rotation as a quaternion (w, x, y, z), in full
    precision (URDF: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    xyz = [float(v) for v in (element.get("xyz", "0 0 0") if element is not None else "0 0 0").split()]
    r, p, y = (float(v) for v in (element.get("rpy", "0 0 0") if element is not None else "0 0 0").split())
    cr, sr, cp, sp, cy, sy = (math.cos(r / 2), math.sin(r / 2), math.cos(p / 2), math.sin(p / 2),
                              math.cos(y / 2), math.sin(y / 2))  # fmt: skip
    quat = [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy]  # fmt: skip
    return xyz, quat


def _exact_frames(doc: ET.Element, urdf: ET.Element) -> None:
    """Every link's pose and inertia as the URDF writes them: MuJoCo's XML writer keeps six digits,
    which would put the tool 1e-6 m from where pinocchio, reading the URDF, puts it."""
    bodies = {b.get("name"): b for b in doc.iter("body")}
    for joint in urdf.iter("joint"):
        child = joint.find("child")
        body = bodies.get(child.get("link") if child is not None else None)
        if body is None:
            continue
        xyz, quat = _origin(joint.find("origin"))
        body.set("pos", _exact(xyz))
        body.set("quat", _exact(quat))
    for link in urdf.iter("link"):
        inertial, body = link.find("inertial"), bodies.get(link.get("name"))
        if inertial is None or body is None:
            continue
        mass, inertia = inertial.find("mass"), inertial.find("inertia")
        element = body.find("inertial")
        if mass is None or inertia is None or element is None:
            continue
        xyz, quat = _origin(inertial.find("origin"))
        i = {k: float(inertia.get(k, "0")) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
        tensor = np.array(
            [[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]], [i["ixz"], i["iyz"], i["izz"]]]
        )
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, np.array(quat))
        r = rot.reshape(3, 3)
        tensor = r @ tensor @ r.T  # MuJoCo's fullinertia is in the body's frame
        if float(mass.get("value", "0")) <= 0 or np.linalg.eigvalsh(tensor).min() <= 0:
            continue  # a massless link (a frame): MuJoCo's reading stands
        element.attrib.clear()
        element.set("pos", _exact(xyz))
        element.set("mass", repr(float(mass.get("value", "0"))))
        element.set(
            "fullinertia",
            _exact([tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]]),
        )


def _finish(xml: str, description: RobotDescription) -> ET.Element:
    """The compiled URDF's MJCF made a robot of the workcell (step 4 of the module's docstring)."""
    doc = ET.fromstring(xml)
    world = doc.find("worldbody")
    if world is None:
        raise RobotBuildError("MuJoCo's model of the URDF has no worldbody")
    roots = world.findall("body")
    if len(roots) != 1:
        raise RobotBuildError(f"a robot is one root body; the URDF gives {len(roots)}")
    for geom in world.iter("geom"):
        if geom.get("contype") == "0" and geom.get("conaffinity") == "0":  # a URDF <visual>
            geom.set("group", "2")
            geom.set("density", "0")
            if geom.get("rgba") is None and geom.get("material") is None:
                geom.set("rgba", _fmt(description.rgba))
        else:
            geom.set("contype", "2")
            geom.set("conaffinity", "1")
            geom.set("group", "3")
            geom.set("density", "0")
    for joint in world.iter("joint"):
        joint.set("armature", f"{description.armature:g}")
        for attribute in ("damping", "frictionloss"):
            joint.attrib.pop(attribute, None)
    return doc


def _merge(doc: ET.Element, additions: Path) -> None:
    """Merge an additions file into the model (step 5 of the module's docstring)."""
    try:
        extra = ET.parse(additions).getroot()
    except ET.ParseError as exc:
        raise RobotBuildError(f"{additions}: {exc}") from None
    bodies = {b.get("name"): b for b in doc.iter("body")}
    named = {(e.tag, e.get("name")): e for e in doc.iter() if e.get("name")}
    for section in extra:
        if section.tag == "default":
            top = doc.find("default")
            if top is None:
                top = ET.Element("default")
                doc.insert(0, top)
            top.extend(list(section))
        elif section.tag == "worldbody":
            for attach in section:
                if attach.tag == "edit":
                    _edit(named, attach, additions)
                    continue
                if attach.tag != "attach" or attach.get("body") not in bodies:
                    raise RobotBuildError(
                        f'{additions}: <worldbody> holds <attach body="LINK"> elements naming links of the '
                        f"URDF ({', '.join(n for n in bodies if n)}); got <{attach.tag} {attach.attrib}>"
                    )
                bodies[attach.get("body")].extend(list(attach))
        elif section.tag in _SECTIONS:
            target = doc.find(section.tag)
            if target is None:
                target = ET.SubElement(doc, section.tag)
            target.extend(list(section))
        elif section.tag != "compiler":
            raise RobotBuildError(
                f"{additions}: cannot merge <{section.tag}> (merges default, worldbody, "
                f"{', '.join(_SECTIONS)})"
            )


def _edit(named: dict[tuple[str, str | None], ET.Element], edit: ET.Element, additions: Path) -> None:
    """``<edit joint="NAME" armature="0.01"/>``: set attributes of a joint, body or geom of the URDF."""
    kinds = [k for k in ("joint", "body", "geom", "site") if k in edit.attrib]
    if len(kinds) != 1 or (kinds[0], edit.get(kinds[0])) not in named:
        raise RobotBuildError(
            f"{additions}: <edit> names one joint, body, geom or site of the model; got {edit.attrib}"
        )
    target = named[(kinds[0], edit.get(kinds[0]))]
    for key, value in edit.attrib.items():
        if key != kinds[0]:
            target.set(key, value)


def _home_key(doc: ET.Element, home: dict[str, float]) -> None:
    """The keyframe ``home``: every joint at its home (0 if it has none), every actuator commanding
    its joint's home."""
    world = doc.find("worldbody")
    assert world is not None
    joints = [j for j in world.iter("joint") if j.get("type", "hinge") in ("hinge", "slide")]
    qpos = [home.get(j.get("name", ""), 0.0) for j in joints]
    actuators = doc.find("actuator")
    ctrl = [home.get(a.get("joint", ""), 0.0) for a in (actuators if actuators is not None else [])]
    keyframe = doc.find("keyframe")
    if keyframe is None:
        keyframe = ET.SubElement(doc, "keyframe")
    key = ET.SubElement(keyframe, "key", name="home", qpos=_exact(qpos))
    if ctrl:
        key.set("ctrl", _exact(ctrl))


def _build(description: RobotDescription, name: str, urdf: Path, work: Path) -> str:
    text, urdf_doc = _urdf_for_mujoco(description, urdf, work)
    try:
        spec = mujoco.MjSpec.from_string(text)
        spec.modelname = name
        for mesh in spec.meshes:  # the links' masses are the URDF's; a mesh's own volume is not needed,
            mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL  # and thin visual shells have none
        xml = spec.to_xml()
    except ValueError as exc:
        raise RobotBuildError(f"MuJoCo cannot compile {urdf}: {exc}") from None
    doc = _finish(xml, description)
    _exact_frames(doc, urdf_doc)
    if description.additions is not None:
        _merge(doc, description.additions)
    root = doc.find("worldbody/body")
    assert root is not None
    if any(description.base) or description.base_yaw:
        root.set("pos", _exact(description.base))
        half = description.base_yaw / 2
        root.set("quat", _exact([math.cos(half), 0.0, 0.0, math.sin(half)]))
    for body in root.iter("body"):  # the additions' bodies too (a gripper)
        if body is not root:
            body.set("gravcomp", "1")
    if description.home:
        _home_key(doc, dict(description.home))
    compiler = doc.find("compiler")
    if compiler is None:
        compiler = ET.Element("compiler")
        doc.insert(0, compiler)
    compiler.set("angle", "radian")
    compiler.set("autolimits", "true")
    compiler.set("balanceinertia", "true")
    for key in ("meshdir", "texturedir", "assetdir"):
        compiler.attrib.pop(key, None)
    ET.indent(doc)
    header = f"<!-- {name}: built by hrc from {urdf.name} and {description.additions}; do not edit -->\n"
    xml = header + ET.tostring(doc, encoding="unicode")
    try:
        mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:
        raise RobotBuildError(f"robot '{name}': the built model does not compile: {exc}") from None
    return xml
