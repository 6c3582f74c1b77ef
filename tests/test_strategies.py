"""Picking strategies (SPEC 4.1-4.5) on synthetic top-down depth images."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pbtangle.config import MAX_APERTURE_MM, MM, ConfigError, build, resolve
from pbtangle.perception.observation import Observation
from pbtangle.strategies import (
    FixedPoint,
    GraspabilityPick,
    PickContext,
    RandomPoint,
    RandomSpread,
    SpreadAndPick,
)

# A D435i-like camera 0.3 m above the floor (z = 0) of the staple box (SPEC 5, E2),
# axes as pbtangle/sim/camera.py: image x -> world +x, image y -> world -y.
WIDTH, HEIGHT = 424, 240
FOCAL = 0.5 * WIDTH / math.tan(math.radians(87.0) / 2.0)
CAMERA_HEIGHT = 0.3
CENTRE = (0.65, 0.0)
AREA = (0.128, 0.106)
APERTURE = 0.040
PLATE_REACH = 0.5 * APERTURE + 0.003  # m from the tool axis to a plate's outer face


def observe(*blocks) -> Observation:
    """Depth of a floor with boxes ``(x0, x1, y0, y1, height)`` (m, relative to CENTRE), tops only."""
    rows, cols = np.indices((HEIGHT, WIDTH), dtype=np.float64)
    heights = np.zeros((HEIGHT, WIDTH))
    for x0, x1, y0, y1, height in sorted(blocks, key=lambda block: block[-1]):
        depth = CAMERA_HEIGHT - height
        x = (cols - 0.5 * WIDTH) / FOCAL * depth
        y = -(rows - (0.5 * HEIGHT - 1.0)) / FOCAL * depth
        heights[(x0 <= x) & (x <= x1) & (y0 <= y) & (y <= y1)] = height
    return Observation(
        depth=CAMERA_HEIGHT - heights,
        fx=FOCAL,
        fy=FOCAL,
        cx=0.5 * WIDTH,
        cy=0.5 * HEIGHT - 1.0,
        position=(*CENTRE, CAMERA_HEIGHT),
        rotation=np.diag([1.0, -1.0, -1.0]),
    )


def context(seed=0, aperture=APERTURE) -> PickContext:
    return PickContext(
        area_centre=CENTRE,
        area_size=AREA,
        aperture=aperture,
        max_aperture=MAX_APERTURE_MM * MM,
        rng=np.random.default_rng(seed),
    )


# A 20 x 40 mm, 30 mm high block in the middle: the plates fit only beside its long sides.
BLOCK = (-0.010, 0.010, -0.020, 0.020, 0.030)


def plate_centres(plan):
    """World (x, y) of the two plates' centres."""
    offset = (0.5 * plan.aperture + 0.0015) * np.array([math.cos(plan.yaw), math.sin(plan.yaw)])
    return np.array([plan.x, plan.y]) + offset, np.array([plan.x, plan.y]) - offset


def relative(plan):
    return plan.x - CENTRE[0], plan.y - CENTRE[1]


def test_fixed_point_picks_the_centre_at_yaw_90():
    plan = FixedPoint().plan(None, context())
    assert (plan.x, plan.y) == CENTRE
    assert plan.yaw == pytest.approx(math.pi / 2)
    assert plan.aperture == APERTURE and plan.spread_width is None and plan.note == ""
    assert plan.as_row()["plan_note"] == ""


def test_random_points_keep_the_plates_inside_the_area_and_follow_the_seed():
    strategy = RandomPoint(wall_clearance=2.0)
    ctx = context(seed=3)
    plans = [strategy.plan(None, ctx) for _ in range(500)]
    offsets = np.array([relative(plan) for plan in plans])
    # Yaw 90: the plates open along y, so they reach PLATE_REACH along y and 12.5 mm along x.
    limit = np.array([0.5 * AREA[0] - 0.0125, 0.5 * AREA[1] - PLATE_REACH]) - 0.002
    assert np.all(np.abs(offsets) <= limit)
    assert np.all(np.abs(offsets).max(axis=0) > 0.9 * limit)  # the whole shrunk area is used
    assert all(plan.yaw == pytest.approx(math.pi / 2) for plan in plans)
    same_seed = context(seed=3)
    assert [strategy.plan(None, same_seed) for _ in range(3)] == plans[:3]
    assert strategy.plan(None, context(seed=4)) != plans[0]


def test_random_point_refuses_an_area_too_small_for_the_plates():
    tiny = PickContext(CENTRE, (0.03, 0.03), APERTURE, MAX_APERTURE_MM * MM, np.random.default_rng(0))
    with pytest.raises(ValueError, match="do not fit"):
        RandomPoint().plan(None, tiny)


def test_gi_picks_the_raised_block_with_both_plates_on_the_floor():
    strategy = GraspabilityPick()
    plan = strategy.plan(observe(BLOCK), context())
    assert strategy.last_result.found and plan.note == ""
    x, y = relative(plan)
    # On the block, centred across it; along it G's plateau is flat, so anywhere on it.
    assert abs(x) <= 0.003 and abs(y) <= 0.020
    assert math.cos(2 * plan.yaw) == pytest.approx(1.0, abs=0.05)  # opening across the block (along x)
    for plate in plate_centres(plan):
        px, py = plate - CENTRE
        assert abs(px) > 0.010 + 0.0015  # beside the block, on the floor
        assert abs(px) < 0.5 * AREA[0] and abs(py) < 0.5 * AREA[1]
    col, row = strategy.last_result.pixel
    assert strategy.last_result.collision_counts[row, col] == 0


def test_gi_ignores_a_noisy_spike_and_anything_outside_the_area():
    scene = observe(BLOCK, (0.10, 0.13, -0.02, 0.02, 0.08))  # a taller block beyond the area's x edge
    depth = np.array(scene.depth)
    depth[140, 190] = 0.05  # one spike inside the area, far from the block
    noisy = Observation(depth, scene.fx, scene.fy, scene.cx, scene.cy, scene.position, scene.rotation)
    plan = GraspabilityPick().plan(noisy, context())
    x, y = relative(plan)
    assert plan.note == "" and abs(x) <= 0.003 and abs(y) <= 0.020


def test_gi_falls_back_to_the_centre_on_a_flat_scene_and_says_so():
    strategy = GraspabilityPick()
    plan = strategy.plan(observe(), context())
    assert not strategy.last_result.found
    assert (plan.x, plan.y) == CENTRE and plan.yaw == pytest.approx(math.pi / 2)
    assert "fell back" in plan.note and plan.as_row()["plan_note"] == plan.note


def test_snp_opens_along_the_line_towards_the_dense_region():
    # The target (the highest block) at -x; a wide mat of material at +x, 1.5 mm lower:
    # below the target's top (contact band 1 mm), above the insertion level (2 mm).
    target = (-0.038, -0.022, -0.008, 0.008, 0.040)
    mat = (0.000, 0.060, -0.030, 0.030, 0.0385)
    observation = observe(target, mat)
    strategy = SpreadAndPick()
    plan = strategy.plan(observation, context())
    result = strategy.last_result
    assert plan.note == "" and -0.038 <= relative(plan)[0] <= -0.022  # u on the target
    v = observation.pixel_to_world(*result.entanglement_pixel)
    assert 0.0 <= v[0] - CENTRE[0] <= 0.060 and abs(v[1] - CENTRE[1]) <= 0.030  # v in the mat
    assert plan.yaw == plan.spread_direction == pytest.approx(math.atan2(v[1] - plan.y, v[0] - plan.x))
    assert math.cos(plan.yaw) > math.cos(math.radians(20))  # roughly +x, towards the mat
    assert plan.spread_width == MAX_APERTURE_MM * MM and plan.aperture == APERTURE


def test_snp_without_a_pose_spreads_at_the_centre_and_notes_both_fallbacks():
    plan = SpreadAndPick().plan(observe(), context())
    assert (plan.x, plan.y) == CENTRE and plan.yaw == plan.spread_direction == pytest.approx(math.pi / 2)
    assert "fell back" in plan.note and "no entanglement peak" in plan.note


def test_random_spread_is_seeded_at_the_gi_point_with_the_widest_spread():
    observation = observe(BLOCK)
    gi = GraspabilityPick().plan(observation, context())
    plans = [RandomSpread().plan(observation, context(seed)) for seed in (7, 7, 8)]
    assert plans[0] == plans[1] and plans[0].spread_direction != plans[2].spread_direction
    for plan in plans:
        assert (plan.x, plan.y) == (gi.x, gi.y)
        assert 0.0 <= plan.spread_direction < math.pi and plan.yaw == plan.spread_direction
        assert plan.spread_width == MAX_APERTURE_MM * MM


def test_bad_levels_are_refused_naming_the_field():
    with pytest.raises(ConfigError, match="collision_band"):
        GraspabilityPick(contact_band=8.0, collision_band=5.0)


@pytest.mark.parametrize(
    "name, kind",
    [("random", RandomPoint), ("gi", GraspabilityPick), ("random_spread", RandomSpread), ("snp", SpreadAndPick)],
)
def test_each_strategy_config_builds_its_strategy(compose_config, name, kind):
    strategy = build(resolve(compose_config([f"strategy={name}"])).strategy)
    assert type(strategy) is kind and strategy.name == name
    assert strategy.needs_observation is (kind is not RandomPoint)
