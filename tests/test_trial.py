"""A real pick from a small pile: the scale weighs exactly the bodies lifted, held by contact."""

from __future__ import annotations

import contextlib
import dataclasses
import math

import numpy as np
import pytest

from pbtangle.config import MM, GripperConfig, RobotConfig, RunConfig, SceneConfig, SimConfig, build, resolve
from pbtangle.experiment import stage
from pbtangle.materials.pile import Pile, pour
from pbtangle.materials.staples import StapleMaterial
from pbtangle.scale import ScaleModel
from pbtangle.sim.robot import PlateGeometry
from pbtangle.strategies import FixedPoint, PickContext, PickPlan
from pbtangle.trial import HOLD_PENETRATION_BOUND, approach, between_plates, lifted_items, out_of_reach, run_pick

SMALL_BOX = SceneConfig(name="small_box", box_inner=[40.0, 40.0, 20.0])
STAPLES = StapleMaterial(pile_mass=3.0)
ALONG_Y = [-0.7071068, 0.0, 0.0, 0.7071068]  # a strand's stem (+z) along world y
EXACT_SCALE = ScaleModel(capacity=10000, error=0.0, noise=0.0, resolution=1e-6)  # weighs the true mass
RUN = RunConfig(scene=SMALL_BOX, robot=RobotConfig(name="sawyer_actobotics"), sim=SimConfig(), gripper=GripperConfig(aperture=30.0))


LIFTING_SEEDS = (3, 5, 6, 9)  # piles whose centre pick lifts staples (some small-pile picks lift none)


@pytest.fixture(scope="module")
def picked():
    """The first of ``LIFTING_SEEDS`` whose pick lifts something, with its world still open."""
    with contextlib.ExitStack() as worlds:
        for seed in LIFTING_SEEDS:
            st = worlds.enter_context(stage(RUN))
            rng = np.random.default_rng(seed)
            pile = pour(st.world, st.scene.container, STAPLES, RUN.sim, rng)
            record = centre_pick(st, pile, rng, seed)
            if record.n_lifted:
                break
        yield record, st.robot, pile


def centre_pick(st, pile: Pile, rng: np.random.Generator, seed: int):
    """FP at the centre of the small box, weighed by an exact scale."""
    centre = st.scene.container.centre
    context = PickContext((centre[0], centre[1]), (0.04, 0.04), RUN.gripper.aperture_m, st.robot.plates.max_aperture, rng)
    return run_pick(
        RUN, st.robot, pile, FixedPoint().plan(None, context), EXACT_SCALE, rng, experiment="test", trial=0, seed=seed,
        material=STAPLES, strategy_name="fp", discard_empty=True,
    )


def settled_strands(st, run, herb, positions: np.ndarray, orientations: list) -> Pile:
    """Strands placed by hand in the stage's container, settled into a pile of their own."""
    bodies = herb.create_items(st.world.client, positions, np.array(orientations))
    pile = Pile(st.world, st.scene.container, bodies, herb.item_masses(len(bodies)))
    pile.follow_retiming(herb)
    assert pile.settle(run.sim).settled
    return pile


def stem_under_plates(client, strand: int, y: float, plates: PlateGeometry) -> float:
    """x at which to aim the plates (opening along x) so they close on the stem where it crosses ``y``.

    Every link frame of a strand lies on its stem (a protrusion's at its root): the mean x of
    those within a plate width of ``y``.
    """
    frames = np.array([client.getLinkState(strand, j, computeForwardKinematics=True)[4] for j in range(client.getNumJoints(strand))])
    under = frames[np.abs(frames[:, 1] - y) <= 0.5 * plates.width]
    assert len(under) > 0
    return float(under[:, 0].mean())


def test_pick_lifts_whole_staples_and_weighs_exactly_them(picked):
    record, _, _ = picked
    assert record.n_lifted >= 1, f"no pick from seeds {LIFTING_SEEDS} lifted anything: the test means nothing"
    assert record.true_mass_g == pytest.approx(record.n_lifted * STAPLES.item_mass * 1e3, rel=1e-9)
    assert record.picked_mass_g == pytest.approx(record.true_mass_g, abs=1e-5)
    assert record.n_between + record.n_entangled == record.n_lifted


def test_lifted_staples_are_held_by_contact_not_inside_a_plate(picked):
    """At the reading no lifted staple sits in a plate deeper than the bound, and the squeeze is the servo's.

    This is the hold only.  The plates also overlap wires they meet on the way down and
    while closing (``max_penetration_mm``), and most small-pile picks are flagged invalid
    for that (README "The staple descent"), so the pick as a whole need not be valid here.
    """
    record, _, _ = picked
    assert "blow-up" not in record.invalid_reason
    assert record.hold_penetration_mm <= HOLD_PENETRATION_BOUND * STAPLES.wire_thickness
    assert record.plate_force_n == pytest.approx(0.5 * RUN.gripper.squeeze_force, rel=0.2)


def test_a_pick_from_a_settled_pile_says_so(picked):
    record, _, _ = picked
    assert record.pile_speed_ms < RUN.sim.settle_speed and "settled" not in record.invalid_reason


def test_a_pick_from_a_pile_that_has_not_settled_is_invalid():
    seed = LIFTING_SEEDS[0]
    with stage(RUN) as st:
        rng = np.random.default_rng(seed)
        pile = pour(st.world, st.scene.container, STAPLES, RUN.sim, rng)
        st.world.client.resetBaseVelocity(pile.bodies[0], [0.0, 0.0, 0.05])
        record = centre_pick(st, pile, rng, seed)
    assert record.pile_speed_ms == pytest.approx(0.05, rel=0.01)
    assert not record.valid and "the pile had not settled: an item moved at 0.050 m/s" in record.invalid_reason


def test_an_item_the_pile_lost_before_the_pick_is_not_blamed_on_the_pick():
    """A strand can roll off the open area as its pile forms; the record says when the item left."""
    seed = LIFTING_SEEDS[0]
    with stage(RUN) as st:
        rng = np.random.default_rng(seed)
        pile = pour(st.world, st.scene.container, STAPLES, RUN.sim, rng)
        far = st.scene.container.centre + np.array([0.3, 0.0, 0.0])  # on the table, well outside the box
        st.world.client.resetBasePositionAndOrientation(pile.bodies[0], far.tolist(), [0.0, 0.0, 0.0, 1.0])
        record = centre_pick(st, pile, rng, seed)
    assert not record.valid
    assert "1 item(s) had left the container before the pick" in record.invalid_reason
    assert "during the pick" not in record.invalid_reason


def test_an_item_carried_inside_a_plate_is_caught(picked):
    """Push a lifted staple into a plate: the measurement must report the overlap."""
    record, robot, pile = picked
    lifted = lifted_items(robot, pile, pile.container.floor_z + 0.01)
    body = lifted.bodies[0]
    position, rotation = robot.tool_pose()
    plate_origin = np.array(robot.client.getLinkState(robot.body, robot.plate_joints[0], computeForwardKinematics=True)[4])
    face = (rotation.T @ (plate_origin - position))[0]  # the left plate's inner face (plates need not sit symmetrically)
    inner_face = position + rotation @ np.array([face + 0.0008, 0.0, -0.01])
    robot.client.resetBasePositionAndOrientation(body, inner_face.tolist(), [0, 0, 0, 1])
    robot.client.performCollisionDetection()
    caught = lifted_items(robot, pile, pile.container.floor_z + 0.01)
    assert caught.worst_plate_overlap > HOLD_PENETRATION_BOUND * STAPLES.thinnest_feature


class LinkBounds:
    """A stand-in client: items 1-4 are rigid, 5 and 6 are strands of two links lying along y."""

    links = {5: [((-0.001, 0.03, 0.0), (0.001, 0.09, 0.002)), ((-0.001, -0.05, 0.0), (0.001, 0.03, 0.002))],
             6: [((0.04, 0.03, 0.0), (0.05, 0.09, 0.002)), ((0.04, -0.05, 0.0), (0.05, 0.03, 0.002))]}

    def getNumJoints(self, body):
        return len(self.links.get(body, [None])) - 1

    def getAABB(self, body, link):
        return self.links[body][link + 1]


@pytest.mark.parametrize("above_material", [False, True])
def test_the_approach_ends_above_the_pile_s_top_or_above_what_lies_under_the_gripper(above_material):
    """A block 8 mm high under one plate, the pile's top 15 mm up elsewhere: the stepped descent starts
    ``approach_clearance`` above the top, or with ``robot.approach_above_material`` above the block
    (within the 0.1 mm at which the approach stops moving)."""
    run = dataclasses.replace(  # a box wide enough that no wall lies under the gripper
        RUN, scene=SceneConfig(name="wide_box", box_inner=[80.0, 80.0, 20.0]),
        robot=RobotConfig(name="sawyer_actobotics", approach_above_material=above_material))
    with stage(run) as st:
        client, centre, floor = st.world.client, st.scene.container.centre, st.scene.container.floor_z
        plate_x = centre[0] - 0.5 * run.gripper.aperture_m - 0.5 * st.robot.plates.thickness
        shape = client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.002, 0.005, 0.004])
        client.createMultiBody(0, shape, basePosition=[plate_x, centre[1], floor + 0.004])
        plan = PickPlan(x=centre[0], y=centre[1], yaw=0.0, aperture=run.gripper.aperture_m)
        approach(st.robot, run, plan, pile_top=floor + 0.015, bottom=floor + 0.0001)
        tip = (st.robot.tool_pose()[0][2] - floor) / MM
    if above_material:
        assert tip == pytest.approx(8.0 + 3.0, abs=0.1)
    else:
        assert tip == pytest.approx(15.0 + 3.0, abs=0.05)


def test_only_items_beyond_the_plates_reach_and_margin_rest():
    class Items:  # rigid items on a line along the opening direction and one beside the plates; two strands
        bodies = [1, 2, 3, 4, 5, 6]
        client = LinkBounds()

        @staticmethod
        def positions():
            return np.array([[0.0, 0.0, 0.0], [0.030, 0.0, 0.0], [0.040, 0.0, 0.0], [0.0, 0.020, 0.0], [0.0, 0.06, 0.0], [0.045, 0.06, 0.0]])

    plates = PlateGeometry(thickness=0.003, width=0.025, length=0.04, max_aperture=0.07112)
    plan = PickPlan(x=0.0, y=0.0, yaw=0.0, aperture=0.04)
    # reach along the opening: 20 mm half-aperture + 3 mm plate + 5 mm margin = 28 mm; across: 12.5 + 5 mm.
    # Strand 5 is centred 60 mm beside the plates but its second link runs under them: it stays awake.
    assert out_of_reach(Items, plan, plates, margin=0.005) == [2, 3, 4, 6]
    spread = PickPlan(x=0.0, y=0.0, yaw=0.0, aperture=0.04, spread_width=0.07112)  # reach 35.6 + 3 + 5 = 43.6 mm
    assert out_of_reach(Items, spread, plates, margin=0.005) == [4]
    turned = PickPlan(x=0.0, y=0.0, yaw=np.pi / 2, aperture=0.04)  # opening along y now; across reaches 17.5 mm in x
    assert out_of_reach(Items, turned, plates, margin=0.005) == [2, 3, 6]


def test_a_lifted_strand_carries_another_that_was_never_between_the_plates(compose_config):
    """Strand A lies along y with its stem tip under the plates; strand B lies square across
    A, 40 mm from the grip, beyond the plates' width and the palm's (40 mm wide: B's stem
    lies 20 mm beyond its side; B's protrusions reach ~30 mm, so only their tips come near).
    Only A is gripped, 25 mm from its tip: the plates never touch B, and at the reading
    nothing of the robot does.  B comes up hooked on A's protrusions, and the record counts
    it as entangled, not between.

    The scene is built for that: gripped near its tip, A's long rest trails away from
    the hand, and its protrusions (45 deg towards the tip) point back at the hand, so
    as A comes up they lean upwards where B lies and catch it rather than let it slide
    off A's free end (with A turned the other way round B slid off).  A hook is a
    knife-edge, and this scene shows that one can happen, not how often: with the
    stems' spin inertia (``material.spin_inertia``) B was carried at 40 mm square, and not
    at 35 mm square or at 60 mm turned 45 deg (where A itself came out of the grip); before
    it, 4 of 17 placements were carried, 40 mm square among them (docs/herb_physics.md).
    How fine the edge is: with B's orientation written 0.7071068 for sqrt(1/2), 2e-8 off,
    B slid off.
    A droops under its own weight and B hangs below it: the mass is read 100 mm above the
    pile top (``robot.lift_height=100``: enough here, and cheaper to step than the herbs'
    160; the staples' 40 would leave B within the hanging clearance of the pile top, so
    that it would not count as lifted).  The plates are aimed at A's stem where it settled
    under them.
    """
    overrides = ["scene=herb_area", "material=plastic_herb", "strategy=fp", "gripper.aperture=20", "robot.lift_height=100"]
    run = resolve(compose_config(overrides))
    herb = build(run.material)
    with stage(run) as st:
        container, client = st.scene.container, st.world.client
        x, y, floor = container.centre[0], container.centre[1], container.floor_z
        reach = herb.size / 2  # A drops clear of the floor whatever its shape; B drops onto it and across it
        across = [0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5)]  # the stem (+z) along x
        # A's stem runs from 55 mm below its base to 65 mm above it (+y): its tip lies 25 mm past the grip line y
        poses = np.array([[x, y - 0.040, floor + reach + 0.0005], [x, y - 0.040, floor + 3 * reach + 0.001]])
        pile = settled_strands(st, run, herb, poses, [ALONG_Y, across])
        gripped, carried = pile.bodies
        touches = []
        stepping = st.robot.step

        def step(steps, after=None):  # every contact between the plates and B, all through the pick
            stepping(steps, after=after)
            touches.extend(cp for cp in client.getContactPoints(bodyA=st.robot.body, bodyB=carried) if cp[3] in st.robot.plate_joints)

        st.robot.step = step
        plan = PickPlan(x=stem_under_plates(client, gripped, y, st.robot.plates), y=y, yaw=0.0, aperture=0.020)
        record = run_pick(
            run, st.robot, pile, plan, EXACT_SCALE, np.random.default_rng(0),
            experiment="test", trial=0, seed=0, material=herb, strategy_name="fp", discard_empty=True,
        )
        assert touches == []
        assert client.getContactPoints(bodyA=st.robot.body, bodyB=carried) == ()  # B hangs on A, not on the robot
        assert record.valid, record.invalid_reason
        assert (record.n_lifted, record.n_between, record.n_entangled) == (2, 1, 1)
        assert record.n_engaged == 1  # only A was between the plates when they began to close
        assert record.true_mass_g == pytest.approx(2 * herb.strand_mass)


def pick_a_lone_stem(compose_config, overrides: list[str], watch=None):
    """One plastic strand settled on the area along y, picked across its stem (the plates'
    opening at yaw 30 deg, w = 20 mm, the tips to the area); ``watch(stage)`` runs before the pick."""
    run = resolve(compose_config(["scene=herb_area", "material=plastic_herb", "strategy=fp", "gripper.aperture=20", *overrides]))
    herb = build(run.material)
    with stage(run) as st:
        container, client = st.scene.container, st.world.client
        x, y = container.centre[0], container.centre[1]
        pile = settled_strands(st, run, herb, np.array([[x, y - 0.040, container.floor_z + herb.size / 2 + 0.0005]]), [ALONG_Y])
        (strand,) = pile.bodies
        if watch is not None:
            watch(st)
        plan = PickPlan(x=stem_under_plates(client, strand, y, st.robot.plates), y=y, yaw=math.radians(30), aperture=0.020)
        record = run_pick(
            run, st.robot, pile, plan, EXACT_SCALE, np.random.default_rng(0),
            experiment="test", trial=0, seed=0, material=herb, strategy_name="fp", discard_empty=True,
        )
    return run, record


def test_a_stem_squeezed_where_it_lies_on_the_area_is_held_by_its_squash(compose_config):
    """The plates come down across a lone stem (60 deg from it), the tips to the area, and
    close on it there.  With the stem's squash (materials/squash.py) the pick lifts the strand with
    0.049 mm of overlap at most; with rigid plates the same pick passed 0.45 mm into a plate
    (the trial allows 0.6), a link reaching 3.4 m/s.  Measured with the stems' spin inertia
    (``material.spin_inertia``); before it, this pose blew up under either plate, and the
    test used yaw 90 deg, which blows up now (docs/herb_physics.md).
    """
    _, record = pick_a_lone_stem(compose_config, ["robot.lift_height=160"])
    assert record.valid, record.invalid_reason
    assert (record.n_lifted, record.n_between) == (1, 1)
    assert record.max_penetration_mm < 0.2


def test_a_descent_at_the_pile_s_step_gives_way_to_the_grip_s_steps_before_the_close(compose_config):
    """``sim.grip_refine_descent=false``: the plates come down at the pile's 1 ms step and the
    grip's 1/8 ms steps start at the bottom, before the close; the lone stem is held by
    contact all the same (the squash test's pick this way: 0.045 mm, against 0.049 mm refined)."""
    steps = {}

    def watch(st):  # the world's step as each stepped move begins
        for name in ("move_vertical", "close"):
            def timed(*args, _move=getattr(st.robot, name), _name=name, **kwargs):
                steps.setdefault(_name, []).append(st.world.time_step)
                return _move(*args, **kwargs)
            setattr(st.robot, name, timed)

    run, record = pick_a_lone_stem(compose_config, ["robot.lift_height=100", "sim.grip_refine_descent=false"], watch)
    fine = run.sim.time_step / run.sim.grip_substeps
    assert steps == {"move_vertical": [run.sim.time_step, fine], "close": [fine]}  # down coarse; the close and the lift fine
    assert record.valid, record.invalid_reason
    assert record.n_between == 1 and record.max_penetration_mm < 0.2


def test_a_strand_is_between_the_plates_when_any_of_its_links_is(compose_config):
    herb = build(resolve(compose_config(["material=plastic_herb_bare"])).material)
    with stage(RUN) as st:
        st.robot.move_above(0.65, 0.0, 0.85, 0.0, 0.04)
        along_y = np.array([ALONG_Y])  # across the plate width
        reaching = herb.create_items(st.world.client, np.array([[0.65, 0.05, 0.86]]), along_y)[0]  # 10 mm above the tips; base 50 mm out, stem reaches in
        beside = herb.create_items(st.world.client, np.array([[0.65, 0.09, 0.86]]), along_y)[0]  # wholly beyond the plates
        assert between_plates(st.robot, [reaching, beside]) == {reaching}
