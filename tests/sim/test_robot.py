"""The arm reaches top-down poses across the picking area; the plates reach their aperture."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pbtangle.config import GripperConfig, RobotConfig, SimConfig
from pbtangle.sim.client import physics_client
from pbtangle.sim.robot import PlateGeometry, Robot
from pbtangle.sim.world import World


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
    robot.drive_plates(aperture / 2, robot.gripper.plate_speed, 0.5 * robot.gripper.squeeze_force)
    robot.world.step(robot.world.steps_for(0.5))
    assert abs(robot.aperture() - aperture) < 0.5e-3


def test_vertical_move_follows_the_line(robot):
    robot.move_above(0.65, 0.05, 0.90, 0.3, 0.04)
    robot.move_vertical(0.82, 0.1)
    robot.world.step(50)
    position, _ = robot.tool_pose()
    assert np.linalg.norm(position - [0.65, 0.05, 0.82]) < 1e-3
