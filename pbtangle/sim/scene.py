"""The world around the pile: floor, table, and the picking container on it.

``kind: box`` (E2-E3) stands a 12.8 x 10.6 x 2 cm box of staples on the scale
(SPEC 5).  All of it is static; vibration is applied to the items as a shaking of
the whole frame (see :mod:`pbtangle.materials.pile`), so no static body has to move.

``kind: open_area`` (E1, E4-E7) is a flat 30 x 25 cm area on the table.  SPEC 5
calls it an *open* area and contrasts it with the staples' box; HARDWARE.md gives
it no walls; the camera's view "just covers the picking area" (SPEC 2): so no rims.
It is a thin board (``area_board``) so that an item pushed off its edge drops below
the area's surface and counts as escaped.  Its picking :class:`Container` is the
area's xy above the board (its height is the re-forming box's, for volume checks).

The re-forming box (SPEC 3: the herbs are tipped into a box and it is emptied onto
the area) is the one moving body: a multibody with a fixed, shapeless base on the
hinge line and one revolute joint along the box's lower -y edge (axis x), turned by
a velocity motor at a hand's speed.  It waits parked under the floor, out of the
camera's and the gripper's way, and :func:`pbtangle.materials.pile.reform` brings
it to its place above the area, fills it, tips it and parks it again.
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


PARK_DEPTH = 0.5  # m below the floor where the re-forming box waits, touching nothing
BOX_MOTOR_FORCE = 20.0  # N m: the hand holding the box (its weight needs ~0.25 N m)


@dataclass(frozen=True)
class ReformBox:
    """The box that re-forms the pile: body, where it works and how it is tipped.

    Angles in rad, positions in m.  ``container`` is its inside standing upright at
    the working place (what :func:`pbtangle.materials.pile.pour` fills).
    """

    body: int
    joint: int
    hinge: np.ndarray  # working place of the hinge line's midpoint
    park: np.ndarray  # where the hinge waits when the box is not used
    container: Container
    tip_angle: float
    tip_speed: float
    hold_time: float  # s at most, tipped, until the box is empty

    def place(self, client: BulletClient) -> None:
        """Stand the box upright at its working place, at rest."""
        self._move(client, self.hinge)

    def stow(self, client: BulletClient) -> None:
        """Park the box under the floor, upright, at rest."""
        self._move(client, self.park)

    def _move(self, client: BulletClient, hinge: np.ndarray) -> None:
        client.resetBasePositionAndOrientation(self.body, hinge.tolist(), [0.0, 0.0, 0.0, 1.0])
        client.resetJointState(self.body, self.joint, 0.0, 0.0)
        self.drive(client, 0.0)

    def angle(self, client: BulletClient) -> float:
        return float(client.getJointState(self.body, self.joint)[0])

    def turn(self, client: BulletClient, speed: float) -> None:
        """Turn at ``speed`` rad/s (the motor holds that speed against the load)."""
        client.setJointMotorControl2(self.body, self.joint, client.VELOCITY_CONTROL, targetVelocity=speed, force=BOX_MOTOR_FORCE)

    def drive(self, client: BulletClient, angle: float) -> None:
        """Hold the box at ``angle``."""
        client.setJointMotorControl2(
            self.body, self.joint, client.POSITION_CONTROL, targetPosition=angle, targetVelocity=0.0, force=BOX_MOTOR_FORCE
        )

    def inside(self, client: BulletClient, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Which of the (n, 3) world ``points`` lie within the box's inner volume, wherever it is turned."""
        state = client.getLinkState(self.body, self.joint, computeForwardKinematics=1)
        origin, rotation = np.array(state[4]), np.array(client.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        local = (points - origin) @ rotation  # into the box link's frame: hinge at 0, box along +y, floor at z = wall
        inner = self.container.inner
        low = np.array([-inner[0] / 2, self._wall, self._wall]) - margin
        high = np.array([inner[0] / 2, self._wall + inner[1], self._wall + inner[2]]) + margin
        return np.all((local >= low) & (local <= high), axis=1)

    @property
    def _wall(self) -> float:
        return float(self.container.floor_z - self.hinge[2])


@dataclass(frozen=True)
class Scene:
    """Body ids of the static world, the container the pile lives in and, for an
    open area, the box that re-forms the pile (``None`` otherwise)."""

    bodies: tuple[int, ...]
    container: Container
    reform: ReformBox | None = None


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
    """Where the pile must stay, without building anything (for checks before physics):
    the box's inside, or the open area above its board."""
    if cfg.kind == "open_area":
        floor_z = cfg.table_height + cfg.area_board * MM
        inner = np.array([*cfg.area, cfg.reform_box[2]]) * MM
        return Container(centre=np.array([cfg.centre_x, cfg.centre_y, floor_z]), inner=inner, floor_z=floor_z)
    floor_z = cfg.table_height + cfg.scale_platform[2] * MM + cfg.box_wall * MM
    return Container(centre=np.array([cfg.centre_x, cfg.centre_y, floor_z]), inner=np.array(cfg.box_inner) * MM, floor_z=floor_z)


def box_parts(inner: np.ndarray, wall: float, origin=(0.0, 0.0, 0.0)) -> list[tuple[tuple, tuple]]:
    """(half extents, centre) of an open-topped box's floor and four walls; ``origin`` is
    the centre of the floor's underside."""
    ox, oy, oz = origin
    parts = [((inner[0] / 2 + wall, inner[1] / 2 + wall, wall / 2), (ox, oy, oz + wall / 2))]
    wall_z = oz + wall + inner[2] / 2
    for sign in (-1, 1):
        parts.append(((wall / 2, inner[1] / 2 + wall, inner[2] / 2), (ox + sign * (inner[0] / 2 + wall / 2), oy, wall_z)))
        parts.append(((inner[0] / 2, wall / 2, inner[2] / 2), (ox, oy + sign * (inner[1] / 2 + wall / 2), wall_z)))
    return parts


def _shapes(client: BulletClient, parts, rgba):
    shape = client.createCollisionShapeArray(
        [client.GEOM_BOX] * len(parts), halfExtents=[list(h) for h, _ in parts], collisionFramePositions=[list(c) for _, c in parts]
    )
    visual = client.createVisualShapeArray(
        [client.GEOM_BOX] * len(parts),
        halfExtents=[list(h) for h, _ in parts],
        visualFramePositions=[list(c) for _, c in parts],
        rgbaColors=[list(rgba)] * len(parts),
    )
    return shape, visual


def _rotate_x(points: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return points @ np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])  # rows: R_x(angle) @ p


def reform_geometry(cfg: SceneConfig) -> tuple[np.ndarray, Container]:
    """Working place of the re-forming box's hinge and its upright inside.

    The hinge is the box's lower -y edge, axis +x; turning it by +angle swings the
    mouth over towards -y.  It stands where, turned by ``reform_tip_angle``, the
    box's lowest point is ``reform_clearance`` above the area and the mouth's centre
    is above the area's centre: the contents drop out below the mouth, so the pile
    forms about the area's centre, where fixed-point picking aims (SPEC 4.1: the
    centre of the pile).  Measured for 30 g of plastic_herb from the E1 box: aiming
    instead the point 2 x mouth centre - lip (151 mm from the hinge) at the area's
    centre put the pile's centre 56 mm off it, 6 mm from below the mouth's centre.
    """
    inner, wall = np.array(cfg.reform_box) * MM, cfg.box_wall * MM
    outer = inner + 2 * wall * np.array([1.0, 1.0, 0.5])
    angle = np.radians(cfg.reform_tip_angle)
    corners = np.array([[x, y, z] for x in (-outer[0] / 2, outer[0] / 2) for y in (0.0, outer[1]) for z in (0.0, outer[2])])
    lowest = min(_rotate_x(corners, a)[:, 2].min() for a in np.linspace(0.0, angle, 46))
    mouth = _rotate_x(np.array([[0.0, outer[1] / 2, outer[2]]]), angle)[0]
    area_z = cfg.table_height + cfg.area_board * MM
    hinge = np.array([cfg.centre_x, cfg.centre_y - mouth[1], area_z + cfg.reform_clearance * MM - lowest])
    floor_z = hinge[2] + wall
    centre = np.array([hinge[0], hinge[1] + wall + inner[1] / 2, floor_z])
    return hinge, Container(centre=centre, inner=inner, floor_z=floor_z)


def _reform_box(client: BulletClient, cfg: SceneConfig, statics: tuple[int, ...]) -> ReformBox:
    inner, wall = np.array(cfg.reform_box) * MM, cfg.box_wall * MM
    hinge, container = reform_geometry(cfg)
    park = np.array([hinge[0], hinge[1], -PARK_DEPTH])
    shape, visual = _shapes(client, box_parts(inner, wall, origin=(0.0, inner[1] / 2 + wall, 0.0)), (0.8, 0.8, 0.9, 1.0))
    outer = inner + 2 * wall
    body = client.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=-1,
        baseVisualShapeIndex=-1,
        basePosition=park.tolist(),
        linkMasses=[cfg.box_mass],
        linkCollisionShapeIndices=[shape],
        linkVisualShapeIndices=[visual],
        linkPositions=[[0.0, 0.0, 0.0]],
        linkOrientations=[[0.0, 0.0, 0.0, 1.0]],
        linkInertialFramePositions=[[0.0, outer[1] / 2, outer[2] / 2]],
        linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]],
        linkParentIndices=[0],
        linkJointTypes=[client.JOINT_REVOLUTE],
        linkJointAxis=[[1.0, 0.0, 0.0]],
    )
    client.changeDynamics(body, 0, lateralFriction=SUPPORT_FRICTION)
    for other in statics:  # a hand holds the box clear of the table; never let it push on it
        client.setCollisionFilterPair(body, other, 0, -1, 0)
    box = ReformBox(
        body=body,
        joint=0,
        hinge=hinge,
        park=park,
        container=container,
        tip_angle=float(np.radians(cfg.reform_tip_angle)),
        tip_speed=float(np.radians(cfg.reform_tip_speed)),
        hold_time=cfg.reform_hold,
    )
    box.stow(client)
    return box


def build_scene(client: BulletClient, cfg: SceneConfig) -> Scene:
    """Floor, table and either the scale with the open-topped box on it, or the open
    area with its (parked) re-forming box."""
    floor = _static_box(client, (2.0, 2.0, 0.01), (0.0, 0.0, -0.01), (0.5, 0.5, 0.5, 1))
    centre_xy = np.array([cfg.centre_x, cfg.centre_y])
    table_half = (0.3, 0.4, cfg.table_height / 2)
    table = _static_box(client, table_half, (*centre_xy, cfg.table_height / 2), (0.6, 0.45, 0.3, 1))
    container = container_for(cfg)
    if cfg.kind == "open_area":
        board = np.array([*cfg.area, cfg.area_board]) * MM
        area = _static_box(client, board / 2, (*centre_xy, cfg.table_height + board[2] / 2), (0.9, 0.9, 0.85, 1))
        statics = (floor, table, area)
        return Scene(bodies=statics, container=container, reform=_reform_box(client, cfg, statics))
    platform = np.array(cfg.scale_platform) * MM
    scale = _static_box(client, platform / 2, (*centre_xy, cfg.table_height + platform[2] / 2), (0.2, 0.2, 0.2, 1))
    base_z = cfg.table_height + platform[2]
    inner = container.inner
    wall = cfg.box_wall * MM
    shape, visual = _shapes(client, box_parts(inner, wall), (0.85, 0.85, 0.9, 1.0))
    box = client.createMultiBody(0.0, shape, visual, basePosition=[*centre_xy, base_z])
    client.changeDynamics(box, -1, lateralFriction=SUPPORT_FRICTION)
    return Scene(bodies=(floor, table, scale, box), container=container)
