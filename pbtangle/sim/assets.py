"""Find the shipped resource folders and assemble the robot description.

Pure Python (no pybullet) so that it can be used and tested without a physics client.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import pbtangle

RESOURCE_NAMES = frozenset({"conf", "urdf"})
WRIST_JOINT = "gripper_mount"  # right_hand -> gripper_base: the sprung mount (see mounted_robot_urdf)
WRIST_TRAVEL = 0.03  # m the mount can give back toward the arm


def resource_dir(name: str) -> Path:
    """Path of the ``conf`` or ``urdf`` folder.

    An installed wheel ships them inside the package (``pbtangle/<name>``); a source
    checkout or editable install keeps them at the repository top level.
    """
    if name not in RESOURCE_NAMES:
        raise ValueError(f"unknown resource folder {name!r}; expected one of {sorted(RESOURCE_NAMES)}")
    package_dir = Path(pbtangle.__file__).resolve().parent
    candidates = (package_dir / name, package_dir.parent / name)
    for candidate in candidates:
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(
        f"pbtangle resource folder {name!r} not found; looked in "
        + " and ".join(str(c) for c in candidates)
    )


def _load(path: Path) -> ET.Element:
    """Parse a URDF and make relative mesh paths absolute, so the tree can live elsewhere."""
    root = ET.parse(path).getroot()
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename", "")
        if "://" not in filename and not os.path.isabs(filename):
            mesh.set("filename", str((path.parent / filename).resolve()))
    return root


def mounted_robot_urdf() -> Path:
    """One URDF of the Sawyer with the Actobotics gripper on its flange.

    PyBullet cannot attach one loaded body to another without a constraint (which is soft
    and adds solver work), so the two descriptions are merged into one tree joined by
    ``gripper_mount`` (``right_hand`` -> ``gripper_base``).  The mount is the arm's give:
    a prismatic joint along the tool axis that the robot holds at 0 (fully out) with at
    most the press limit, so the plates push on a pile with no more than that, and an
    impact meets the gripper's mass, not the arm's (the Sawyer's series-elastic joints;
    :class:`pbtangle.sim.robot.Robot`).  It can give ``WRIST_TRAVEL`` back toward the arm.  The result is
    cached under ``tempfile.gettempdir()/pbtangle-urdf`` with a name derived from its content:
    repeated calls reuse the file, and an edited source URDF yields a new one.  Writing to a
    temporary name followed by ``os.replace`` keeps concurrent processes from reading a
    half-written file.
    """
    urdf_dir = resource_dir("urdf")
    robot = _load(urdf_dir / "sawyer.urdf")
    gripper = _load(urdf_dir / "actobotics_gripper.urdf")

    names = {(e.tag, e.get("name")) for e in robot if e.tag in ("link", "joint")}
    clashes = sorted(f"{e.tag} {e.get('name')}" for e in gripper if (e.tag, e.get("name")) in names)
    if clashes:
        raise ValueError(f"gripper and arm URDFs share names: {', '.join(clashes)}")

    robot.set("name", "sawyer_actobotics")
    robot.extend(list(gripper))
    mount = ET.SubElement(robot, "joint", name=WRIST_JOINT, type="prismatic")
    ET.SubElement(mount, "parent", link="right_hand")
    ET.SubElement(mount, "child", link="gripper_base")
    ET.SubElement(mount, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(mount, "axis", xyz="0 0 1")
    ET.SubElement(mount, "limit", lower=f"{-WRIST_TRAVEL}", upper="0", effort="1000", velocity="1")

    ET.indent(robot)
    content = ET.tostring(robot, encoding="unicode", xml_declaration=True).encode()
    digest = hashlib.sha256(content).hexdigest()[:12]
    cache_dir = Path(tempfile.gettempdir()) / "pbtangle-urdf"
    target = cache_dir / f"sawyer_actobotics-{digest}.urdf"
    if target.is_file():
        return target
    cache_dir.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(dir=cache_dir, prefix=target.stem, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(content)
        os.replace(tmp_name, target)
    except BaseException:
        os.unlink(tmp_name)
        raise
    return target
