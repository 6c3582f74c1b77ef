"""Debug pictures of a GI evaluation are written and readable."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from pbtangle.perception.debug_maps import save_debug_maps
from pbtangle.perception.graspability import GripperFootprint, evaluate_graspability
from pbtangle.perception.observation import Observation

FLOOR = 0.3  # m from the camera
PIXEL = 1e-3  # m per pixel at the floor
GRIPPER = GripperFootprint(aperture=0.040, plate_width=0.025, plate_thickness=0.003)
NAMES = ("depth", "gi", "entanglement", "panel")


def observation(depth: np.ndarray) -> Observation:
    rows, cols = depth.shape
    focal = FLOOR / PIXEL
    return Observation(depth, focal, focal, cols / 2, rows / 2 - 1, (0.0, 0.0, FLOOR), np.diag([1.0, -1.0, -1.0]))


def scene() -> np.ndarray:
    """A block to pick and, beside it, a lower mat for the entanglement peak."""
    depth = np.full((160, 240), FLOOR, dtype=np.float32)
    depth[60:100, 70:90] = FLOOR - 0.030
    depth[50:110, 120:200] = FLOOR - 0.020
    return depth


@pytest.mark.parametrize("flat", [False, True], ids=["pose", "no pose"])
def test_every_picture_is_written_and_readable(tmp_path, flat):
    depth = np.full((160, 240), FLOOR, dtype=np.float32) if flat else scene()
    result = evaluate_graspability(depth, PIXEL, GRIPPER, FLOOR - 0.029, FLOOR - 0.001)
    assert result.found is not flat
    paths = save_debug_maps(result, observation(depth), tmp_path / "maps" / "pick0", GRIPPER, PIXEL)
    assert [path.name for path in paths] == [f"pick0_{name}.png" for name in NAMES]
    for path in paths:
        assert 0 < path.stat().st_size < 300_000
        image = cv2.imread(str(path))
        assert image is not None and image.shape[0] > 160
    panel = cv2.imread(str(paths[-1]))
    assert panel.shape[1] == 3 * 240
    if not flat:  # the white plate outlines are drawn
        assert (cv2.imread(str(paths[0])) == 255).all(axis=-1).any()
