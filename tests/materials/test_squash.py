"""An item's squash: a spring and damper in the plates' contacts, declared whole or not at all."""

from __future__ import annotations

import pytest

from pbtangle.config import ConfigError, GripperConfig, RobotConfig, SimConfig
from pbtangle.materials.squash import check_squash
from pbtangle.sim.client import physics_client
from pbtangle.sim.robot import Robot
from pbtangle.sim.world import World

RESTING_OVERLAP = 1e-5  # m: Bullet's overlap in a resting rigid contact (measured: a sphere on a slab, with or without a squash)


def test_a_squash_is_a_whole_spring_or_none():
    check_squash(None, None)
    check_squash(1e5, 50.0)
    with pytest.raises(ConfigError, match=r"^material\.squash_stiffness: .*squash_damping"):
        check_squash(1e5, None)
    with pytest.raises(ConfigError, match=r"^material\.squash_stiffness: .*squash_damping"):
        check_squash(None, 50.0)
    with pytest.raises(ConfigError, match=r"^material\.squash_stiffness: -1"):
        check_squash(-1.0, 50.0)
    with pytest.raises(ConfigError, match=r"^material\.squash_damping: 0"):
        check_squash(1e5, 0.0)


def test_a_body_pressed_on_a_squashing_surface_sinks_by_force_over_stiffness():
    """What the plates' contact stiffness means: under a steady press F a body touching at one
    point overlaps by F / k, beyond the 0.01 mm that Bullet leaves in every resting contact."""
    stiffness, press = 1e5, 6.5
    with physics_client(SimConfig()) as client:
        client.setGravity(0, 0, -9.81)
        slab = client.createMultiBody(0, client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.05, 0.05, 0.01]), basePosition=[0, 0, -0.01])
        client.changeDynamics(slab, -1, contactStiffness=stiffness, contactDamping=50.0)
        block = client.createMultiBody(0.01, client.createCollisionShape(client.GEOM_SPHERE, radius=0.005), basePosition=[0, 0, 0.005])
        for _ in range(500):
            client.applyExternalForce(block, -1, [0, 0, -press], [0, 0, 0.005], client.WORLD_FRAME)
            client.stepSimulation()
        depth = -min(cp[8] for cp in client.getContactPoints(bodyA=block, bodyB=slab))
    assert depth - RESTING_OVERLAP == pytest.approx((press + 0.01 * 9.81) / stiffness, rel=0.02)


def test_the_plates_take_the_material_s_squash_and_stay_rigid_without_one():
    with physics_client(SimConfig()) as client:
        robot = Robot(World(client, SimConfig()), RobotConfig(name="sawyer_actobotics"), GripperConfig())
        plate = robot.plate_joints[0]
        robot.set_plate_surface(0.5, None, None)
        assert client.getDynamicsInfo(robot.body, plate)[1] == pytest.approx(0.5)
        rigid = client.getDynamicsInfo(robot.body, plate)[8:10]
        robot.set_plate_surface(0.5, 1e5, 50.0)
        damping, stiffness = client.getDynamicsInfo(robot.body, plate)[8:10]
    assert (stiffness, damping) == (pytest.approx(1e5), pytest.approx(50.0))
    assert rigid != (damping, stiffness)
