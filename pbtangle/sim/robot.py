"""The Sawyer arm with the Actobotics gripper: IK, joint and aperture control, pick motions.

Picking uses three degrees of motion (SPEC 2): the tool points straight down and only
its position and yaw change.  Moves through free space above the pile touch nothing,
so they are made kinematically (joints reset to the IK solution); every motion that can
touch material -- lowering into the pile, closing, spreading, lifting -- is stepped in
the physics with the arm and plate motors doing the work.  The gripper hangs on a sprung
mount (the arm's give): the plates press on whatever is under them with at most the
press limit, however far the arm goes down.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
import yourdfpy
from pybullet import POSITION_CONTROL, VELOCITY_CONTROL, WORLD_FRAME
from pybullet_utils.bullet_client import BulletClient

from pbtangle.config import ConfigError, GripperConfig, RobotConfig
from pbtangle.sim.assets import WRIST_JOINT, mounted_robot_urdf, resource_dir
from pbtangle.sim.world import World

ARM_JOINTS = tuple(f"right_j{i}" for i in range(7))
PLATE_JOINTS = ("left_plate_joint", "right_plate_joint")
TOOL_LINK = "tool_tip"
STALL_TRAVEL = 5e-5  # m of aperture change over the stall window below which the servo has stalled
WRIST_RETURN_SPEED = 0.2  # m/s, EST: how fast the sprung mount springs back out once the load is off
IK_WRIST_DAMPING = 1e6  # IK damping of the mount's DOF (the arm alone reaches a pose; the mount stays out)
IK_TOLERANCE = 2e-4  # m: IK solutions are refined until the tool point is this close


class IKError(RuntimeError):
    """A pose the arm cannot reach with the tool pointing down."""


@dataclass(frozen=True)
class PlateGeometry:
    """Plate sizes read from the gripper URDF (the single source of truth)."""

    thickness: float  # m, along the opening direction
    width: float  # m, lateral, along the plate face
    length: float  # m, along the tool axis
    max_aperture: float  # m, from the joint limits

    @classmethod
    def from_urdf(cls) -> PlateGeometry:
        urdf = yourdfpy.URDF.load(str(resource_dir("urdf") / "actobotics_gripper.urdf"), load_meshes=False)
        size = urdf.link_map["left_plate"].collisions[0].geometry.box.size
        upper = urdf.joint_map["left_plate_joint"].limit.upper
        return cls(thickness=float(size[0]), width=float(size[1]), length=float(size[2]), max_aperture=2 * upper)


def travel_fractions(distance: float, speed: float, acceleration: float, dt: float) -> np.ndarray:
    """Fraction of ``distance`` covered at the end of each step of ``dt``: a trapezoidal speed profile.

    Constant ``acceleration`` up to ``speed``, a cruise, and the mirror-image stop; a
    triangle when the move is too short to reach ``speed``.  The last entry is 1.
    """
    if distance <= 0.0:
        return np.ones(1)
    ramp = speed / acceleration
    if acceleration * ramp**2 > distance:
        ramp = math.sqrt(distance / acceleration)
    peak = acceleration * ramp
    total = 2 * ramp + (distance - peak * ramp) / peak
    t = np.minimum(np.arange(1, max(1, math.ceil(total / dt - 1e-9)) + 1) * dt, total)
    covered = np.where(
        t < ramp,
        0.5 * acceleration * t**2,
        np.where(t < total - ramp, 0.5 * peak * ramp + peak * (t - ramp), distance - 0.5 * acceleration * (total - t) ** 2),
    )
    return covered / distance


def ancestry(link: int, parents: dict[int, int]) -> list[int]:
    """``link`` and every link it hangs from, up to the base (-1 excluded)."""
    chain = []
    while link >= 0:
        chain.append(link)
        link = parents[link]
    return chain


def down_orientation(client: BulletClient, yaw: float) -> tuple[float, ...]:
    """Quaternion of a tool frame whose z axis points straight down, turned by ``yaw``.

    The plates open along the tool x axis, so ``yaw`` is the opening direction in the
    world xy plane.
    """
    return client.getQuaternionFromEuler((math.pi, 0.0, yaw))


class Robot:
    """One Sawyer + Actobotics multibody in a world."""

    def __init__(self, world: World, cfg: RobotConfig, gripper: GripperConfig):
        self.world = world
        self.client = world.client
        self.cfg = cfg
        self.gripper = gripper
        self.plates = PlateGeometry.from_urdf()
        self.body = self.client.loadURDF(
            str(mounted_robot_urdf()),
            basePosition=cfg.base,
            useFixedBase=True,
            flags=self.client.URDF_USE_INERTIA_FROM_FILE,
        )
        names = {self.client.getJointInfo(self.body, j)[1].decode(): j for j in range(self.client.getNumJoints(self.body))}
        links = {self.client.getJointInfo(self.body, j)[12].decode(): j for j in range(self.client.getNumJoints(self.body))}
        self.arm = [names[n] for n in ARM_JOINTS]
        self.plate_joints = [names[n] for n in PLATE_JOINTS]
        self.wrist = names[WRIST_JOINT]
        movable = [j for j in range(self.client.getNumJoints(self.body)) if self.client.getJointInfo(self.body, j)[2] != self.client.JOINT_FIXED]
        self.ik_damping = [IK_WRIST_DAMPING if j == self.wrist else 0.1 for j in movable]
        self.tool = links[TOOL_LINK]
        parents = {j: self.client.getJointInfo(self.body, j)[16] for j in range(self.client.getNumJoints(self.body))}
        self.gripper_links = [j for j in parents if self.wrist in ancestry(j, parents)]  # what hangs on the sprung mount
        self.plate_axes = [np.array(self.client.getJointInfo(self.body, j)[13]) for j in self.plate_joints]
        self.squeezing = False
        self._check_grip_step()
        self.arm_lower = np.array([self.client.getJointInfo(self.body, j)[8] for j in self.arm])
        self.arm_upper = np.array([self.client.getJointInfo(self.body, j)[9] for j in self.arm])
        self.arm_effort = [self.client.getJointInfo(self.body, j)[10] for j in self.arm]
        self.q = np.array(cfg.neutral, dtype=float)
        # Bound once: each BulletClient attribute lookup builds a partial, and these run every step.
        self._contact_points = self.client.getContactPoints
        self._joint_state = self.client.getJointState
        self._link_state = self.client.getLinkState
        self._joint_motor = self.client.setJointMotorControl2
        self._joint_motors = self.client.setJointMotorControlArray
        self._external_force = self.client.applyExternalForce
        world.retimed.append(self._command_holds)
        self.reset(self.q, self.plates.max_aperture)

    def _check_grip_step(self) -> None:
        """Refuse a grip step the servo's speed-force line cannot follow.

        The servo's force is worked out from the plate's speed before each step, so the
        step must stay below twice the time a free plate takes to reach the servo's speed
        (plate mass x no-load speed / stall force), or the plate's speed swings ever wider
        about the no-load speed (explicit Euler on the line).
        """
        plate_mass = self.client.getDynamicsInfo(self.body, self.plate_joints[0])[0]
        tau = plate_mass * self.gripper.plate_speed / self.gripper.plate_force
        grip_step = self.world.settings.time_step / self.world.settings.grip_substeps
        if grip_step >= 2.0 * tau:
            raise ConfigError(
                f"sim.grip_substeps: a grip step of {grip_step * 1e3:.3f} ms is too long for the servo, whose plates "
                f"reach speed in {tau * 1e3:.3f} ms (gripper.squeeze_force {self.gripper.squeeze_force} N); "
                f"the step must be under {2e3 * tau:.3f} ms: raise sim.grip_substeps"
            )

    # --- kinematics -------------------------------------------------------------------

    def solve_ik(self, position: np.ndarray, yaw: float, seed: np.ndarray | None = None) -> np.ndarray:
        """Joint angles that put the tool point at ``position``, pointing down, at ``yaw``, the mount at rest.

        PyBullet's IK starts from the body's current joint state (its ``currentPositions``
        argument does not seed it), so the search runs on a scratch state that is put
        back afterwards; each round restarts from the last answer until the engine's own
        forward kinematics confirm the tool point.
        """
        target = np.asarray(position, dtype=float)
        orientation = down_orientation(self.client, yaw)
        joints = [*self.arm, self.wrist]
        saved = [self.client.getJointState(self.body, j)[:2] for j in joints]
        q = np.array(self.q if seed is None else seed, dtype=float)
        self.client.resetJointState(self.body, self.wrist, 0.0, 0.0)
        try:
            for _ in range(6):
                self._set_arm(q)
                solution = self.client.calculateInverseKinematics(
                    self.body,
                    self.tool,
                    target.tolist(),
                    orientation,
                    jointDamping=self.ik_damping,
                    maxNumIterations=200,
                    residualThreshold=1e-8,
                )
                q = np.clip(np.array(solution[:7]), self.arm_lower, self.arm_upper)
                self._set_arm(q)
                position_now = np.array(self.client.getLinkState(self.body, self.tool, computeForwardKinematics=True)[4])
                if np.linalg.norm(position_now - target) < IK_TOLERANCE:
                    return q
        finally:
            for j, (value, velocity) in zip(joints, saved):
                self.client.resetJointState(self.body, j, value, velocity)
        raise IKError(f"no top-down IK solution within {IK_TOLERANCE * 1e3:.1f} mm at {target.round(4).tolist()}, yaw {yaw:.3f}")

    def _set_arm(self, q: np.ndarray) -> None:
        for j, value in zip(self.arm, q):
            self.client.resetJointState(self.body, j, value, 0.0)

    def tool_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """World position and 3x3 rotation of the tool point."""
        state = self.client.getLinkState(self.body, self.tool, computeForwardKinematics=True)
        rotation = np.array(self.client.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        return np.array(state[4]), rotation

    def wrist_give(self) -> float:
        """How far (m) the sprung mount has given back toward the arm: the plates pressed the press limit there."""
        return -self.client.getJointState(self.body, self.wrist)[0]

    def aperture(self) -> float:
        """Current distance between the plates' inner faces (m)."""
        return sum(self.client.getJointState(self.body, j)[0] for j in self.plate_joints)

    # --- control ----------------------------------------------------------------------

    def set_plate_surface(self, friction: float, squash_stiffness: float | None, squash_damping: float | None) -> None:
        """Per-body friction of both plates, and the item's squash in their contacts (:mod:`pbtangle.materials.squash`).

        A squash of None leaves the plates' contacts as they are: rigid, as loaded (one robot serves one material).
        """
        squash = {} if squash_stiffness is None else {"contactStiffness": squash_stiffness, "contactDamping": squash_damping}
        for j in self.plate_joints:
            self.client.changeDynamics(self.body, j, lateralFriction=friction, **squash)

    def reset(self, q: np.ndarray, aperture: float) -> None:
        """Place the arm and plates kinematically (a free-space move) and hold them there."""
        self.q = np.asarray(q, dtype=float)
        self._set_arm(self.q)
        self.client.resetJointState(self.body, self.wrist, 0.0, 0.0)
        for j in self.plate_joints:
            self.client.resetJointState(self.body, j, 0.5 * aperture, 0.0)
        self.squeezing = False
        self.plate_drive = (0.5 * aperture, self.gripper.plate_speed, self.gripper.plate_force)
        self._command_holds()  # commands the plates once (it used to be twice)

    def _command_holds(self) -> None:
        """(Re)issue the commands that hold a setting: the arm's pose, the sprung mount, the plates' position.

        Called on every change of the time step too (``World.retimed``): a command's force
        limit holds only at the step it was issued at.  The closing servo needs no call:
        it commands the plates before every step.
        """
        self._command_arm(self.q, np.zeros(7))
        self.client.setJointMotorControl2(
            self.body, self.wrist, self.client.POSITION_CONTROL, targetPosition=0.0, force=self.cfg.press_limit, maxVelocity=WRIST_RETURN_SPEED
        )
        if not self.squeezing:
            self.drive_plates(*self.plate_drive)

    def move_above(self, x: float, y: float, z: float, yaw: float, aperture: float) -> None:
        """Free-space move: tool point to (x, y, z), pointing down at ``yaw``, plates set to ``aperture``.

        The plates are symmetric, so ``yaw`` and ``yaw + pi`` are the same grasp; the
        wrist takes whichever of the two its joint limits allow.
        """
        target = np.array([x, y, z])
        failure: IKError | None = None
        for candidate in (yaw, yaw - math.pi, yaw + math.pi):
            try:
                q = self.solve_ik(target, candidate, seed=np.array(self.cfg.neutral))
            except IKError as error:
                failure = error
                continue
            self.yaw = candidate
            self.reset(q, aperture)
            return
        raise failure

    def _command_arm(self, q: np.ndarray, qdot: np.ndarray) -> None:
        self._joint_motors(
            self.body,
            self.arm,
            POSITION_CONTROL,
            targetPositions=q.tolist(),
            targetVelocities=qdot.tolist(),
            forces=self.arm_effort,
            positionGains=[0.3] * 7,
            velocityGains=[1.0] * 7,
        )

    def move_vertical(self, z: float, speed: float, after=None) -> None:
        """Straight-line tool motion to height ``z`` at up to ``speed``, stepped in the physics.

        Joint targets come from IK at 2 mm waypoints, interpolated per step, so the
        tool follows the vertical line without an IK call in every step.  The tool
        speeds up and slows down at the arm's ``max_acceleration``, as a real arm's
        trajectory does: a jump to full speed in one step would shake loose what the
        plates hold (0.2 m/s in 1 ms is 20 g).
        """
        start, _ = self.tool_pose()
        distance = abs(z - start[2])
        waypoints = max(2, int(math.ceil(distance / 0.002)) + 1)
        heights = np.linspace(start[2], z, waypoints)
        path = [self.q]
        for h in heights[1:]:
            path.append(self.solve_ik(np.array([start[0], start[1], h]), self.yaw, seed=path[-1]))
        path = np.array(path)
        fractions = np.linspace(0.0, 1.0, waypoints)
        travel = travel_fractions(distance, speed, self.cfg.max_acceleration, self.world.time_step)
        trajectory = np.column_stack([np.interp(travel, fractions, path[:, i]) for i in range(7)])
        for q in trajectory:
            self._command_arm(q, (q - self.q) / self.world.time_step)
            self.q = q
            self.step(1, after=after)

    def plate_vertical_force(self) -> float:
        """Upward contact force on both plates (N): what resists pushing them down."""
        _, rotation = self.tool_pose()
        down = rotation[:, 2]
        return float(sum(-cp[9] * np.dot(cp[7], down) for cp in self.plate_contacts()))

    def contacts_by_plate(self) -> list[list]:
        """Contact points (pybullet tuples) on each plate, left then right.

        Not cached per step: the points can change between steps (resting and waking
        items change their collision groups there); a per-step cache changed a pick (measured).
        """
        return [self._contact_points(bodyA=self.body, linkIndexA=j) for j in self.plate_joints]

    def plate_contacts(self) -> list:
        """Contact points on either plate."""
        return [cp for points in self.contacts_by_plate() for cp in points]

    def plate_normal_force(self) -> tuple[float, float]:
        """Summed normal force on each plate (N)."""
        return tuple(sum(cp[9] for cp in points) for points in self.contacts_by_plate())

    def drive_plates(self, half_aperture: float, speed: float, force: float) -> None:
        """Position command: move both plates toward ``half_aperture`` at ``speed``, with at most ``force`` each."""
        self.squeezing = False
        self.plate_drive = (half_aperture, speed, force)
        for j in self.plate_joints:
            self.client.setJointMotorControl2(
                self.body, j, self.client.POSITION_CONTROL, targetPosition=half_aperture, force=force, maxVelocity=speed
            )

    def _servo_tick(self) -> None:
        """One step of the closing servo (called before every physics step while squeezing).

        A DC servo's force falls linearly with its speed (its torque-speed line): the stall
        force at rest, nothing at the no-load speed, a brake beyond it.  Each plate gets
        that force for its own closing speed as an external force, which the solver meets
        within the step; a force-limited joint motor cannot do this, its impulse grows only
        iteration by iteration, so it under-delivers or overshoots into the wire
        (PHYSICS-NOTES.md).  The line needs no switch between driving and stalled: the
        switch it replaced flipped a plate between its full and twice its speed from one
        step to the next on a stem pressed on the area, and shot the stem out
        (docs/herb_physics.md, "The servo's speed-force line").
        """
        stall = self.gripper.plate_force
        no_load = self.gripper.plate_speed
        _, rotation = self.tool_pose()
        for j, axis in zip(self.plate_joints, self.plate_axes):
            closing_speed = -self._joint_state(self.body, j)[1]
            push = stall * min(1.0, max(-1.0, 1.0 - closing_speed / no_load))
            where = self._link_state(self.body, j, computeForwardKinematics=True)[0]
            self._external_force(self.body, j, (-push * (rotation @ axis)).tolist(), where, WORLD_FRAME)

    def step(self, steps: int, after=None) -> None:
        """Advance the world with the robot's controllers running (the servo while squeezing)."""
        self.world.step(steps, before=self._servo_tick if self.squeezing else None, after=after)

    def close(self, after=None, stall_time: float = 0.03, max_time: float = 0.6) -> None:
        """Close like the hobby servo, along its speed-force line, until the plates stall on what they hold.

        The plates have stalled when the aperture has changed by less than 0.05 mm over
        ``stall_time``.  The servo keeps squeezing afterwards, through the lift, as the
        real servo holds its stall torque; :meth:`open_to` ends it.
        """
        self.squeezing = True
        for j in self.plate_joints:
            self._joint_motor(self.body, j, VELOCITY_CONTROL, targetVelocity=0.0, force=0.0)  # the servo's force drives them
        window = self.world.steps_for(stall_time)
        history = deque([self.aperture()], maxlen=window + 1)
        for _ in range(self.world.steps_for(max_time)):
            self.step(1, after=after)
            history.append(self.aperture())
            if len(history) > window and abs(history[0] - history[-1]) < STALL_TRAVEL:
                return

    def open_to(self, aperture: float, after=None) -> None:
        """Open the plates outward to ``aperture`` at the servo's speed (the spread, or a release)."""
        target = 0.5 * min(aperture, self.plates.max_aperture)
        distance = max(0.0, target - 0.5 * self.aperture())
        self.drive_plates(target, self.gripper.plate_speed, self.gripper.plate_force)
        self.step(self.world.steps_for(distance / self.gripper.plate_speed + 0.02), after=after)
