"""An Observation is a fixed pinhole picture: its maps between pixels and the world agree.

Pure numpy, no physics engine: a synthetic camera 0.5 m above z = 0 looking straight down.
"""

from __future__ import annotations

import numpy as np
import pytest

from pbtangle.perception.observation import Observation

HEIGHT = 0.5  # m, optical centre above the floor
FOCAL = 400.0  # px
ROWS, COLS = 60, 80
LOOKING_DOWN = np.diag([1.0, -1.0, -1.0])  # camera x = world x, camera y = world -y, z down


def flat_floor(**changes) -> Observation:
    fields = dict(depth=np.full((ROWS, COLS), HEIGHT), fx=FOCAL, fy=FOCAL, cx=COLS / 2,
                  cy=ROWS / 2, position=(0.0, 0.0, HEIGHT), rotation=LOOKING_DOWN)
    fields.update(changes)
    return Observation(**fields)


def test_the_floor_seen_at_any_pixel_lies_on_the_floor_under_it():
    obs = flat_floor()
    u, v = np.meshgrid(np.arange(COLS), np.arange(ROWS))
    points = obs.pixel_to_world(u, v)
    np.testing.assert_allclose(points[..., 2], 0.0, atol=1e-12)
    # The optical centre's pixel is straight below the camera; one pixel is depth / f wide.
    np.testing.assert_allclose(obs.pixel_to_world(COLS / 2, ROWS / 2, HEIGHT), (0.0, 0.0, 0.0))
    step = obs.pixel_to_world(COLS / 2 + 1, ROWS / 2, HEIGHT)[0]
    assert step == pytest.approx(obs.pixel_size_at(HEIGHT)) == pytest.approx(HEIGHT / FOCAL)


def test_world_points_project_back_to_their_pixel_and_depth():
    obs = flat_floor()
    points = np.random.default_rng(3).uniform((-0.04, -0.03, 0.0), (0.04, 0.03, 0.1), (40, 3))
    u, v, z = obs.world_to_pixel(points)
    np.testing.assert_allclose(z, HEIGHT - points[:, 2])
    np.testing.assert_allclose(obs.pixel_to_world(u, v, z), points, atol=1e-12)
    # World +y is image up (row numbers fall), world +x is image right.
    u0, v0, _ = obs.world_to_pixel((0.0, 0.0, 0.0))
    u1, v1, _ = obs.world_to_pixel((0.01, 0.01, 0.0))
    assert u1 > u0 and v1 < v0


def test_image_angles_turn_into_world_yaws_mirrored_by_the_downward_view():
    obs = flat_floor()
    # Image angles run clockwise on screen; seen from above the world's run counter-clockwise.
    np.testing.assert_allclose(obs.image_angle_to_world_yaw([0.0, 0.3, np.pi / 2]),
                               [0.0, -0.3, -np.pi / 2], atol=1e-12)


def test_an_observation_cannot_change_after_it_was_taken():
    depth = np.full((ROWS, COLS), HEIGHT)
    obs = flat_floor(depth=depth)
    depth[0, 0] = 0.1  # the caller's array is copied
    assert obs.depth[0, 0] == pytest.approx(HEIGHT)
    for array in (obs.depth, obs.position, obs.rotation):
        with pytest.raises(ValueError):
            array[0] = 0.0


@pytest.mark.parametrize("changes, message", [
    (dict(depth=np.zeros(5)), "H×W"),
    (dict(position=(0.0, 0.0)), "position"),
    (dict(rotation=np.diag([1.0, 1.0, 2.0])), "orthonormal"),
])
def test_malformed_cameras_are_refused(changes, message):
    with pytest.raises(ValueError, match=message):
        flat_floor(**changes)


def test_reading_the_image_outside_it_asks_for_an_explicit_depth():
    obs = flat_floor()
    with pytest.raises(ValueError, match="outside the image"):
        obs.pixel_to_world(COLS, 0)
    assert obs.pixel_to_world(COLS, 0, HEIGHT)[2] == pytest.approx(0.0)
