"""Overhead depth camera standing for the Intel RealSense D435i (shared/HARDWARE.md).

The camera stands straight above the picking area at the height where its field
of view just covers the area (SPEC 2) and renders with PyBullet's tiny renderer,
which draws visual shapes only. Its image axes are chosen so that image x
(columns) is world +x and image y (rows) is world −y; the optical axis (+z) is
world −z. Hence an image angle α (from +u towards +v) is the world yaw −α.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pybullet_utils.bullet_client import BulletClient

from pbtangle.config import require
from pbtangle.perception.observation import Observation

# Camera axes in world axes (columns): x → +x, y → −y, z (optical axis) → −z.
_LOOKING_DOWN = np.diag([1.0, -1.0, -1.0])
# OpenGL cameras look along −z with y up: the OpenCV frame with y and z flipped.
_CV_TO_GL = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True)
class CameraSpec:
    """Image size, optics and stereo-noise model of the depth camera.

    Default 424×240: a real D435i depth mode with the aspect ratio of the 848×480
    "best" mode, rendered by the tiny renderer in about 25–35 ms where 848×480
    takes 100–135 ms (measured on the 2-core dev machine), with ~1 mm pixels over
    a 30 × 25 cm area. Pass 848×480 when perception detail matters more than speed.
    """

    width: int = 424
    height: int = 240
    hfov_deg: float = 87.0
    near: float = 0.1
    far: float = 2.0
    noise: bool = True
    subpixel: float = 0.08
    baseline: float = 0.05
    min_height: float = 0.2  # m: the D435i's minimum range (~0.17 m at 848 px) plus a margin

    def __post_init__(self) -> None:
        require(self.width > 0 and self.height > 0, "camera.width", "image size must be positive")
        require(0.0 < self.hfov_deg < 180.0, "camera.hfov_deg", "must lie in (0, 180)")
        require(0.0 < self.near < self.far, "camera.near", "need 0 < near < far")
        require(self.near < self.min_height < self.far, "camera.min_height", "must lie between near and far")
        require(self.subpixel >= 0.0 and self.baseline > 0.0, "camera.subpixel", "need subpixel >= 0 and baseline > 0")

    @property
    def vfov_deg(self) -> float:
        """Vertical field of view for square pixels (what computeProjectionMatrixFOV takes)."""
        half = math.atan(math.tan(math.radians(self.hfov_deg) / 2.0) * self.height / self.width)
        return math.degrees(2.0 * half)

    @property
    def focal_px(self) -> float:
        """Focal length in pixels, f_px = 0.5·W / tan(HFOV/2)."""
        return 0.5 * self.width / math.tan(math.radians(self.hfov_deg) / 2.0)

    def depth_sigma(self, depth):
        """RMS stereo depth noise σ_z = z²·ε / (f_px·B), metres."""
        return np.asarray(depth) ** 2 * self.subpixel / (self.focal_px * self.baseline)


def camera_height_to_cover(area_x: float, area_y: float, spec: CameraSpec) -> float:
    """Height above the surface at which the view just covers area_x (image x) × area_y."""
    half_h = math.tan(math.radians(spec.hfov_deg) / 2.0)
    half_v = math.tan(math.radians(spec.vfov_deg) / 2.0)
    return max(0.5 * area_x / half_h, 0.5 * area_y / half_v)


class OverheadCamera:
    """A depth camera straight above ``look_at`` whose view just covers ``area_size``.

    A small area (the staple box) would bring the camera inside the sensor's minimum
    range; it then stands at ``spec.min_height`` and sees a little more than the area.

    ``look_at`` is the centre of the picking area on its surface (x, y, z) and
    ``area_size`` its (x, y) extent in metres.
    """

    def __init__(
        self,
        client: BulletClient,
        spec: CameraSpec,
        look_at,
        area_size: tuple[float, float],
    ) -> None:
        self.client = client
        self.spec = spec
        self.height = max(camera_height_to_cover(*area_size, spec), spec.min_height)
        if not spec.near < self.height < spec.far:
            raise ValueError(
                f"camera height {self.height:.3f} m lies outside the clip range "
                f"[{spec.near}, {spec.far}] m"
            )
        self.position = np.asarray(look_at, dtype=np.float64).reshape(3) + (0.0, 0.0, self.height)
        self.rotation = _LOOKING_DOWN
        gl_to_world = np.eye(4)
        gl_to_world[:3, :3] = self.rotation @ _CV_TO_GL
        gl_to_world[:3, 3] = self.position
        # PyBullet wants the world-to-camera matrix flattened column-major.
        self.view_matrix = tuple(np.linalg.inv(gl_to_world).flatten(order="F"))
        self.projection_matrix = client.computeProjectionMatrixFOV(
            fov=spec.vfov_deg, aspect=spec.width / spec.height, nearVal=spec.near, farVal=spec.far
        )
        # Intrinsics read back from the projection matrix, so they cannot disagree.
        self.fx = 0.5 * spec.width * self.projection_matrix[0]
        self.fy = 0.5 * spec.height * self.projection_matrix[5]
        # The tiny renderer samples image pixel (c, r) at viewport point (c, H − 1 − r),
        # a pixel corner rather than its centre, hence not (W − 1)/2, (H − 1)/2.
        # Measured residual: under half a pixel (its rasteriser's rounding).
        self.cx = 0.5 * spec.width
        self.cy = 0.5 * spec.height - 1.0

    def render(self, rng: np.random.Generator | None = None) -> Observation:
        """Render metric depth; with noise on, ``rng`` (seeded by the caller) is required."""
        spec = self.spec
        if spec.noise and rng is None:
            raise ValueError("camera noise is on: pass a seeded numpy Generator")
        _, _, _, z_buffer, _ = self.client.getCameraImage(
            spec.width,
            spec.height,
            viewMatrix=self.view_matrix,
            projectionMatrix=self.projection_matrix,
            renderer=self.client.ER_TINY_RENDERER,
        )
        d = np.asarray(z_buffer, dtype=np.float64).reshape(spec.height, spec.width)
        depth = spec.far * spec.near / (spec.far - (spec.far - spec.near) * d)
        if spec.noise:
            depth += spec.depth_sigma(depth) * rng.standard_normal(depth.shape)
        return Observation(
            depth=depth.astype(np.float32),
            fx=self.fx,
            fy=self.fy,
            cx=self.cx,
            cy=self.cy,
            position=self.position,
            rotation=self.rotation,
        )
