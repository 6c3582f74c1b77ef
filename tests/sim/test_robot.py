"""The arm reaches top-down poses across the picking area; the plates reach their aperture."""

from __future__ import annotations

import contextlib

import math

import numpy as np
import pytest

from pbtangle.config import ConfigError, GripperConfig, RobotConfig, SimConfig
from pbtangle.sim.client import physics_client
from pbtangle.sim.robot import PlateGeometry, Robot, travel_fractions
from pbtangle.sim.world import World

GRIPPER_MASS = 0.130  # kg, urdf/actobotics_gripper.urdf


@pytest.fixture(scope="module")
def robot():
    with physics_client(SimConfig()) as client:
        yield Robot(World(client, SimConfig()), RobotConfig(name="sawyer_actobotics"), GripperConfig())


def test_plate_geometry_comes_from_the_urdf():
    plates = PlateGeometry.from_urdf()
    assert plates.max_aperture == pytest.approx(0.07112)
    assert (plates.thickness, plates.width, plates.length) == pytest.approx((0.003, 0.025, 0.040))


@pytest.mark.parametrize("x", [0.50, 0.65, 0.80])
@pytest.mark.parametrize("y", [-0.15, 0.0, 0.15])
@pytest.mark.parametrize("yaw", [0.0, math.pi / 2, 2.6])
def test_ik_reaches_top_down_poses_across_the_area(robot, x, y, yaw):
    robot.move_above(x, y, 0.80, yaw, 0.04)
    position, rotation = robot.tool_pose()
    assert np.linalg.norm(position - [x, y, 0.80]) < 1e-3
    tilt = math.degrees(math.acos(-rotation[2, 2]))
    assert tilt < 1.0
    opening = math.atan2(rotation[1, 0], rotation[0, 0])
    folded = math.degrees((opening - yaw + math.pi / 2) % math.pi - math.pi / 2)  # plates are symmetric
    assert abs(folded) < 1.0


@pytest.mark.parametrize("aperture", [0.010, 0.040, 0.070])
def test_commanded_aperture_is_reached_in_free_space(robot, aperture):
    robot.move_above(0.65, 0.0, 0.95, 0.0, 0.071)
    robot.open_to(0.071)
    robot.drive_plates(aperture / 2, robot.gripper.plate_speed, robot.gripper.plate_force)
    robot.world.step(robot.world.steps_for(0.5))
    assert abs(robot.aperture() - aperture) < 0.5e-3


def test_vertical_move_follows_the_line(robot):
    robot.move_above(0.65, 0.05, 0.90, 0.3, 0.04)
    robot.move_vertical(0.82, 0.1)
    robot.world.step(50)
    position, _ = robot.tool_pose()
    assert np.linalg.norm(position - [0.65, 0.05, 0.82]) < 1e-3


@pytest.mark.parametrize("refined", [False, True], ids=["1 ms steps", "grip substeps"])
def test_the_sprung_mount_gives_instead_of_pressing_harder_than_the_limit(refined):
    """Lowered 5 mm past the top of a rigid block, the plates stop on it, bearing about the press limit, and the mount gives.

    At the grip's finer steps too: the mount's motor, commanded at 1 ms, is commanded
    again when the step changes (it pressed 8 times the limit before it was).
    """
    sim = SimConfig()
    with physics_client(sim) as client, contextlib.ExitStack() as grip:
        world = World(client, sim)
        arm = Robot(world, RobotConfig(name="sawyer_actobotics", press_limit=10.0), GripperConfig())
        top = 0.80
        block = client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.05, 0.05, 0.01])
        client.createMultiBody(0, block, basePosition=[0.65, 0.0, top - 0.01])
        arm.move_above(0.65, 0.0, top + 0.003, 0.0, 0.04)
        if refined:
            grip.enter_context(world.refined(sim.grip_refinement))
        forces = []
        arm.move_vertical(top - 0.005, 0.05, after=lambda: forces.append(arm.plate_vertical_force()))
        arm.step(world.steps_for(0.1))
        assert arm.tool_pose()[0][2] == pytest.approx(top, abs=1e-4)
        assert arm.wrist_give() == pytest.approx(0.005, abs=2e-4)
        assert arm.plate_vertical_force() == pytest.approx(10.0 + 9.81 * GRIPPER_MASS, rel=0.05)
        # The impact's impulse beyond the steady press is at most the gripper's momentum (0.13 kg
        # at 5 cm/s): the arm's inertia never hits the block (rigidly mounted, 260-470 N in a 1 ms step).
        steady = 10.0 + 9.81 * GRIPPER_MASS
        assert (max(forces) - steady) * world.time_step < GRIPPER_MASS * 0.05
        arm.move_vertical(top + 0.01, 0.2)
        arm.step(world.steps_for(0.1))
        assert arm.wrist_give() == pytest.approx(0.0, abs=1e-5)
        assert arm.tool_pose()[0][2] == pytest.approx(top + 0.01, abs=2e-4)


def test_the_servo_closes_at_its_no_load_speed_and_stalls_with_its_stall_force(robot):
    """Along the speed-force line: free plates close at the servo's speed; on a rigid block each presses the stall force."""
    client, world, gripper = robot.client, robot.world, robot.gripper
    robot.move_above(0.65, 0.0, 0.90, 0.0, 0.06)
    cube = client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.01] * 3)
    block = client.createMultiBody(0, cube, basePosition=[0.65, 0.0, 0.92])
    speeds = []
    try:
        with world.refined(world.settings.grip_refinement):
            robot.close(after=lambda: speeds.append([-client.getJointState(robot.body, j)[1] for j in robot.plate_joints]))
            robot.step(world.steps_for(0.05))
            forces = robot.plate_normal_force()
            aperture = robot.aperture()
        robot.open_to(0.06)
    finally:
        client.removeBody(block)
    speeds = np.array(speeds)
    assert speeds.max() <= gripper.plate_speed * 1.01  # the line brakes a plate beyond the no-load speed
    assert np.median(speeds[: len(speeds) // 2]) == pytest.approx(gripper.plate_speed, rel=0.02)
    assert aperture == pytest.approx(0.020, abs=1e-4)
    assert forces == pytest.approx([0.5 * gripper.squeeze_force] * 2, rel=0.02)


def test_a_grip_step_too_long_for_the_servo_is_refused():
    sim = SimConfig(grip_substeps=1)
    with physics_client(sim) as client, pytest.raises(ConfigError, match="sim.grip_substeps"):
        Robot(World(client, sim), RobotConfig(name="sawyer_actobotics"), GripperConfig())


@pytest.mark.parametrize("distance", [0.045, 0.004, 1e-4])
def test_straight_moves_speed_up_and_slow_down_within_the_arm_limits(distance):
    """The trapezoid never exceeds the speed or the acceleration, and ends exactly at the target, at rest."""
    dt, speed, acceleration = 1.25e-4, 0.2, 1.0
    covered = travel_fractions(distance, speed, acceleration, dt) * distance
    velocity = np.diff(np.concatenate([[0.0], covered])) / dt
    assert covered[-1] == pytest.approx(distance) and np.all(velocity >= 0)
    assert velocity.max() <= speed + 1e-9
    assert np.abs(np.diff(np.concatenate([[0.0], velocity, [0.0]]))).max() / dt <= acceleration * 1.01
