"""A real pick from a small pile: the scale weighs exactly the bodies lifted, held by contact."""

from __future__ import annotations

import numpy as np
import pytest

from pbtangle.config import GripperConfig, RobotConfig, RunConfig, SceneConfig, SimConfig
from pbtangle.experiment import stage
from pbtangle.materials.pile import pour
from pbtangle.materials.staples import StapleMaterial
from pbtangle.scale import ScaleModel
from pbtangle.strategies import FixedPoint, PickContext
from pbtangle.trial import HOLD_PENETRATION_BOUND, lifted_items, run_pick

SMALL_BOX = SceneConfig(name="small_box", box_inner=[40.0, 40.0, 20.0])
STAPLES = StapleMaterial(pile_mass=3.0)
RUN = RunConfig(scene=SMALL_BOX, robot=RobotConfig(name="sawyer_actobotics"), sim=SimConfig(), gripper=GripperConfig(aperture=30.0))


@pytest.fixture(scope="module")
def picked():
    with stage(RUN) as st:
        world, scene, robot = st.world, st.scene, st.robot
        centre = scene.container.centre
        rng = np.random.default_rng(2)
        pile = pour(world, scene.container, STAPLES, RUN.sim, rng)
        context = PickContext((centre[0], centre[1]), (0.04, 0.04), RUN.gripper.aperture_m, robot.plates.max_aperture, rng)
        plan = FixedPoint().plan(None, context)
        scale = ScaleModel(capacity=10000, error=0.0, noise=0.0, resolution=1e-6)
        record = run_pick(
            RUN, robot, pile, plan, scale, rng, experiment="test", trial=0, seed=2,
            material=STAPLES, strategy_name="fp", discard_empty=True,
        )
        yield record, robot, pile


def test_pick_lifts_whole_staples_and_weighs_exactly_them(picked):
    record, _, _ = picked
    assert record.n_lifted >= 1, "this seed's pick must lift something for the test to mean anything"
    assert record.true_mass_g == pytest.approx(record.n_lifted * STAPLES.item_mass * 1e3, rel=1e-9)
    assert record.picked_mass_g == pytest.approx(record.true_mass_g, abs=1e-5)
    assert record.n_between + record.n_entangled == record.n_lifted


def test_lifted_staples_are_held_by_contact_not_inside_a_plate(picked):
    record, _, _ = picked
    assert record.valid, record.invalid_reason
    assert record.hold_penetration_mm <= HOLD_PENETRATION_BOUND * STAPLES.wire_thickness
    assert record.plate_force_n == pytest.approx(0.5 * RUN.gripper.squeeze_force, rel=0.2)


def test_an_item_carried_inside_a_plate_is_caught(picked):
    """Push a lifted staple into a plate: the measurement must report the overlap."""
    record, robot, pile = picked
    lifted = lifted_items(robot, pile, pile.container.floor_z + 0.01)
    body = lifted.bodies[0]
    position, rotation = robot.tool_pose()
    inner_face = position + rotation @ np.array([0.5 * robot.aperture() + 0.0008, 0.0, -0.01])
    robot.client.resetBasePositionAndOrientation(body, inner_face.tolist(), [0, 0, 0, 1])
    robot.client.performCollisionDetection()
    caught = lifted_items(robot, pile, pile.container.floor_z + 0.01)
    assert caught.worst_plate_overlap > HOLD_PENETRATION_BOUND * STAPLES.thinnest_feature
