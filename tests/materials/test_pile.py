"""Pouring, settling and vibrating a staple pile keeps every item in the box and apart."""

from __future__ import annotations

import numpy as np
import pytest
from omegaconf import OmegaConf

from pbtangle.config import SceneConfig, SimConfig
from pbtangle.materials.pile import Pile, pour, wave_grid
from pbtangle.materials.herbs import HerbMaterial
from pbtangle.materials.staples import StapleMaterial
from pbtangle.sim.assets import resource_dir
from pbtangle.sim.client import physics_client
from pbtangle.sim.scene import build_scene, container_for
from pbtangle.sim.world import World


def load_material(name: str) -> dict:
    return OmegaConf.to_container(OmegaConf.load(resource_dir("conf") / "material" / f"{name}.yaml"))

SCENE = SceneConfig(name="staple_box")
SIM = SimConfig()
STAPLES = StapleMaterial(pile_mass=4.0)


def worst_overlap(client, bodies) -> float:
    """Deepest overlap (m) of any item with anything."""
    depths = [-cp[8] for b in bodies for cp in client.getContactPoints(bodyA=b)]
    return max([0.0, *depths])


@pytest.fixture(scope="module")
def poured():
    with physics_client(SimConfig()) as client:
        world = World(client, SimConfig())
        scene = build_scene(client, SCENE)
        pile = pour(world, scene.container, STAPLES, SIM, np.random.default_rng(3))
        yield world, scene, pile


def test_wave_grid_stays_inside_the_box():
    container = container_for(SCENE)
    grid = wave_grid(container, STAPLES.size)
    half = container.inner[:2] / 2 - STAPLES.size / 2
    assert len(grid) > 20
    assert np.all(np.abs(grid - container.centre[:2]) <= half + 1e-9)


def test_poured_pile_is_complete_settled_and_inside(poured):
    world, scene, pile = poured
    assert len(pile.bodies) == STAPLES.item_count()
    assert pile.escaped() == 0
    assert pile.speeds().max() < SIM.settle_speed
    assert pile.top_z() - scene.container.floor_z < 0.015


def test_no_item_sinks_into_the_floor_or_another_item(poured):
    world, scene, pile = poured
    assert worst_overlap(world.client, pile.bodies) < 0.2 * STAPLES.thinnest_feature


def test_vibration_repacks_without_losing_or_sinking_items(poured):
    world, scene, pile = poured
    before = pile.positions()
    result = pile.vibrate(SCENE, SIM, np.random.default_rng(0))
    assert result.settled
    assert pile.escaped() == 0
    assert np.abs(pile.positions() - before).max() > 1e-4  # the shaking moved something
    assert worst_overlap(world.client, pile.bodies) < 0.2 * STAPLES.thinnest_feature


def test_rebuilt_pile_replays_identically(poured):
    world, scene, pile = poured
    snapshot = pile.snapshot()
    finals = []
    for _ in range(2):
        with physics_client(SimConfig()) as client:
            fresh_world = World(client, SimConfig())
            fresh_scene = build_scene(client, SCENE)
            rebuilt = Pile.rebuild(fresh_world, fresh_scene.container, STAPLES, snapshot)
            assert np.allclose(rebuilt.positions(), snapshot.positions)
            rebuilt.vibrate(SCENE, SIM, np.random.default_rng(11))
            finals.append(rebuilt.positions())
    assert np.array_equal(finals[0], finals[1])


def test_snapshot_keeps_the_joint_state_of_multibody_items():
    herbs = HerbMaterial(**{k: v for k, v in load_material("plastic_herb").items() if k != "_target_"})
    positions = np.array([[0.60, 0.0, 0.9], [0.70, 0.0, 0.9]])
    orientations = np.array([[0.0, 0.0, 0.0, 1.0]] * 2)
    with physics_client(SIM) as client:
        world = World(client, SIM)
        bodies = herbs.create_items(client, positions, orientations)
        for body in bodies:
            for joint in range(client.getNumJoints(body)):
                client.resetJointState(body, joint, 0.01 * (joint + 1), 0.0)
        snapshot = Pile(world, container_for(SCENE), bodies, herbs.item_masses(2)).snapshot()
    with physics_client(SIM) as client:
        rebuilt = Pile.rebuild(World(client, SIM), container_for(SCENE), herbs, snapshot)
        for body in rebuilt.bodies:
            angles = [client.getJointState(body, j)[0] for j in range(client.getNumJoints(body))]
            assert angles == pytest.approx([0.01 * (j + 1) for j in range(len(angles))])
