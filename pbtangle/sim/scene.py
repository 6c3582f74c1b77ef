"""The static world: floor, table, the scale and the picking container on it.

E2-E3 stand a 12.8 x 10.6 x 2 cm box of staples on the scale (SPEC 5).  All of it is
static; vibration is applied to the items as a shaking of the whole frame (see
:mod:`pbtangle.materials.pile`), so no static body has to move.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pybullet_utils.bullet_client import BulletClient

from pbtangle.config import MM, SceneConfig

SUPPORT_FRICTION = 0.5


@dataclass(frozen=True)
class Container:
    """The inside of the picking box: where items must stay."""

    centre: np.ndarray  # m, centre of the inner floor surface
    inner: np.ndarray  # m, inner x, y, z size
    floor_z: float  # m, inner floor surface height

    @property
    def volume(self) -> float:
        return float(np.prod(self.inner))

    def contains(self, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Which of the (n, 3) ``points`` lie inside the box (xy) and above its floor."""
        half = self.inner[:2] / 2 + margin
        offset = np.abs(points[:, :2] - self.centre[:2])
        return np.all(offset <= half, axis=1) & (points[:, 2] >= self.floor_z - margin)


@dataclass(frozen=True)
class Scene:
    """Body ids of the static world and the container the pile lives in."""

    bodies: tuple[int, ...]
    container: Container


def _static_box(client: BulletClient, half_extents, position, rgba) -> int:
    body = client.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=client.createCollisionShape(client.GEOM_BOX, halfExtents=list(half_extents)),
        baseVisualShapeIndex=client.createVisualShape(client.GEOM_BOX, halfExtents=list(half_extents), rgbaColor=rgba),
        basePosition=list(position),
    )
    client.changeDynamics(body, -1, lateralFriction=SUPPORT_FRICTION)
    return body


def container_for(cfg: SceneConfig) -> Container:
    """Where the box's inside is, without building anything (for checks before physics)."""
    floor_z = cfg.table_height + cfg.scale_platform[2] * MM + cfg.box_wall * MM
    return Container(centre=np.array([cfg.centre_x, cfg.centre_y, floor_z]), inner=np.array(cfg.box_inner) * MM, floor_z=floor_z)


def build_scene(client: BulletClient, cfg: SceneConfig) -> Scene:
    """Floor, table, scale platform and the open-topped box on it."""
    floor = _static_box(client, (2.0, 2.0, 0.01), (0.0, 0.0, -0.01), (0.5, 0.5, 0.5, 1))
    centre_xy = np.array([cfg.centre_x, cfg.centre_y])
    table_half = (0.3, 0.4, cfg.table_height / 2)
    table = _static_box(client, table_half, (*centre_xy, cfg.table_height / 2), (0.6, 0.45, 0.3, 1))
    platform = np.array(cfg.scale_platform) * MM
    scale = _static_box(client, platform / 2, (*centre_xy, cfg.table_height + platform[2] / 2), (0.2, 0.2, 0.2, 1))
    base_z = cfg.table_height + platform[2]
    container = container_for(cfg)
    inner = container.inner
    wall = cfg.box_wall * MM
    parts = [((inner[0] / 2 + wall, inner[1] / 2 + wall, wall / 2), (0.0, 0.0, wall / 2))]
    wall_z = wall + inner[2] / 2
    for sign in (-1, 1):
        parts.append(((wall / 2, inner[1] / 2 + wall, inner[2] / 2), (sign * (inner[0] / 2 + wall / 2), 0.0, wall_z)))
        parts.append(((inner[0] / 2, wall / 2, inner[2] / 2), (0.0, sign * (inner[1] / 2 + wall / 2), wall_z)))
    shape = client.createCollisionShapeArray(
        [client.GEOM_BOX] * len(parts), halfExtents=[list(h) for h, _ in parts], collisionFramePositions=[list(c) for _, c in parts]
    )
    visual = client.createVisualShapeArray(
        [client.GEOM_BOX] * len(parts),
        halfExtents=[list(h) for h, _ in parts],
        visualFramePositions=[list(c) for _, c in parts],
        rgbaColors=[[0.85, 0.85, 0.9, 1.0]] * len(parts),
    )
    box = client.createMultiBody(0.0, shape, visual, basePosition=[*centre_xy, base_z])
    client.changeDynamics(box, -1, lateralFriction=SUPPORT_FRICTION)
    return Scene(bodies=(floor, table, scale, box), container=container)
