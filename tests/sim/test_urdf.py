"""The robot descriptions match shared/HARDWARE.md and load in yourdfpy and PyBullet."""

from __future__ import annotations

import contextlib
import math

import numpy as np
import pybullet
import pytest
import yourdfpy
from pybullet_utils.bullet_client import BulletClient

from pbtangle.sim.assets import WRIST_TRAVEL, mounted_robot_urdf, resource_dir

# HARDWARE.md: joint, parent, child, lower, upper, velocity, effort
SAWYER_JOINTS = [
    ("right_j0", "right_arm_base_link", "right_l0", -3.0503, 3.0503, 1.74, 80),
    ("right_j1", "right_l0", "right_l1", -3.8095, 2.2736, 1.328, 80),
    ("right_j2", "right_l1", "right_l2", -3.0426, 3.0426, 1.957, 40),
    ("right_j3", "right_l2", "right_l3", -3.0439, 3.0439, 1.957, 40),
    ("right_j4", "right_l3", "right_l4", -2.9761, 2.9761, 3.485, 9),
    ("right_j5", "right_l4", "right_l5", -2.9761, 2.9761, 3.485, 9),
    ("right_j6", "right_l5", "right_l6", -4.7124, 4.7124, 4.545, 9),
]
# HARDWARE.md link masses (kg); right_hand has none there, 0.05 is our assumption.
SAWYER_MASSES = {
    "right_arm_base_link": 2.0687,
    "right_l0": 5.3213,
    "right_l1": 4.505,
    "right_l2": 1.745,
    "right_l3": 2.5097,
    "right_l4": 1.1136,
    "right_l5": 1.5625,
    "right_l6": 0.3292,
    "right_hand": 0.05,
}
NEUTRAL = [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, 3.3161]
BASE_HEIGHT = 0.91
HALF_APERTURE = 0.07112 / 2  # HARDWARE.md maximum aperture 71.12 mm
PLATE_THICKNESS = 0.003
PLATE_TOP_Z, PLATE_TIP_Z = 0.045, 0.085


def sawyer_path():
    return resource_dir("urdf") / "sawyer.urdf"


def gripper_path():
    return resource_dir("urdf") / "actobotics_gripper.urdf"


@contextlib.contextmanager
def loaded(path):
    """A DIRECT client with ``path`` loaded at the origin; yields (client, body, index by name)."""
    client = BulletClient(connection_mode=pybullet.DIRECT)
    try:
        body = client.loadURDF(str(path), useFixedBase=True, flags=pybullet.URDF_USE_INERTIA_FROM_FILE)
        index = {}
        for i in range(client.getNumJoints(body)):
            info = client.getJointInfo(body, i)
            index[info[1].decode()] = i  # joint name -> index
            index[info[12].decode()] = i  # child link name -> same index
        yield client, body, index
    finally:
        client.disconnect()


def link_pose(client, body, link):
    state = client.getLinkState(body, link, computeForwardKinematics=True)
    return np.array(state[4]), np.array(client.getMatrixFromQuaternion(state[5])).reshape(3, 3)


def test_resource_dir_finds_both_folders():
    for name in ("conf", "urdf"):
        assert resource_dir(name).is_dir()
    with pytest.raises(ValueError):
        resource_dir("meshes")


@pytest.mark.parametrize("path_fn", [sawyer_path, gripper_path, mounted_robot_urdf])
def test_loads_in_yourdfpy(path_fn):
    robot = yourdfpy.URDF.load(str(path_fn()), build_scene_graph=True, load_meshes=False)
    assert robot.validate()
    assert all(link.inertial is not None and link.inertial.mass > 0 for link in robot.robot.links)


@pytest.mark.parametrize("path_fn", [sawyer_path, gripper_path, mounted_robot_urdf])
def test_loads_in_pybullet(path_fn):
    with loaded(path_fn()) as (client, body, _):
        assert client.getNumJoints(body) > 0


def test_sawyer_joints_and_masses_match_hardware_table():
    robot = yourdfpy.URDF.load(str(sawyer_path()), build_scene_graph=True, load_meshes=False)
    assert robot.base_link == "pedestal"
    mount = robot.joint_map["pedestal_mount"]
    assert (mount.type, mount.parent, mount.child) == ("fixed", "pedestal", "right_arm_base_link")
    np.testing.assert_allclose(mount.origin[:3, 3], [0, 0, BASE_HEIGHT])
    hand = robot.joint_map["right_hand"]
    assert (hand.type, hand.parent, hand.child) == ("fixed", "right_l6", "right_hand")
    assert robot.link_map["pedestal"].inertial.mass == pytest.approx(60, rel=0.2)  # fixed base: PyBullet reports 0

    with loaded(sawyer_path()) as (client, body, index):
        for name, parent, child, lower, upper, velocity, effort in SAWYER_JOINTS:
            joint = robot.joint_map[name]
            assert (joint.type, joint.parent, joint.child) == ("revolute", parent, child)
            np.testing.assert_allclose(joint.axis, [0, 0, 1])
            assert (joint.limit.lower, joint.limit.upper) == (lower, upper)
            assert (joint.limit.velocity, joint.limit.effort) == (velocity, effort)
            info = client.getJointInfo(body, index[name])
            assert info[2] == pybullet.JOINT_REVOLUTE
            assert info[12].decode() == child
            assert info[8:12] == pytest.approx((lower, upper, effort, velocity))
        for link, mass in SAWYER_MASSES.items():
            assert robot.link_map[link].inertial.mass == mass
            assert client.getDynamicsInfo(body, index[link])[0] == pytest.approx(mass)


def test_neutral_pose_puts_hand_above_table_pointing_down():
    with loaded(sawyer_path()) as (client, body, index):
        for i, q in enumerate(NEUTRAL):
            client.resetJointState(body, index[f"right_j{i}"], q)
        position, rotation = link_pose(client, body, index["right_hand"])
    # HARDWARE.md: about (0.45, 0.16, 0.22) m in the base frame, tool axis straight down.
    np.testing.assert_allclose(position - [0, 0, BASE_HEIGHT], [0.45, 0.16, 0.22], atol=0.03)
    assert rotation[:, 2] @ [0, 0, -1] > math.cos(math.radians(5))


def test_gripper_description():
    robot = yourdfpy.URDF.load(str(gripper_path()), build_scene_graph=True, load_meshes=False)
    assert robot.base_link == "gripper_base"
    total = sum(link.inertial.mass for link in robot.robot.links)
    assert 0.110 <= total <= 0.150
    for name, child, axis in [("left_plate_joint", "left_plate", [1, 0, 0]), ("right_plate_joint", "right_plate", [-1, 0, 0])]:
        joint = robot.joint_map[name]
        assert (joint.type, joint.parent, joint.child) == ("prismatic", "gripper_base", child)
        np.testing.assert_allclose(joint.axis, axis)
        np.testing.assert_allclose(joint.origin, np.eye(4))
        assert (joint.limit.lower, joint.limit.upper) == (0, pytest.approx(HALF_APERTURE))
        assert (joint.limit.effort, joint.limit.velocity) == (20, 0.12)
        assert robot.link_map[child].inertial.mass == 0.008
    np.testing.assert_allclose(robot.joint_map["tool_tip_joint"].origin[:3, 3], [0, 0, PLATE_TIP_Z])


@pytest.mark.parametrize("q", [0.0, 0.01, 0.03])
def test_plate_inner_faces_sit_at_plus_minus_q(q):
    with loaded(gripper_path()) as (client, body, index):
        client.resetJointState(body, index["left_plate_joint"], q)
        client.resetJointState(body, index["right_plate_joint"], q)
        # Loaded at the origin, so world = gripper_base frame.  AABBs are padded by a
        # collision margin on every side, so read the box centre, which the padding keeps.
        left = np.array(client.getAABB(body, index["left_plate"]))
        right = np.array(client.getAABB(body, index["right_plate"]))
        tip, _ = link_pose(client, body, index["tool_tip"])
    left_centre, right_centre = left.mean(axis=0), right.mean(axis=0)
    assert left_centre[0] - PLATE_THICKNESS / 2 == pytest.approx(q, abs=1e-6)
    assert right_centre[0] + PLATE_THICKNESS / 2 == pytest.approx(-q, abs=1e-6)
    for box, centre in ((left, left_centre), (right, right_centre)):
        pad = (box[1, 0] - box[0, 0] - PLATE_THICKNESS) / 2
        assert 0 <= pad < 0.005
        assert box[0, 2] + pad == pytest.approx(PLATE_TOP_Z, abs=1e-6)
        assert box[1, 2] - pad == pytest.approx(tip[2], abs=1e-6)
        assert centre[1] == pytest.approx(0, abs=1e-9)
    np.testing.assert_allclose(tip, [0, 0, PLATE_TIP_Z], atol=1e-6)


def test_mounted_gripper_sits_on_the_flange():
    q = 0.02
    with loaded(mounted_robot_urdf()) as (client, body, index):
        for i, angle in enumerate(NEUTRAL):
            client.resetJointState(body, index[f"right_j{i}"], angle)
        client.resetJointState(body, index["left_plate_joint"], q)
        client.resetJointState(body, index["right_plate_joint"], q)
        hand, hand_rot = link_pose(client, body, index["right_hand"])
        base, base_rot = link_pose(client, body, index["gripper_base"])
        tip, _ = link_pose(client, body, index["tool_tip"])
        left, _ = link_pose(client, body, index["left_plate"])
        right, _ = link_pose(client, body, index["right_plate"])
    np.testing.assert_allclose(base, hand, atol=1e-6)
    np.testing.assert_allclose(base_rot, hand_rot, atol=1e-6)
    np.testing.assert_allclose(hand_rot.T @ (tip - hand), [0, 0, PLATE_TIP_Z], atol=1e-6)
    # Plate link frames sit on the inner faces, at +-q along the gripper x axis.
    np.testing.assert_allclose(hand_rot.T @ (left - hand), [q, 0, 0], atol=1e-6)
    np.testing.assert_allclose(hand_rot.T @ (right - hand), [-q, 0, 0], atol=1e-6)


def test_mounted_urdf_is_cached_by_content():
    first = mounted_robot_urdf()
    assert mounted_robot_urdf() == first
    robot = yourdfpy.URDF.load(str(first), build_scene_graph=True, load_meshes=False)
    mount = robot.joint_map["gripper_mount"]
    assert (mount.type, mount.parent, mount.child) == ("prismatic", "right_hand", "gripper_base")
    np.testing.assert_allclose(mount.origin, np.eye(4))
    np.testing.assert_allclose(mount.axis, [0, 0, 1])  # the sprung mount gives along the tool axis only
    assert (mount.limit.lower, mount.limit.upper) == (-WRIST_TRAVEL, 0.0)
    assert robot.base_link == "pedestal"
    assert {"left_plate", "right_plate", "tool_tip", "right_l6"} <= set(robot.link_map)
