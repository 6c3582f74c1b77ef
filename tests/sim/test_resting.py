"""Resting items stay put until a moving body touches them, then behave like any other."""

from __future__ import annotations

import numpy as np
import pytest

from pbtangle.config import SimConfig
from pbtangle.materials.staples import StapleMaterial
from pbtangle.sim.client import GRAVITY, physics_client
from pbtangle.sim.resting import RestingItems
from pbtangle.sim.world import World

STAPLES = StapleMaterial(pile_mass=1.0)
UPRIGHT = (0.0, 0.0, 0.0, 1.0)


@pytest.fixture
def world():
    with physics_client(SimConfig()) as client:
        client.createMultiBody(0, client.createCollisionShape(client.GEOM_PLANE))
        yield World(client, SimConfig())


def staples_at(world, *xyz, orientation=UPRIGHT):
    return STAPLES.create_items(world.client, np.array(xyz, dtype=float), np.array([orientation] * len(xyz)))


def height(world, body) -> float:
    return world.client.getBasePositionAndOrientation(body)[0][2]


def test_a_resting_item_holds_still_in_mid_air_and_falls_freely_once_woken(world):
    (body,) = staples_at(world, (0.0, 0.0, 0.5))
    resting = RestingItems(world.client, [body], movers=[], wake_travel=5e-4)
    resting.rest([body])
    world.step(100)
    assert height(world, body) == pytest.approx(0.5, abs=1e-12)
    resting.wake(body)
    world.step(100)
    # mass and gravity are back: a free fall of 0.1 s, integrated step by step
    assert height(world, body) - 0.5 == pytest.approx(0.5 * GRAVITY * 0.1**2, rel=0.02)
    assert world.client.getDynamicsInfo(body, -1)[0] == pytest.approx(STAPLES.item_mass)


def test_an_item_that_travels_wakes_the_resting_item_it_lands_on(world):
    below, above = staples_at(world, (0.0, 0.0, 0.3), (0.0, 0.0, 0.33))
    resting = RestingItems(world.client, [below, above], movers=[], wake_travel=5e-4)
    resting.rest([below])
    for _ in range(150):  # 'above' falls 30 mm onto 'below', which hangs in the air at rest
        world.step(1)
        resting()
    assert resting.woken == 1 and below in resting.awake
    world.step(100)
    assert height(world, below) < 0.29  # awake, it falls too


def test_an_item_at_rest_beside_a_resting_one_wakes_nothing(world):
    # two staples lying flat on the floor, 0.1 mm apart (inside the contact threshold): nothing travels
    z = 0.5 * STAPLES.wire_width * 1e-3 + 1e-5
    crown = STAPLES.crown * 1e-3
    flat = (np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4))
    a, b = staples_at(world, (0.0, 0.0, z), (crown + 1e-4, 0.0, z), orientation=flat)
    world.step(200)
    resting = RestingItems(world.client, [a, b], movers=[], wake_travel=5e-4)
    resting.rest([b])
    for _ in range(200):
        world.step(1)
        resting()
    assert resting.woken == 0 and resting.awake == [a]


def test_only_every_nth_call_checks(world):
    below, above = staples_at(world, (0.0, 0.0, 0.3), (0.0, 0.0, 0.31))
    resting = RestingItems(world.client, [below, above], movers=[], wake_travel=5e-4, every=1000)
    resting.rest([below])
    for _ in range(150):
        world.step(1)
        resting()
    assert resting.woken == 0


def test_an_item_that_has_come_to_rest_rests_again_unless_a_mover_touches_it(world):
    flat = (np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4))
    z = 0.5 * STAPLES.wire_width * 1e-3 + 2e-3  # 2 mm above the floor: it falls, lands and lies still
    (falling,) = staples_at(world, (0.0, 0.0, z), orientation=flat)
    resting = RestingItems(world.client, [falling], movers=[], wake_travel=5e-4, rest_after=50)
    for _ in range(300):
        world.step(1)
        resting()
    assert resting.awake == [] and world.client.getDynamicsInfo(falling, -1)[0] == 0.0

    (held,) = staples_at(world, (0.05, 0.0, z - 2e-3 + 1e-5), orientation=flat)
    floor = 0  # the plane: a mover touching the item keeps it awake however still it lies
    resting = RestingItems(world.client, [held], movers=[floor], wake_travel=5e-4, rest_after=50)
    for _ in range(300):
        world.step(1)
        resting()
    assert resting.awake == [held]


def test_items_that_came_to_rest_against_each_other_rest_again(world):
    """Both fell 2 mm (farther than wake_travel), so both count as having moved; once
    still they no longer do, and neither keeps the other awake."""
    flat = (np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4))
    crossed = (0.5, 0.5, 0.5, 0.5)
    z = 0.5 * STAPLES.wire_width * 1e-3 + 2e-3
    below = staples_at(world, (0.0, 0.0, z), orientation=flat)[0]
    above = staples_at(world, (0.0, 0.0, z + 1.5e-3), orientation=crossed)[0]
    resting = RestingItems(world.client, [below, above], movers=[], wake_travel=5e-4, rest_after=50)
    for _ in range(600):
        world.step(1)
        resting()
    assert resting.awake == []
    lying_on = height(world, above) - height(world, below)
    assert lying_on == pytest.approx(STAPLES.wire_width * 1e-3, abs=5e-5)  # one on the other, not beside it

def test_resting_items_do_not_pair_with_statics_until_one_wakes(world):
    """A pile of resting items costs no contact pairs; a woken item meets the floor and its neighbours again."""
    z = 0.5 * STAPLES.wire_width * 1e-3 + 1e-5
    flat = (np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4))
    a, b = staples_at(world, (0.0, 0.0, z), (0.0, STAPLES.wire_width * 1e-3 + 1e-4, z), orientation=flat)
    world.step(5)
    assert world.client.getContactPoints(bodyA=a, bodyB=b) and world.client.getContactPoints(bodyA=a, bodyB=0)
    resting = RestingItems(world.client, [a, b], movers=[], wake_travel=5e-4)
    resting.rest([a, b])
    world.step(1)
    assert world.client.getContactPoints(bodyA=a) == () and world.client.getContactPoints(bodyA=b) == ()
    resting.wake(a)
    world.step(1)
    assert world.client.getContactPoints(bodyA=a, bodyB=b) and world.client.getContactPoints(bodyA=a, bodyB=0)


@pytest.mark.parametrize("wake_force", [None, 0.02])
def test_an_item_pressed_onto_a_resting_one_wakes_it_by_force(world, wake_force):
    """Pressed down at 0.1 N onto a resting staple, an item cannot travel far enough to
    wake it; the press wakes it, so resting items never make a wall."""
    flat = (np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4))
    crossed = (0.5, 0.5, 0.5, 0.5)
    z = 0.5 * STAPLES.wire_width * 1e-3 + 1e-5
    below = staples_at(world, (0.0, 0.0, z), orientation=flat)[0]
    above = staples_at(world, (0.0, 0.0, z + STAPLES.wire_width * 1e-3 + 1e-5), orientation=crossed)[0]
    world.step(200)
    resting = RestingItems(world.client, [below, above], movers=[], wake_travel=5e-4, wake_force=wake_force)
    resting.rest([below])
    for _ in range(200):
        world.client.applyExternalForce(above, -1, [0.0, 0.0, -0.1], world.client.getBasePositionAndOrientation(above)[0], world.client.WORLD_FRAME)
        world.step(1)
        resting()
    assert (below in resting.awake) == (wake_force is not None)


@pytest.mark.parametrize("rest_below", [0.2, 0.4])
def test_only_items_below_the_pile_top_rest_again(world, rest_below):
    """Above the pile's top, still items stay awake: a staple that hangs still from
    staples the plates hold, during the hold before the reading, stays free to drop.
    (Weightless here, the two are still, pressed against each other in mid-air.)"""
    client = world.client
    client.setGravity(0.0, 0.0, 0.0)
    flat = (np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4))
    crossed = (0.5, 0.5, 0.5, 0.5)
    z = 0.3
    a = staples_at(world, (0.0, 0.0, z), orientation=flat)[0]
    b = staples_at(world, (0.0, 0.0, z + STAPLES.wire_width * 1e-3), orientation=crossed)[0]

    def press() -> None:  # b pressed onto a, a onto b: in contact, and still
        for body, sign in ((a, 1.0), (b, -1.0)):
            client.applyExternalForce(body, -1, [0.0, 0.0, sign * 1e-3], client.getBasePositionAndOrientation(body)[0], client.WORLD_FRAME)

    resting = RestingItems(client, [a, b], movers=[], wake_travel=5e-4, rest_after=50, rest_below=rest_below)
    world.step(10, before=press)
    assert world.client.getContactPoints(bodyA=a, bodyB=b)
    for _ in range(300):
        world.step(1, before=press)
        resting()
    assert sorted(resting.awake) == ([] if rest_below > z else sorted([a, b]))
