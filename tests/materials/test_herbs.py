"""Herb strands: link counts within PyBullet's limit, masses as configured, contacts, a settling pile, a short run, soft leaves."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pbtangle.config import MM, ConfigError, SceneConfig, SimConfig, build, resolve
from pbtangle.experiment import one_trial, run_trials, stage
from pbtangle.materials.herbs import MAX_LINKS, SOFT_LEAF_NODES, HerbMaterial
from pbtangle.materials.pile import Pile, body_speed, pour
from pbtangle.sim import soft
from pbtangle.sim.client import physics_client
from pbtangle.sim.scene import build_scene
from pbtangle.sim.world import World

SIM = SimConfig()
UPRIGHT = np.array([0.0, 0.0, 0.0, 1.0])
HERBS = ["plastic_herb", "plastic_herb_bare", "wild_rocket", "parsley"]


@pytest.fixture
def material(compose_config):
    """material(name, seed) -> the HerbMaterial the CLI would build."""

    def _material(name: str, seed: int = 0) -> HerbMaterial:
        return build(resolve(compose_config([f"material={name}", f"seed={seed}"])).material)

    return _material


def create(client, material: HerbMaterial, count: int, spacing: float = 0.3) -> list[int]:
    """``count`` upright strands in a row, far enough apart not to touch."""
    positions = np.array([[spacing * i, 0.0, 0.5] for i in range(count)])
    return material.create_items(client, positions, np.tile(UPRIGHT, (count, 1)))


def body_mass(client, body: int) -> float:
    return sum(client.getDynamicsInfo(body, link)[0] for link in range(-1, client.getNumJoints(body)))


def link_speeds(client, body: int) -> np.ndarray:
    states = client.getLinkStates(body, list(range(client.getNumJoints(body))), computeLinkVelocity=1)
    return np.array([np.linalg.norm(client.getBaseVelocity(body)[0]), *(np.linalg.norm(s[6]) for s in states)])


@pytest.mark.parametrize("name", HERBS)
def test_configs_build_strands_that_rest_without_touching_themselves(material, name):
    herb = material(name)
    with physics_client(SIM) as client:
        bodies = create(client, herb, 3)
        client.performCollisionDetection()
        for index, body in enumerate(bodies):
            assert client.getNumJoints(body) == herb.stem_links - 1 + len(herb.strand(index).protrusion_lengths)
            assert client.getNumJoints(body) <= MAX_LINKS
            assert client.getContactPoints(body, body) == ()


@pytest.mark.parametrize("name", HERBS)
def test_each_link_index_is_the_link_the_model_lists_there(material, name):
    """Motors and collision filters go by link index, and PyBullet numbers links depth first whatever order they are given in."""
    herb = material(name)
    with physics_client(SIM) as client:
        (body,) = create(client, herb, 1)
        links = herb.body_links(herb.strand(0))
        assert len(links) == client.getNumJoints(body)
        for index, link in enumerate(links):
            info, (shape,) = client.getJointInfo(body, index), client.getCollisionShapeData(body, index)
            assert (info[16], info[13]) == (link.parent, link.axis)
            if link.shape == "blade":
                assert (shape[2], shape[3][2]) == (client.GEOM_BOX, pytest.approx(link.length))
            else:
                assert (shape[2], shape[3][0]) == (client.GEOM_CAPSULE, pytest.approx(link.length - 2 * shape[3][1]))


@pytest.mark.parametrize("name", HERBS)
def test_herbs_take_their_pile_and_grip_settings_unless_the_command_line_says_otherwise(compose_config, name):
    herbs = resolve(compose_config([f"material={name}"])).sim  # conf/sim/herbs.yaml
    settings = ("solver_iterations", "grip_erp_ramp", "grip_solver_iterations", "grip_refine_descent")
    assert [getattr(herbs, k) for k in settings] == [150, 0.025, 300, True]
    default = resolve(compose_config([f"material={name}", "sim=default"])).sim
    assert [getattr(default, k) for k in settings] == [50, 0.0, 100, True]
    assert resolve(compose_config([f"material={name}", "sim.grip_erp_ramp=0.01"])).sim.grip_erp_ramp == 0.01
    assert resolve(compose_config([f"material={name}", "sim.grip_solver_iterations=200"])).sim.grip_solver_iterations == 200
    staples = resolve(compose_config(["material=staples"])).sim
    assert [getattr(staples, k) for k in settings] == [50, 0.0, 100, True]


@pytest.mark.parametrize("name", HERBS)
def test_herbs_are_lifted_their_longest_strand_higher_than_staples_unless_the_command_line_says_otherwise(compose_config, name):
    """A strand held by its end hangs its whole length below the tips and must clear the pile top to be weighed."""
    run = resolve(compose_config([f"material={name}"]))
    herb = build(run.material)
    longest = max(herb.strand(i).stem_length for i in range(herb.item_count()))
    staples = resolve(compose_config(["material=staples"])).robot.lift_height
    assert run.robot.lift_height * MM >= longest + staples * MM
    assert resolve(compose_config([f"material={name}", "robot.lift_height=100"])).robot.lift_height == 100
    assert resolve(compose_config([f"material={name}", "robot=sawyer_actobotics"])).robot.lift_height == staples


def test_a_stem_pinched_under_a_plate_tip_is_not_thrown_from_the_grip(compose_config, tmp_path):
    """Trial 6 of a 2 g bare pile (seed 0): a plate tip comes down on a stem lying on the area
    and stops on it, 2.2 mm (a stem's thickness) above the floor, pressing it with the mount's
    3 N, and the close drags the pinched stem along.  Found on trial 2 before the stems' spin
    inertia (``material.spin_inertia``): at the grip's former 100 solver iterations the
    squeezed stem shot out at 17 m/s (10.5 m/s at the reading, 2.9 mm into a plate, two
    strands off the area); at 300 (conf/sim/herbs.yaml) the pick was valid.  With the spin
    inertia, trial 2's tips no longer stop on a stem, and trial 6's pick is valid at 300
    (0.031 mm of overlap, one stem lifted) and at 100 too (0.033 mm).  Why 300 stay: at 100,
    picks whose tips stop on strands change (docs/herb_physics.md, "The grip's solver
    iterations, again").
    The pile is formed at the 50 solver iterations the scene was found with (herbs' piles
    now form at 150), and with the links' own inertia across them (``material.bend_inertia=1``;
    at the default the stems land otherwise and the tips reach the area); the pick runs
    inside the grip's settings all the same.
    """
    overrides = ["scene=herb_area", "material=plastic_herb_bare", "material.pile_mass=2", "seed=0", "sim.solver_iterations=50",
                 "material.bend_inertia=1"]
    run = resolve(compose_config(overrides))
    material, strategy, camera = build(run.material), build(run.strategy), build(run.camera)
    record = one_trial(run, material, strategy, camera, None, 6, "test", cache=tmp_path)
    assert record.tip_height_mm > 1.5, "the scene changed: the plate tips no longer stop on a stem"
    assert record.valid, record.invalid_reason  # no blow-up, nothing off the area, no plate passed half a stem


def test_a_link_squeezed_between_the_plates_is_held_without_passing_into_a_plate(compose_config, tmp_path):
    """GI at w = 30 mm on E6's first 1.5 g plastic pile (seed 0, trial 0, a single strand).
    With the links' own inertia across them (``material.bend_inertia=1``) the plates closed
    on the stem's end link between one plate's face and the other's edge, and the link was
    pushed into a plate at 1.3 m/s against 0.2-1.5 N of contact force, 1.11 mm deep (bound
    0.6 mm): Bullet's solver, never warm-started on a multibody contact, does not converge
    on a link end hundreds of times lighter than a plate (docs/herb_physics.md, "Squeezed
    links").  At the default ten times (the pile forms otherwise too) the pick is valid,
    0.093 mm deep at most, and lifts the strand.
    """
    overrides = ["scene=herb_area", "material=plastic_herb", "material.pile_mass=1.5", "seed=0", "strategy=gi", "gripper.aperture=30"]
    run = resolve(compose_config(overrides))
    material, strategy, camera = build(run.material), build(run.strategy), build(run.camera)
    record = one_trial(run, material, strategy, camera, None, 0, "test", cache=tmp_path)
    assert record.valid, record.invalid_reason  # no blow-up, nothing off the area, no plate passed half a stem
    assert record.n_lifted == 1


def test_protrusions_are_present_or_absent_as_configured(material):
    leafy, bare = material("plastic_herb"), material("plastic_herb_bare")
    lengths = leafy.strand(0).protrusion_lengths
    assert len(lengths) == 16 and np.ptp(lengths) > 0 and lengths.min() >= leafy.protrusion_length_min * 1e-3
    assert np.array_equal(leafy.strand(5).protrusion_lengths, lengths)  # plastic strands are identical
    assert len(bare.strand(0).protrusion_lengths) == 0
    assert (leafy.protrusion_length_mm, bare.protrusion_length_mm) == (15.0, 0.0)
    assert not leafy.discard_empty


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        ({"stem_length": 2000.0, "stem_links": 129, "protrusions": 0}, "stem_links"),
        ({"stem_length": 1000.0, "stem_links": 100, "protrusions": 20, "protrusions_sd": 5.0}, "protrusions"),
    ],
)
def test_more_than_127_links_stops_naming_the_field(overrides, field):
    with pytest.raises(ConfigError, match=rf"^material\.{field}: .*at most {MAX_LINKS}"):
        HerbMaterial(**overrides)


def test_too_many_links_from_the_command_line_names_the_field(compose_config):
    run = resolve(compose_config(["material=plastic_herb", "material.protrusions=120"]))
    with pytest.raises(ConfigError, match=r"^material\.protrusions: .*127"):
        build(run.material)


def test_plastic_strands_weigh_exactly_the_configured_mass(material):
    herb = material("plastic_herb")
    assert herb.item_count() == 28  # 30 g / 1.08 g (SPEC 5, E1)
    assert np.allclose(herb.item_masses(4), 1.08e-3)
    with physics_client(SIM) as client:
        assert [body_mass(client, b) for b in create(client, herb, 4)] == pytest.approx([1.08e-3] * 4)


def test_plant_strands_vary_and_are_built_with_their_listed_masses(material):
    rocket = material("wild_rocket", seed=7)
    masses = rocket.item_masses(6)
    assert np.ptp(masses) > 0 and np.all((0.2e-3 <= masses) & (masses <= 0.8e-3))  # HARDWARE.md 0.2-0.8 g
    assert np.array_equal(masses, material("wild_rocket", seed=7).item_masses(6))
    assert not np.array_equal(masses, material("wild_rocket", seed=8).item_masses(6))
    assert abs(rocket.item_masses(rocket.item_count()).sum() - 0.060) < 0.8e-3
    with physics_client(SIM) as client:  # built in two waves, as a pour does
        waves = create(client, rocket, 4) + rocket.create_items(client, np.array([[0, 1, 0.5], [0, 2, 0.5]]), np.tile(UPRIGHT, (2, 1)))
        assert [body_mass(client, b) for b in waves] == pytest.approx(masses.tolist(), rel=1e-9)
    with physics_client(SIM) as client:  # a fresh world builds the same strands again
        assert [body_mass(client, b) for b in create(client, rocket, 6)] == pytest.approx(masses.tolist(), rel=1e-9)


def test_bent_joints_spring_back_to_the_rest_shape(material):
    herb = material("plastic_herb")
    with physics_client(SIM) as client:
        client.setGravity(0, 0, 0)
        (body,) = create(client, herb, 1)
        client.resetJointState(body, 1, 0.3)
        for _ in range(300):
            client.stepSimulation()
        assert abs(client.getJointState(body, 1)[0]) < 0.01


def test_a_strand_s_joints_give_at_their_limit_at_the_grip_s_finer_steps_too(material):
    """Held level at its middle under 3 g, the stem's joints give at their moment limit, at 1 ms and at 1/8 ms.

    PyBullet fixes a motor's force limit as an impulse at the step it was commanded at;
    without commanding the joints again at the finer step (``Pile.follow_retiming``) they
    would hold 8 times their limit there.
    """
    herb = material("plastic_herb_bare")
    with physics_client(SIM) as client:
        world = World(client, SIM)
        level = [0.0, 0.7071068, 0.0, 0.7071068]  # the stem (+z) along x
        (body,) = herb.create_items(client, np.array([[0.0, 0.0, 0.5]]), np.array([level]))
        client.createConstraint(body, -1, -1, -1, client.JOINT_FIXED, [0, 0, 0], [0, 0, 0], [0.0, 0.0, 0.5], childFrameOrientation=level)
        Pile(world, None, [body], herb.item_masses(1)).follow_retiming(herb)
        client.setGravity(0, 0, -3 * 9.81)
        limits = np.array([part.stiffness for part in herb.parts(herb.strand(0))[1:]])
        joints = range(client.getNumJoints(body))

        def share_of_limit(steps: int) -> float:
            """The largest torque any joint's motor applied over ``steps`` steps, as a share of its limit."""
            worst = 0.0
            for _ in range(steps):
                world.step()
                worst = max(worst, float(np.max(np.abs([state[3] for state in client.getJointStates(body, joints)]) / limits)))
            return worst

        coarse = share_of_limit(world.steps_for(0.3))
        with world.refined(SIM.grip_refinement):
            fine = share_of_limit(world.steps_for(0.3))
    assert coarse == pytest.approx(1.0, abs=0.01)  # the load reaches the limit
    assert fine == pytest.approx(1.0, abs=0.01)  # and no more (8.0 when not commanded again)


def test_stem_links_of_one_strand_that_are_not_neighbours_collide(material):
    herb = material("plastic_herb_bare")
    with physics_client(SIM) as client:
        (body,) = create(client, herb, 1)
        up, down = 1, 6  # the x-axis joints nearest the base on either half
        assert client.getJointInfo(body, up)[13] == client.getJointInfo(body, down)[13] == (1.0, 0.0, 0.0)
        # Fold the two halves towards each other: a U whose arms cross.
        client.resetJointState(body, up, 2.4)
        client.resetJointState(body, down, -2.4)
        client.performCollisionDetection()
        pairs = {(cp[3], cp[4]) for cp in client.getContactPoints(body, body)}
        parent = {j: client.getJointInfo(body, j)[16] for j in range(client.getNumJoints(body))}
        assert pairs
        assert all(parent.get(a) != b and parent.get(b) != a for a, b in pairs)


def test_links_of_two_strands_collide(material):
    herb = material("plastic_herb_bare")
    with physics_client(SIM) as client:
        lying = np.array([[0.7071068, 0.0, 0.0, 0.7071068], [0.5, 0.5, 0.5, 0.5]])  # along -y and along x
        a, b = herb.create_items(client, np.array([[0.0, 0.0, 0.1], [0.0, 0.0, 0.1]]), lying)
        client.performCollisionDetection()
        assert client.getContactPoints(a, b)


def phantom_contacts(client, body: int, link: int, half: np.ndarray, centre: np.ndarray, radius: float, samples: int = 2000) -> tuple[int, int]:
    """(capsule poses truly 0.05-0.5 mm clear of the box on ``body``'s ``link``, contacts Bullet reports at them)."""
    capsule = client.createMultiBody(0.0, client.createCollisionShape(client.GEOM_CAPSULE, radius=radius, height=0.006))
    rng = np.random.default_rng(0)
    along = np.linspace(-0.003, 0.003, 200)
    origin, turn = client.getLinkState(body, link)[4:6] if link >= 0 else client.getBasePositionAndOrientation(body)
    origin, turn = np.array(origin), np.array(client.getMatrixFromQuaternion(turn)).reshape(3, 3)
    clear = touching = 0
    for _ in range(samples):
        offset = rng.uniform(-1, 1, 3) * (half + 0.002)
        orientation = client.getQuaternionFromEuler(rng.uniform(-np.pi, np.pi, 3))
        axis = np.array(client.getMatrixFromQuaternion(orientation)).reshape(3, 3)[:, 2]
        position = origin + turn @ (centre + offset)
        segment = (position + np.outer(along, axis) - origin) @ turn - centre  # in the box's frame
        q = np.abs(segment) - half
        gap = (np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)).min() - radius
        if not 0.05 * MM <= gap <= 0.5 * MM:
            continue
        client.resetBasePositionAndOrientation(capsule, position.tolist(), orientation)
        client.performCollisionDetection()
        clear += 1
        touching += any(cp[4] == link and cp[8] < 0 for cp in client.getContactPoints(capsule, body))
        client.resetBasePositionAndOrientation(capsule, [0.0, 0.0, 5.0], [0.0, 0.0, 0.0, 1.0])
        client.performCollisionDetection()  # forget the contact
    client.removeBody(capsule)
    return clear, touching


def test_a_stem_clear_of_a_blade_does_not_touch_it(material):
    """Bullet's 1 mm default margin turns a 0.5 mm box inside out (a plain one here: stems touch it across gaps); a blade's own margin keeps it a box."""
    herb = material("wild_rocket")
    half = np.array([herb.protrusion_thickness / 2, herb.protrusion_width / 2, 4.0]) * MM
    with physics_client(SIM) as client:
        plain = client.createMultiBody(0.001, client.createCollisionShape(client.GEOM_BOX, halfExtents=half.tolist()), basePosition=[0, 1, 1])
        clear, touching = phantom_contacts(client, plain, -1, half, np.zeros(3), herb.stem_radius * MM)
        assert clear > 200 and touching > 10
        (body,) = create(client, herb, 1)
        blade, part = next((index, link) for index, link in enumerate(herb.body_links(herb.strand(0))) if link.shape == "blade")
        half = np.array([herb.protrusion_thickness / 2 * MM, herb.protrusion_width / 2 * MM, part.length / 2])
        clear, touching = phantom_contacts(client, body, blade, half, np.array([0.0, 0.0, part.centre]), herb.stem_radius * MM)
        assert clear > 200 and touching == 0


def test_a_small_pile_settles_inside_its_box_without_blowing_up(material):
    herb = dataclasses.replace(material("plastic_herb"), pile_mass=6.5)
    scene = SceneConfig(name="herb_box", box_inner=[180.0, 135.0, 70.0])  # SPEC 5, E1
    with physics_client(SIM) as client:
        world = World(client, SIM)
        container = build_scene(client, scene).container
        pile = pour(world, container, herb, SIM, np.random.default_rng(0))
        assert len(pile.bodies) == 6
        assert pile.speeds().max() < SIM.settle_speed
        speeds = np.concatenate([link_speeds(client, b) for b in pile.bodies])
        assert np.all(np.isfinite(speeds)) and speeds.max() < SIM.blowup_speed
        links = np.array([client.getLinkState(b, j)[0] for b in pile.bodies for j in range(client.getNumJoints(b))])
        assert pile.escaped() == 0 and np.all(container.contains(links, margin=0.002))


@pytest.mark.longest
@pytest.mark.parametrize("name", ["plastic_herb", "wild_rocket"])
def test_a_short_fp_run_on_a_fresh_pile_never_blows_up_and_loses_no_strand(compose_config, tmp_path, name):
    """The suite's short version of issue #3's 100-trial run: FP, the command's default, at the
    herbs' own settings (2 cm/s descent, 300 grip iterations, 160 mm lift), one trial, its
    pile poured, tipped out and settled afresh.  1.5 g is a single plastic strand, or three of
    wild rocket, so this checks the forming, the pick and the reading more than a tangle.
    A plate passing into a stem makes a pick invalid and is allowed here (its depth is
    measured in every trial); a blow-up or a strand off the area is not.  Measured at commit
    d2c5d4b: both valid, each lifting a strand, 0.106 mm (plastic) and 0.036 mm (wild rocket)
    deep at most; 111 and 121 s in a fresh-clone CI of 4225151 (the same code).  Two trials
    each, as the test ran until then, were 600 of the 2,715 CPU-seconds of 3be99b2's CI.
    Before the links' inertia across them was ten times their shape's
    (``material.bend_inertia``) trials 0 and 1 were all valid too, at most 0.079 and 0.205 mm;
    wild rocket's trial 0 blew up (12.5 m/s, a strand off the area) until piles released their
    wedged items (docs/herb_physics.md, "Wedged items").
    """
    overrides = [f"material={name}", "scene=herb_area", "material.pile_mass=1.5", "trials=1", "seed=0"]
    rows = run_trials(compose_config([*overrides, f"pile_cache={tmp_path / 'piles'}"]), tmp_path / "run", progress=False)
    assert list(rows.trial) == [0]
    for reason, penetration in zip(rows.invalid_reason.astype("string").fillna(""), rows.max_penetration_mm):
        assert "blow-up" not in reason and "left the" not in reason, reason
        assert np.isfinite(penetration)


def test_a_bare_stem_rolling_on_the_area_comes_to_rest(compose_config):
    """Bullet gives a round stem no rolling resistance: tipped out, bare strands rolled on and their piles never settled.

    Without ``rolling_friction`` this stem still rolls at 9 mm/s after 3.25 s (measured). It
    stops after 3 s and 38 mm; its heavier spin (``spin_inertia``) rolls on longer than with its shape's own
    inertia, when it stopped after 1.25 s and 22 mm.
    """
    run = resolve(compose_config(["scene=herb_area", "material=plastic_herb_bare"]))
    herb = build(run.material)
    with stage(run) as st:
        client, container = st.world.client, st.scene.container
        along_y = [-0.7071068, 0.0, 0.0, 0.7071068]  # the stem (+z) along world y
        start = [container.centre[0], container.centre[1] - 0.06, container.floor_z + herb.stem_radius * MM + 0.0001]
        (body,) = herb.create_items(client, np.array([start]), np.array([along_y]))
        spin = 40.0  # rad/s about the stem, rolling along x at 44 mm/s
        client.resetBaseVelocity(body, [spin * herb.stem_radius * MM, 0.0, 0.0], [0.0, spin, 0.0])
        st.world.step(st.world.steps_for(3.25))
        assert body_speed(client, body) < run.sim.settle_speed


def slide_down_a_slope(herb: HerbMaterial, sim: SimConfig, tilt: float, yaw: float) -> tuple[float, float]:
    """A strand laid across a static plate tilted by ``tilt`` deg, its stem ``yaw`` deg off the level:
    the deepest contact with the plate (m) and the fastest point (m/s) in a second."""
    with physics_client(sim) as client:
        world = World(client, sim)
        turn = client.getQuaternionFromEuler([np.radians(tilt), 0.0, 0.0])
        half = 0.0015
        plate = client.createMultiBody(0.0, client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.15, 0.15, half]), -1, [0.0, 0.0, 1.0], turn)
        client.changeDynamics(plate, -1, lateralFriction=1.0)
        lying = client.multiplyTransforms([0, 0, 0], turn, [0, 0, 0], client.getQuaternionFromEuler([0.0, np.pi / 2, np.radians(yaw)]))[1]
        normal = np.array(client.getMatrixFromQuaternion(turn)).reshape(3, 3)[:, 2]
        start = np.array([0.0, 0.0, 1.0]) + (half + herb.stem_radius * MM + 0.0005) * normal
        (body,) = herb.create_items(client, start[None], np.array([lying]))
        deepest = fastest = 0.0
        for _ in range(world.steps_for(1.0)):
            world.step(1)
            deepest = max([deepest] + [-c[8] for c in client.getContactPoints(body, plate)])
            fastest = max(fastest, body_speed(client, body))
    return deepest, fastest


def test_a_stem_rolling_down_a_slope_stays_on_it(material):
    """With its shape's own inertia about its axis a rolling stem sinks into the slope and is
    thrown off it (PyBullet's multibodies; ``spin_inertia`` says why): here 6.4 mm and 10.8 m/s
    (0.011 mm and 0.10 m/s with the spin inertia)."""
    herb = material("plastic_herb_bare")
    deepest, fastest = slide_down_a_slope(herb, SIM, tilt=20.0, yaw=45.0)
    assert deepest < 0.1 * MM and fastest < 0.5
    deepest, fastest = slide_down_a_slope(dataclasses.replace(herb, spin_inertia=1.0), SIM, tilt=20.0, yaw=45.0)
    assert deepest > 1 * MM and fastest > 2.0


@pytest.mark.parametrize("field", ["spin_inertia", "bend_inertia"])
def test_an_inertia_factor_below_the_shape_s_own_stops_naming_the_field(field):
    with pytest.raises(ConfigError, match=f"material.{field}"):
        HerbMaterial(**{field: 0.5})


# --- soft leaves (material.soft_leaves) ---------------------------------------------


def soft_parsley(material) -> HerbMaterial:
    return dataclasses.replace(material("parsley"), soft_leaves=True)


def test_soft_leaves_need_blades_and_a_boolean(material):
    with pytest.raises(ConfigError, match=r"^material\.soft_leaves: .*blade"):
        dataclasses.replace(material("plastic_herb"), soft_leaves=True)
    with pytest.raises(ConfigError, match=r"^material\.soft_leaves: .*true or false"):
        dataclasses.replace(material("parsley"), soft_leaves="yes")
    assert not material("parsley").deformable and soft_parsley(material).deformable


def test_soft_leaves_from_the_command_line(compose_config):
    herb = build(resolve(compose_config(["material=parsley", "material.soft_leaves=true"])).material)
    assert herb.soft_leaves and herb.deformable


def test_soft_leaves_are_cloth_anchored_to_the_stem_and_the_strand_keeps_its_mass(material):
    herb = soft_parsley(material)
    with physics_client(SIM, deformable=True) as client:
        bodies = create(client, herb, 2)
        for index, body in enumerate(bodies):
            strand = herb.strand(index)
            leaves = soft.attached(client, body)
            assert client.getNumJoints(body) == herb.stem_links - 1  # the multibody is the stem alone
            assert len(leaves) == len(strand.protrusion_lengths)
            parts = herb.parts(strand)
            density = strand.mass / sum(p.volume for p in parts)
            leaf_mass = sum(density * p.volume for p in parts if p.shape == "blade")
            assert body_mass(client, body) + leaf_mass == pytest.approx(strand.mass, rel=1e-9)
            assert soft.owners(client, [body]) == {body: body, **{leaf: body for leaf in leaves}}
        (third,) = herb.create_items(client, np.array([[0.0, 1.0, 0.5]]), UPRIGHT[None])  # a second wave: leaves are not strands
        assert len(soft.attached(client, third)) == len(herb.strand(2).protrusion_lengths)
        assert body_mass(client, third) < herb.strand(2).mass


def roots(client, herb: HerbMaterial, body: int, index: int) -> np.ndarray:
    """Every leaf's root-row nodes in the frame of the stem link it grows from, (n, 3) m."""
    leaves = [p for p in herb.parts(herb.strand(index))[1:] if p.shape == "blade"]
    points = []
    for cloth, leaf in zip(soft.attached(client, body), leaves):
        if leaf.parent < 0:
            origin, turn = client.getBasePositionAndOrientation(body)
        else:
            origin, turn = client.getLinkState(body, leaf.parent, computeForwardKinematics=1)[4:6]
        rotation = np.array(client.getMatrixFromQuaternion(turn)).reshape(3, 3)
        points.extend((soft.nodes(client, cloth)[: SOFT_LEAF_NODES[1]] - origin) @ rotation)
    return np.array(points)


def test_soft_leaves_stay_anchored_and_finite_as_a_strand_falls_and_lands(material):
    herb = soft_parsley(material)
    with physics_client(SIM, deformable=True) as client:
        floor = client.createMultiBody(0, client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.3, 0.3, 0.01]), basePosition=[0, 0, -0.01])
        lying = np.array([[0.7071068, 0.0, 0.0, 0.7071068]])
        (body,) = herb.create_items(client, np.array([[0.0, 0.0, 0.05]]), lying)
        start, rooted = np.array(client.getBasePositionAndOrientation(body)[0]), roots(client, herb, body, 0)
        assert np.allclose(np.linalg.norm(rooted[:, :2], axis=1).min(), herb.stem_radius * 1e-3)  # the root row's middle is on the stem surface
        client.setPhysicsEngineParameter(numSolverIterations=SIM.solver_iterations)
        for _ in range(60):  # free fall, 60 ms: the leaves must not push their own stem about
            client.stepSimulation()
        fallen = np.array(client.getBasePositionAndOrientation(body)[0]) - start
        assert fallen[2] == pytest.approx(-0.5 * 9.81 * 0.06**2, rel=0.05) and np.hypot(*fallen[:2]) < 1e-4
        for _ in range(300):  # lands on the floor and comes to rest
            client.stepSimulation()
        nodes = soft.attached_points(client, body)
        assert np.all(np.isfinite(nodes))
        assert body_speed(client, body) < 0.05
        assert np.abs(roots(client, herb, body, 0) - rooted).max() < 1e-4  # the roots stay where they grew
        reach = herb.size
        assert np.all(np.linalg.norm(nodes - client.getBasePositionAndOrientation(body)[0], axis=1) < reach)
        assert client.getContactPoints(bodyA=floor)
