"""Graspability Index (SPEC 4.3) and entanglement map (SPEC 4.4) on synthetic depth maps."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from pbtangle.perception.graspability import (
    GraspabilityParams,
    GripperFootprint,
    evaluate_graspability,
    gripper_masks,
)

PIXEL = 1e-3  # 1 mm pixels keep the scenes readable
FLOOR = 0.5  # floor depth, m
GRIPPER = GripperFootprint(aperture=0.040, plate_width=0.025, plate_thickness=0.003)
TIPS_ON_FLOOR = FLOOR - 0.001  # insertion depth: tips just touch the floor


def scene(shape=(160, 240)) -> np.ndarray:
    return np.full(shape, FLOOR, dtype=np.float32)


def add_block(depth, cols, rows, height):
    depth[rows[0]:rows[1], cols[0]:cols[1]] = FLOOR - height


def plate_pixels(result):
    """(rows, cols) of the plate footprints placed at the chosen pose."""
    _, plates = gripper_masks(GRIPPER, result.yaw, PIXEL)
    rows, cols = np.nonzero(plates)
    half = plates.shape[0] // 2
    return rows - half + result.pixel[1], cols - half + result.pixel[0]


def grasp(depth, contact_depth, **params):
    return evaluate_graspability(depth, PIXEL, GRIPPER, contact_depth, TIPS_ON_FLOOR,
                                 GraspabilityParams(**params))


def three_blocks():
    """SPEC 4.3: three blocks side by side, 15 mm gaps, the middle one highest."""
    depth = scene()
    add_block(depth, (60, 90), (50, 110), 0.025)
    add_block(depth, (105, 135), (50, 110), 0.040)
    add_block(depth, (150, 180), (50, 110), 0.025)
    return depth


def test_three_blocks_pick_the_middle_one_with_plates_in_the_gaps():
    result = grasp(three_blocks(), contact_depth=FLOOR - 0.040 + 0.001)
    assert result.found, result.reason
    col, row = result.pixel
    assert 105 <= col < 135 and 50 <= row < 110  # on the middle block
    assert abs(col - 119.5) <= 1.5  # centred between the gaps
    assert result.yaw == 0.0  # opening across the blocks
    assert result.collision_counts[row, col] == 0  # plates clear
    assert result.contact_counts[row, col] > 0
    plate_rows, plate_cols = plate_pixels(result)
    in_gaps = (((plate_cols >= 90) & (plate_cols < 105))
               | ((plate_cols >= 135) & (plate_cols < 150)))
    assert in_gaps.all() and (plate_cols < 105).any() and (plate_cols >= 135).any()
    # u is the argmax of f over (x, y, θ).
    assert np.unravel_index(np.argmax(result.score_map), result.score_map.shape) == (row, col)
    assert result.score == result.score_map[row, col] == result.graspability[row, col]
    assert result.score == result.yaw_scores.max()
    assert (result.yaw_scores[result.yaws > 0] < result.score).all()


def test_isolated_block_is_straddled_across_its_narrow_side():
    # A 20 × 50 mm block whose long side runs at 60° in the image.
    depth = scene()
    centre, long_axis = (120.0, 80.0), math.radians(60)
    corners = cv2.boxPoints((centre, (50.0, 20.0), math.degrees(long_axis)))
    cv2.fillConvexPoly(depth, np.rint(corners).astype(np.int32), FLOOR - 0.030)
    result = grasp(depth, contact_depth=FLOOR - 0.029, n_yaws=12)
    assert result.found, result.reason
    assert result.yaw == pytest.approx(long_axis + math.pi / 2)  # 150°: across the block
    col, row = result.pixel
    assert result.collision_counts[row, col] == 0
    offset = np.subtract((col, row), centre)
    assert abs(offset @ (-math.sin(long_axis), math.cos(long_axis))) <= 1.5  # on the block's axis
    assert abs(offset @ (math.cos(long_axis), math.sin(long_axis))) <= 25  # within its length
    plate_rows, plate_cols = plate_pixels(result)
    opening = (math.cos(result.yaw), math.sin(result.yaw))
    side = (np.stack([plate_cols, plate_rows], axis=1) - centre) @ opening
    assert (side > 10).any() and (side < -10).any() and (np.abs(side) > 10).all()


@pytest.mark.parametrize("contact_depth", [FLOOR - 0.01, FLOOR])
def test_flat_scene_has_nothing_to_grasp(contact_depth):
    result = grasp(scene(), contact_depth)
    assert not result.found
    assert result.reason.startswith("nothing to grasp")
    assert result.pixel is None and result.graspability is None
    assert not result.yaw_scores.any()


def test_everything_above_the_insertion_depth_collides():
    depth = np.full((160, 240), FLOOR - 0.020, dtype=np.float32)
    add_block(depth, (100, 130), (60, 100), 0.040)
    result = grasp(depth, contact_depth=FLOOR - 0.039)
    assert not result.found
    assert result.reason == "no graspable pose: every pose collides"


def test_an_image_smaller_than_the_gripper_collides():
    depth = np.full((20, 30), FLOOR, dtype=np.float32)
    add_block(depth, (10, 20), (5, 15), 0.030)
    result = grasp(depth, contact_depth=FLOOR - 0.029)
    assert not result.found
    assert result.reason == "no graspable pose: every pose collides"


def test_plates_may_not_hang_off_the_image():
    # A ridge along the left edge: any pose with the ridge between the plates puts
    # one plate off the image (both plates on the floor would bound a region clear
    # of the ridge).
    depth = scene()
    add_block(depth, (0, 20), (0, 160), 0.030)
    result = grasp(depth, contact_depth=FLOOR - 0.029)
    assert not result.found
    assert result.reason.startswith("no graspable pose: no collision-free pose")
    depth = scene()
    add_block(depth, (30, 50), (0, 160), 0.030)
    assert grasp(depth, contact_depth=FLOOR - 0.029).found


def test_entanglement_peak_lies_on_the_densest_material():
    depth = scene()
    add_block(depth, (110, 130), (65, 95), 0.030)  # target
    add_block(depth, (175, 235), (20, 140), 0.020)  # dense mat on the right
    for col in (30, 50, 70):  # sparse strands on the left
        add_block(depth, (col, col + 2), (20, 140), 0.020)
    result = grasp(depth, contact_depth=FLOOR - 0.029)
    assert result.found, result.reason
    col, row = result.pixel
    v_col, v_row = result.entanglement_pixel
    assert 110 <= col < 130 and 65 <= row < 95
    assert 175 <= v_col < 235 and 20 <= v_row < 140
    assert result.collision_counts[v_row, v_col] > 0
    peak = result.entanglement[result.collision_counts > 0].max()
    assert result.entanglement[v_row, v_col] == peak
    assert result.line_angle == pytest.approx(math.atan2(v_row - row, v_col - col))
    assert math.cos(result.line_angle) > 0.9  # from u towards the mat


@pytest.mark.parametrize("aperture", [0.030, 0.040])
def test_masks_have_the_right_area_spacing_and_rotation(aperture):
    pixel = 0.5e-3
    gripper = GripperFootprint(aperture=aperture, plate_width=0.025, plate_thickness=0.003)
    plate_area = gripper.plate_thickness * gripper.plate_width / pixel**2
    for yaw in (0.0, math.pi / 3, math.pi / 2, 2.5):
        contact, plates = gripper_masks(gripper, yaw, pixel)
        assert plates.sum() == pytest.approx(2 * plate_area, rel=0.05)
        assert contact.sum() == pytest.approx(aperture * gripper.plate_width / pixel**2, rel=0.05)
        assert np.array_equal(plates, plates[::-1, ::-1])
        assert np.array_equal(contact, contact[::-1, ::-1])
        assert not (contact * plates).any()
        count, _, _, centroids = cv2.connectedComponentsWithStats(plates.astype(np.uint8))
        assert count == 3  # background and two plates
        half = plates.shape[0] // 2
        direction = np.array([math.cos(yaw), math.sin(yaw)])  # (col, row)
        reach = (aperture + gripper.plate_thickness) / 2 / pixel
        expected = sorted([tuple(half + reach * direction), tuple(half - reach * direction)])
        np.testing.assert_allclose(sorted(map(tuple, centroids[1:])), expected, atol=0.5)
    _, plates = gripper_masks(gripper, 0.0, pixel)
    cols = np.flatnonzero(plates.any(axis=0))
    gap = np.diff(cols).max() - 1  # pixels strictly between the plates
    assert abs(gap - aperture / pixel) <= 1


def test_matches_a_full_image_filter2d_sweep():
    """The windowed DFT sweep gives what the plain full-image formulation gives."""
    rng = np.random.default_rng(3)
    depth = scene()
    for _ in range(40):
        col, row = rng.integers(0, 240), rng.integers(0, 160)
        add_block(depth, (col, col + rng.integers(2, 15)), (row, row + rng.integers(2, 15)),
                  rng.uniform(0.005, 0.040))
    contact_depth, params = float(depth.min()) + 0.008, GraspabilityParams()
    result = evaluate_graspability(depth, PIXEL, GRIPPER, contact_depth, TIPS_ON_FLOOR, params)
    assert result.found, result.reason

    sigma = params.sigma / PIXEL
    side = 2 * math.ceil(3 * sigma) + 1
    contact = (depth <= contact_depth).astype(np.float32)
    collision = np.pad((depth <= TIPS_ON_FLOOR).astype(np.float32), 60, constant_values=1)
    scores = []
    for yaw in params.yaws:
        contact_mask, plate_mask = gripper_masks(GRIPPER, float(yaw), PIXEL)
        w_c = cv2.filter2D(contact, -1, contact_mask, borderType=cv2.BORDER_CONSTANT)
        w_cp = cv2.filter2D(collision, -1, plate_mask,
                            borderType=cv2.BORDER_CONSTANT)[60:-60, 60:-60]
        free = w_cp < 0.5
        g = cv2.GaussianBlur(((w_c > 0.5) & free).astype(np.float32), (side, side), sigma,
                             borderType=cv2.BORDER_CONSTANT)
        scores.append(g * free)
        if yaw == result.yaw:
            np.testing.assert_array_equal(result.contact_counts, np.rint(w_c))
    np.testing.assert_allclose(result.yaw_scores, [s.max() for s in scores], atol=1e-6)
    best = scores[int(np.argmax(result.yaw_scores))]
    assert best[result.pixel[1], result.pixel[0]] == pytest.approx(best.max(), abs=1e-6)
