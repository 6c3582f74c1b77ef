"""The stepping clock and its grip refinement."""

from __future__ import annotations

import dataclasses

import numpy as np

from pbtangle.config import SimConfig
from pbtangle.sim.client import physics_client
from pbtangle.sim.world import World


def overlap_escape_speed(split_impulse: bool) -> tuple[float, float]:
    """A 0.1 g wire created 0.2 mm into a static floor, one refined step: its speed and its overlap after.

    Both are maximal-coordinate bodies: Bullet splits the impulse only between those (the
    plates and the containers are multibodies, whose contacts it never splits; measured).
    """
    sim = dataclasses.replace(SimConfig(), grip_split_impulse=split_impulse)
    with physics_client(sim) as client:
        world = World(client, sim)
        floor = client.createMultiBody(0, client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.05, 0.05, 0.01]), basePosition=[0, 0, -0.01], useMaximalCoordinates=True)
        wire = client.createMultiBody(
            1e-4, client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.006, 0.0004, 0.0003]), basePosition=[0, 0, 0.0001], useMaximalCoordinates=True
        )
        with world.refined(sim.grip_refinement):
            world.step(1)
        speed = float(np.linalg.norm(client.getBaseVelocity(wire)[0]))
        client.performCollisionDetection()
        overlap = max([0.0, *(-cp[8] for cp in client.getContactPoints(bodyA=wire, bodyB=floor))])
    return speed, overlap


def test_split_impulse_in_the_grip_undoes_an_overlap_without_throwing_the_item():
    thrown, _ = overlap_escape_speed(split_impulse=False)
    moved, left = overlap_escape_speed(split_impulse=True)
    assert thrown > 0.5  # Bullet's default: the overlap is undone by a speed that stays in the wire (m/s)
    assert moved < 0.05 and left < 0.2e-3  # split: pushed out, not launched


def jointed_overlap_speed(erp_ramp: float) -> tuple[float, float]:
    """A 0.04 g herb-like link (a multibody) created 0.2 mm into a floor, 30 ms of grip steps: its top speed and its overlap after.

    Split impulse never acts on multibodies, so the overlap is undone at ERP x depth / step.
    """
    sim = dataclasses.replace(SimConfig(), grip_erp_ramp=erp_ramp)
    with physics_client(sim) as client:
        world = World(client, sim)
        floor = client.createMultiBody(0, client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.05, 0.05, 0.01]), basePosition=[0, 0, -0.01])
        link = client.createMultiBody(4e-5, client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.005, 0.0011, 0.0011]), basePosition=[0, 0, 0.0009])
        fastest = 0.0
        with world.refined(sim.grip_refinement):
            for _ in range(world.steps_for(0.03)):
                world.step(1)
                fastest = max(fastest, float(np.linalg.norm(client.getBaseVelocity(link)[0])))
        client.performCollisionDetection()
        overlap = max([0.0, *(-cp[8] for cp in client.getContactPoints(bodyA=link, bodyB=floor))])
    return fastest, overlap


def test_the_grip_s_erp_ramp_undoes_a_jointed_item_s_overlap_without_a_kick():
    kicked, _ = jointed_overlap_speed(erp_ramp=0.0)
    eased, left = jointed_overlap_speed(erp_ramp=0.025)
    assert kicked > 0.5  # 0.8 x 0.2 mm / 0.125 ms = 1.3 m/s at once (m/s)
    assert eased < 0.1 and left < 0.02e-3
