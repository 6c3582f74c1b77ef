"""Resting items stay put until a moving body touches them, then behave like any other."""

from __future__ import annotations

import numpy as np
import pytest

from pbtangle.config import SimConfig, build, resolve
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


def test_without_resting_every_item_counts_as_awake(world):
    items = staples_at(world, (0.0, 0.0, 0.3), (0.05, 0.0, 0.3))
    resting = RestingItems(world.client, items, movers=[], wake_travel=5e-4)
    world.step(1)
    resting()
    assert resting.most_awake == 2 and resting.checks == 0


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


@pytest.fixture
def herb(compose_config):
    return build(resolve(compose_config(["material=plastic_herb"])).material)


def strands_at(world, herb, *xyz):
    return herb.create_items(world.client, np.array(xyz, dtype=float), np.array([UPRIGHT] * len(xyz)))


def points(client, body) -> np.ndarray:
    links = client.getLinkStates(body, range(client.getNumJoints(body)))
    return np.array([client.getBasePositionAndOrientation(body)[0], *(state[0] for state in links)])


def resting_strands(world, herb, items, **rules):
    return RestingItems(world.client, items, movers=[], wake_travel=5e-4, hold_shape=lambda bodies: herb.command_joints(world.client, bodies), **rules)


def test_a_resting_strand_holds_every_link_still_in_mid_air_and_falls_whole_once_woken(world, herb):
    client = world.client
    (strand,) = strands_at(world, herb, (0.0, 0.0, 0.5))
    client.resetJointState(strand, 0, 0.3)  # bent at one node: its motor would straighten it
    mass = sum(client.getDynamicsInfo(strand, link)[0] for link in range(-1, client.getNumJoints(strand)))
    resting = resting_strands(world, herb, [strand])
    resting.rest([strand])
    lay = points(client, strand)
    world.step(100)
    assert np.array_equal(points(client, strand), lay)
    resting.wake(strand)
    world.step(100)
    fallen = lay[:, 2] - points(client, strand)[:, 2]
    assert fallen.min() > 0.9 * 0.5 * GRAVITY * 0.1**2  # every link falls: weight and motors are back
    assert client.getJointState(strand, 0)[0] < 0.25  # springing back straight
    assert sum(client.getDynamicsInfo(strand, link)[0] for link in range(-1, client.getNumJoints(strand))) == pytest.approx(mass)


def test_a_strand_landing_on_a_resting_one_wakes_it(world, herb):
    below, above = strands_at(world, herb, (0.0, 0.0, 0.3), (0.0, 0.0, 0.3 + herb.size + 0.01))
    world.client.resetBasePositionAndOrientation(above, [0.0, 0.0, 0.3 + herb.size + 0.01], [0.7071068, 0.0, 0.0, 0.7071068])
    resting = resting_strands(world, herb, [below, above])
    resting.rest([below])
    for _ in range(250):
        world.step(1)
        resting()
    assert resting.woken == 1 and below in resting.awake


def test_jointed_items_stay_awake_without_a_way_to_hold_their_shape_again(world, herb):
    (strand,) = strands_at(world, herb, (0.0, 0.0, 0.5))
    resting = RestingItems(world.client, [strand], movers=[], wake_travel=5e-4)
    resting.rest([strand])
    assert resting.awake == [strand]


def test_an_item_s_travel_is_that_of_its_farthest_moved_point():
    """A strand dragged by one end hardly moves its base: its end's travel counts."""
    then = np.zeros((2, 3, 3))  # a rigid item (its base, repeated) and a strand (base and two links)
    now = np.array([[[0.0, 0.0, 1e-4]] * 3, [[0.0, 0.0, 0.0], [1e-4, 0.0, 0.0], [0.0, 2e-3, 0.0]]])
    assert RestingItems._farthest(now, then) == pytest.approx([1e-4, 2e-3])


def test_a_strand_does_not_rest_again_once_awake(world, herb):
    """Unlike a staple (above), a strand that falls, lands and lies still stays awake: a
    pinched stem that rested and woke over and over blew a pick up (module docstring)."""
    client = world.client
    (strand,) = strands_at(world, herb, (0.0, 0.0, 0.5))
    client.resetBasePositionAndOrientation(strand, [0.0, 0.0, herb.size / 2 + 0.002], [0.7071068, 0.0, 0.0, 0.7071068])
    resting = resting_strands(world, herb, [strand], rest_after=50)
    for _ in range(600):
        world.step(1)
        resting()
    assert resting.awake == [strand] and resting.checks == 600


def test_a_resting_strand_wakes_when_a_strand_it_lay_on_moves_away(world, herb):
    """Nothing touches it any more, yet it must not float where its support was."""
    client = world.client
    along_x, along_y = [0.0, 0.7071068, 0.0, 0.7071068], [-0.7071068, 0.0, 0.0, 0.7071068]
    below, above = strands_at(world, herb, (0.0, 0.0, 0.03), (0.0, 0.0, 0.06))
    client.resetBasePositionAndOrientation(below, [0.0, 0.0, 0.03], along_x)
    client.resetBasePositionAndOrientation(above, [0.0, 0.0, 0.06], along_y)
    world.step(500)  # both land, one across the other
    resting = resting_strands(world, herb, [below, above])
    resting.rest([above])
    client.resetBasePositionAndOrientation(below, [0.3, 0.0, 0.03], along_x)  # pulled away from under it
    world.step(1)
    resting()
    assert resting.woken == 1 and above in resting.awake
