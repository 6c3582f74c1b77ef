"""One depth image together with the pinhole camera that took it.

Pure numpy, so perception can be tested and reused without a physics engine.
Conventions (OpenCV): the camera looks along its +z axis, image x (column ``u``)
points right and image y (row ``v``) points down, and integer pixel coordinates
are pixel centres. Everything is in metres and radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _read_only(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Observation:
    """Depth (H×W, metres along the optical axis), intrinsics (pixels), camera pose.

    ``position`` is the optical centre in the world, ``rotation`` maps camera axes
    to world axes. The arrays are copied and made read-only so that an observation
    cannot change after it was taken.
    """

    depth: np.ndarray
    fx: float
    fy: float
    cx: float
    cy: float
    position: np.ndarray
    rotation: np.ndarray

    def __post_init__(self) -> None:
        depth = np.array(self.depth, dtype=np.float32)
        position = np.array(self.position, dtype=np.float64)
        rotation = np.array(self.rotation, dtype=np.float64)
        if depth.ndim != 2:
            raise ValueError(f"depth must be H×W, got shape {depth.shape}")
        if position.shape != (3,) or rotation.shape != (3, 3):
            raise ValueError("position must be (3,) and rotation 3×3")
        if not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-9):
            raise ValueError("rotation must be orthonormal")
        object.__setattr__(self, "depth", _read_only(depth))
        object.__setattr__(self, "position", _read_only(position))
        object.__setattr__(self, "rotation", _read_only(rotation))

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, columns) of the image."""
        return self.depth.shape

    def pixel_to_world(self, u, v, depth=None) -> np.ndarray:
        """World points (…, 3) seen at pixel (u, v); ``depth`` defaults to the image's.

        With ``depth=None`` the image is read at the nearest pixel, so (u, v) must
        lie inside the image.
        """
        u = np.asarray(u, dtype=np.float64)
        v = np.asarray(v, dtype=np.float64)
        if depth is None:
            cols, rows = np.rint(u).astype(np.intp), np.rint(v).astype(np.intp)
            height, width = self.shape
            if np.any((cols < 0) | (cols >= width) | (rows < 0) | (rows >= height)):
                raise ValueError("pixel outside the image: pass depth explicitly")
            depth = self.depth[rows, cols]
        z = np.asarray(depth, dtype=np.float64)
        x = (u - self.cx) / self.fx * z
        y = (v - self.cy) / self.fy * z
        camera_points = np.stack(np.broadcast_arrays(x, y, z), axis=-1)
        return camera_points @ self.rotation.T + self.position

    def world_to_pixel(self, points) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Project world points (…, 3) to (u, v, depth along the optical axis)."""
        camera_points = (np.asarray(points, dtype=np.float64) - self.position) @ self.rotation
        x, y, z = np.moveaxis(camera_points, -1, 0)
        return self.fx * x / z + self.cx, self.fy * y / z + self.cy, z

    def pixel_size_at(self, depth):
        """Metres per pixel (along image x) on a surface facing the camera at ``depth``."""
        return np.asarray(depth, dtype=np.float64) / self.fx

    def image_angle_to_world_yaw(self, angle):
        """World yaw (atan2 of world y, x) of an image direction at ``angle``.

        Image angles run from +u towards +v, i.e. clockwise on screen. The map is
        exact for a camera looking straight down with square pixels (fx == fy),
        which is what graspability assumes.
        """
        angle = np.asarray(angle, dtype=np.float64)
        direction = np.stack([np.cos(angle), np.sin(angle), np.zeros_like(angle)], axis=-1)
        world = direction @ self.rotation.T
        return np.arctan2(world[..., 1], world[..., 0])
