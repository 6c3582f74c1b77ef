"""Pouring, settling and vibrating a staple pile keeps every item in the box and apart;
herb strands are poured lying side by side; re-forming a herb pile tips it out onto the open area."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from pbtangle.config import SceneConfig, SimConfig, build, resolve
from pbtangle.experiment import stage
from pbtangle.materials.pile import JAM_DEPTH, POUR_GAP, Pile, item_points, lying_slots, pour, reform, wave_grid
from pbtangle.materials.herbs import HerbMaterial
from pbtangle.materials.staples import StapleMaterial
from pbtangle.sim.assets import resource_dir
from pbtangle.sim.client import physics_client
from pbtangle.sim.scene import build_scene, container_for, reform_geometry
from pbtangle.sim.world import World


def load_material(name: str) -> dict:
    """A material config's fields, read straight from its file (its Hydra defaults list is not one)."""
    fields = OmegaConf.to_container(OmegaConf.load(resource_dir("conf") / "material" / f"{name}.yaml"))
    fields.pop("defaults", None)
    return fields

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


STAPLE_REFERENCE = Path(__file__).parent / "data" / "staple_pour_reference.npz"  # poured with friction as pair coefficients


@pytest.mark.parametrize("mass, seed", [(1.0, 7), (15.0, 2)])  # one wave; three waves
def test_staple_pour_is_bit_identical_to_the_reference(mass, seed):
    with physics_client(SIM) as client, np.load(STAPLE_REFERENCE) as reference:
        world = World(client, SIM)
        scene = build_scene(client, SCENE)
        snapshot = pour(world, scene.container, StapleMaterial(pile_mass=mass), SIM, np.random.default_rng(seed)).snapshot()
        assert np.array_equal(snapshot.positions, reference[f"positions_{mass:g}g_seed{seed}"])
        assert np.array_equal(snapshot.orientations, reference[f"orientations_{mass:g}g_seed{seed}"])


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


# --- re-forming a herb pile on the open area (SPEC 3) -----------------------------------

HERB_AREA = SceneConfig(name="herb_area", kind="open_area", reform_box=[180.0, 135.0, 70.0])  # SPEC 5, E1


def small_herb_pile() -> HerbMaterial:
    herbs = {k: v for k, v in load_material("plastic_herb").items() if k != "_target_"}
    return HerbMaterial(**{**herbs, "pile_mass": 4.5})  # 4 strands: ~9 s a re-form


def reformed_pile(seed: int):
    """(final item points, formation, hinge y, area container) of a pile re-formed in a fresh world."""
    with physics_client(SIM) as client:
        world = World(client, SIM)
        scene = build_scene(client, HERB_AREA)
        pile = reform(world, scene, small_herb_pile(), SIM, np.random.default_rng(seed))
        points = np.concatenate([item_points(client, b) for b in pile.bodies])
        parked = client.getAABB(scene.reform.body, scene.reform.joint)[1][2]
        return points, pile, scene, parked, worst_overlap(client, pile.bodies)


@pytest.fixture(scope="module")
def reformed():
    return reformed_pile(seed=5)


def test_reformed_pile_lies_settled_on_the_area_clear_of_the_box(reformed):
    points, pile, scene, parked, overlap = reformed
    formation = pile.formation
    assert len(pile.bodies) == 4 and pile.container is scene.container
    assert formation.settled and formation.escaped == 0 and formation.left_in_box == 0
    assert formation.max_speed < SIM.blowup_speed
    assert np.all(scene.container.contains(points, margin=0.002))  # every link on the area
    assert points[:, 2].min() > scene.container.floor_z - 0.002 and formation.height < 0.06
    assert np.all(points[:, 1] < scene.reform.hinge[1])  # outside the upright box's footprint: it was tipped out
    # About the area's centre, where FP aims (measured 7 mm off; aimed as before this test, 51 mm, and 56 mm for 30 g)
    assert np.linalg.norm(points[:, :2].mean(axis=0) - scene.container.centre[:2]) < 0.025
    assert parked < -0.1  # the emptied box is parked under the floor
    assert overlap < 0.5 * small_herb_pile().thinnest_feature
    assert formation.pour_time > 0 and formation.tip_time >= 1.5 - 1e-6 and formation.footprint[0] > 0.05


def test_the_same_rng_reforms_the_same_pile(reformed):
    again, *_ = reformed_pile(seed=5)
    assert np.array_equal(again, reformed[0])


# --- pouring elongated items lying side by side -------------------------------------------


def test_staples_are_compact_and_strands_fit_three_a_wave_lying_in_the_e1_box():
    assert not hasattr(STAPLES, "footprint")  # staples keep their random orientations on the grid
    herbs = small_herb_pile()
    length, width = herbs.footprint
    assert 0.12 < length <= herbs.size + 1e-9 and 2 * herbs.stem_radius * 1e-3 < width < 0.5 * length
    box = reform_geometry(HERB_AREA)[1]
    slots = lying_slots(box, herbs.footprint)
    assert slots.along == 0 and len(slots.offsets) == 3 and slots.yaw_jitter > 0.02
    assert len(wave_grid(box, herbs.size)) == 1  # the grid by largest extent holds one
    # Every slot's box, turned by the largest jitter, lies inside and clear of its neighbours.
    j = slots.yaw_jitter
    along = length * np.cos(j) + width * np.sin(j) + slots.slack_along
    across = length * np.sin(j) + width * np.cos(j)
    assert along <= box.inner[0] - 2 * POUR_GAP + 1e-9
    assert np.all(np.abs(slots.offsets) + across / 2 + slots.slack_across / 2 <= box.inner[1] / 2 - POUR_GAP + 1e-9)
    assert np.all(np.diff(slots.offsets) >= across + POUR_GAP - 1e-9)
    assert lying_slots(container_for(SCENE), herbs.footprint) is None  # 139 mm strands do not lie in a 128 mm box


def lying_pour(seed: int):
    """(waves, every link point, overlap, box) of the small herb pile poured into the E1 re-forming box."""
    herbs, waves = small_herb_pile(), []
    create = herbs.create_items
    herbs.create_items = lambda client, xyz, q: waves.append(len(xyz)) or create(client, xyz, q)
    with physics_client(SIM) as client:
        world = World(client, SIM)
        scene = build_scene(client, HERB_AREA)
        scene.reform.place(client)
        pile = pour(world, scene.reform.container, herbs, SIM, np.random.default_rng(seed))
        points = np.concatenate([item_points(client, b) for b in pile.bodies])
        return waves, points, worst_overlap(client, pile.bodies), scene.reform.container


def test_strands_poured_lying_stay_inside_apart_and_repeat():
    waves, points, overlap, box = lying_pour(seed=1)
    assert waves == [3, 1]  # 4 strands: a full wave of 3, then 1
    assert np.all(box.contains(points, margin=0.002))  # every link inside the box, above its floor
    assert points[:, 2].max() < box.floor_z + box.inner[2]
    assert overlap < 0.5 * small_herb_pile().thinnest_feature
    again = lying_pour(seed=1)
    assert again[0] == waves and np.array_equal(again[1], points)


def test_a_lobe_wedged_into_a_stem_as_the_pile_formed_is_freed_and_the_pile_keeps_still_at_the_grip_s_steps(compose_config):
    """Seed 0's first 1.5 g wild rocket pile settled with a lobe 0.53 mm into a stem (the lobes
    are 0.5 mm thick), wedged there by friction.  Left so, the grip's finer steps shot a strand
    off at 3.5 m/s within 130 ms with the robot parked above, and every pick of E6's smoke on
    it blew up (docs/herb_physics.md, "Wedged items").  Freed, no part lies deeper in another
    than half the thinnest feature, and the pile keeps still.  The links' own inertia across
    them (``material.bend_inertia=1``, as when the wedge was found) forms that pile; at the
    default the strands land otherwise, without a wedge."""
    overrides = ["material=wild_rocket", "scene=herb_area", "material.pile_mass=1.5", "material.bend_inertia=1"]
    run = resolve(compose_config(overrides))
    material = build(run.material)
    with stage(run) as st:
        pile = reform(st.world, st.scene, material, run.sim, np.random.default_rng([0, 1, 0, 0]))
        assert pile.jams_freed > 0
        assert not pile.wedged_links(JAM_DEPTH * material.thinnest_feature)
        fastest = 0.0
        with st.world.refined(run.sim.grip_refinement):
            for _ in range(40):
                st.robot.step(st.world.steps_for(0.005))
                fastest = max(fastest, float(pile.speeds().max()))
    assert fastest < 0.05
