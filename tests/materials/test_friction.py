"""Per-body friction values give the configured pair coefficients under Bullet's product rule."""

from __future__ import annotations

import pytest

from pbtangle.config import ConfigError, SimConfig
from pbtangle.materials.friction import check_pair, item_surface, plate_surface
from pbtangle.sim.client import physics_client


def slides(lower_friction: float, upper_friction: float, push: float) -> bool:
    """Whether a 1 kg block on a slab, pushed sideways by ``push`` x its weight, slides."""
    with physics_client(SimConfig()) as client:
        client.setPhysicsEngineParameter(contactBreakingThreshold=0.02)
        slab = client.createMultiBody(0, client.createCollisionShape(client.GEOM_BOX, halfExtents=[1, 1, 0.01]), basePosition=[0, 0, -0.01])
        block = client.createMultiBody(1.0, client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.05] * 3), basePosition=[0, 0, 0.05])
        client.changeDynamics(slab, -1, lateralFriction=lower_friction)
        client.changeDynamics(block, -1, lateralFriction=upper_friction)
        for _ in range(200):
            client.stepSimulation()
        for _ in range(500):
            client.applyExternalForce(block, -1, [push * 9.81, 0, 0], [0, 0, 0.05], client.WORLD_FRAME)
            client.stepSimulation()
        return client.getBasePositionAndOrientation(block)[0][0] > 0.01


@pytest.mark.parametrize("mu", [0.3, 0.5])
def test_two_items_slide_at_the_item_coefficient(mu):
    surface = item_surface(mu)
    assert not slides(surface, surface, 0.9 * mu)
    assert slides(surface, surface, 1.1 * mu)


def test_an_item_slides_on_a_plate_at_the_plate_coefficient():
    item_item, item_plate = 0.5, 0.3
    plate, item = plate_surface(item_item, item_plate), item_surface(item_item)
    assert not slides(plate, item, 0.9 * item_plate)
    assert slides(plate, item, 1.1 * item_plate)


def test_bad_coefficients_name_their_field():
    with pytest.raises(ConfigError, match="material.friction"):
        check_pair(0.0, 0.4)
    with pytest.raises(ConfigError, match="material.plate_friction"):
        check_pair(0.5, -0.1)
