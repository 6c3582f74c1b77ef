"""The overhead camera sees a box of known size where and as deep as geometry says."""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator

import numpy as np
import pybullet
import pytest
from pybullet_utils.bullet_client import BulletClient

from pbtangle.sim.camera import CameraSpec, OverheadCamera, camera_height_to_cover

AREA = (0.30, 0.25)  # E1/E4 open picking area, m
BOX_HALF = np.array([0.020, 0.010, 0.015])  # 40 × 20 mm footprint, 30 mm tall
BOX_CENTRE = np.array([0.060, 0.040, 0.015])  # off-centre, standing on z = 0


@contextlib.contextmanager
def box_scene() -> Iterator[BulletClient]:
    """A floor whose top is z = 0 and the box on it, both with visual shapes."""
    client = BulletClient(connection_mode=pybullet.DIRECT)
    try:
        for half, centre in (((0.5, 0.5, 0.005), (0.0, 0.0, -0.005)), (BOX_HALF, BOX_CENTRE)):
            client.createMultiBody(
                baseMass=0.0,
                baseCollisionShapeIndex=client.createCollisionShape(
                    client.GEOM_BOX, halfExtents=half),
                baseVisualShapeIndex=client.createVisualShape(client.GEOM_BOX, halfExtents=half),
                basePosition=centre,
            )
        yield client
    finally:
        client.disconnect()


def top_corners() -> np.ndarray:
    top = BOX_CENTRE[2] + BOX_HALF[2]
    return np.array([[BOX_CENTRE[0] + sx * BOX_HALF[0], BOX_CENTRE[1] + sy * BOX_HALF[1], top]
                     for sx in (-1, 1) for sy in (-1, 1)])


def test_height_just_covers_the_area():
    spec = CameraSpec()
    height = camera_height_to_cover(*AREA, spec)
    half_x = height * math.tan(math.radians(spec.hfov_deg) / 2)
    half_y = height * math.tan(math.radians(spec.vfov_deg) / 2)
    assert half_x >= AREA[0] / 2 - 1e-12 and half_y >= AREA[1] / 2 - 1e-12
    assert min(half_x - AREA[0] / 2, half_y - AREA[1] / 2) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("size", [(424, 240), (848, 480)])
def test_box_shows_at_the_right_pixels_and_depth(size):
    spec = CameraSpec(width=size[0], height=size[1], noise=False)
    with box_scene() as client:
        camera = OverheadCamera(client, spec, look_at=(0.0, 0.0, 0.0), area_size=AREA)
        obs = camera.render()
    assert obs.fx == pytest.approx(spec.focal_px, rel=1e-6)
    assert obs.fy == pytest.approx(obs.fx, rel=1e-6)

    top_depth = camera.height - 2 * BOX_HALF[2]
    u, v, z = obs.world_to_pixel(top_corners())
    np.testing.assert_allclose(z, top_depth, atol=1e-12)
    rows, cols = np.nonzero(np.abs(obs.depth - top_depth) < 1e-3)
    for seen, predicted in ((cols.min(), u.min()), (cols.max(), u.max()),
                            (rows.min(), v.min()), (rows.max(), v.max())):
        assert abs(seen - predicted) <= 1.5
    # Image x is world +x and image y is world −y: the box (+x, +y) sits right and up.
    assert u.min() > spec.width / 2 and v.max() < spec.height / 2

    inside = obs.depth[math.ceil(v.min()) + 1:math.floor(v.max()) - 1,
                       math.ceil(u.min()) + 1:math.floor(u.max()) - 1]
    np.testing.assert_allclose(inside, top_depth, atol=1e-3)
    assert obs.depth[2, 2] == pytest.approx(camera.height, abs=1e-3)  # bare floor


def test_pixel_to_world_round_trips():
    with box_scene() as client:
        obs = OverheadCamera(client, CameraSpec(noise=False), (0.0, 0.0, 0.0), AREA).render()
    points = np.random.default_rng(1).uniform((-0.15, -0.12, 0.0), (0.15, 0.12, 0.05), (50, 3))
    u, v, z = obs.world_to_pixel(points)
    np.testing.assert_allclose(obs.pixel_to_world(u, v, z), points, atol=1e-12)
    # With the image's own depth, a pixel on the box top lands on the box top.
    u, v, _ = obs.world_to_pixel(BOX_CENTRE + (0.0, 0.0, BOX_HALF[2]))
    np.testing.assert_allclose(obs.pixel_to_world(round(float(u)), round(float(v))),
                               BOX_CENTRE + (0.0, 0.0, BOX_HALF[2]), atol=2e-3)
    assert obs.image_angle_to_world_yaw(0.3) == pytest.approx(-0.3)


def test_noise_follows_the_stereo_model_and_is_seeded():
    spec = CameraSpec(noise=True)
    with box_scene() as client:
        camera = OverheadCamera(client, spec, (0.0, 0.0, 0.0), AREA)
        clean = OverheadCamera(client, CameraSpec(noise=False), (0.0, 0.0, 0.0), AREA).render()
        first = camera.render(np.random.default_rng(7))
        again = camera.render(np.random.default_rng(7))
        other = camera.render(np.random.default_rng(8))
        with pytest.raises(ValueError):
            camera.render()
    np.testing.assert_array_equal(first.depth, again.depth)
    assert not np.array_equal(first.depth, other.depth)

    top_depth = camera.height - 2 * BOX_HALF[2]
    u, v, _ = clean.world_to_pixel(top_corners())
    rows = slice(math.ceil(v.min()) + 1, math.floor(v.max()) - 1)
    cols = slice(math.ceil(u.min()) + 1, math.floor(u.max()) - 1)
    error = (first.depth - clean.depth)[rows, cols].astype(np.float64)
    model = top_depth**2 * spec.subpixel / (spec.focal_px * spec.baseline)
    assert error.size > 300
    assert error.std() == pytest.approx(model, rel=0.2)
    assert abs(error.mean()) < 4 * model / math.sqrt(error.size)
