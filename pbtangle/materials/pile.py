"""Forming piles and keeping them: pour, settle, vibrate, snapshot.

A pile is poured once from seeded random poses in waves (one layer of items at a
time, dropped from just above the pile so that a thin wire never falls fast enough
to tunnel through another) and settles until every item is at rest.  Compact items
(staples) fall in random orientations on a grid spaced by their largest extent;
elongated items (herb strands: a material with a ``footprint``) fall lying down,
side by side across the box and along its long side, so that a wave holds several
of them instead of one (:func:`lying_slots`).

Before each staple pick the rig runs a vibration motor for 10 s; here the box's
shaking is applied as the equivalent fictitious force (a time-varying gravity on
every item), which is exact for a rigidly translating frame and needs no moving
static body.

Herbs on an open area are instead re-formed before every pick (SPEC 3): poured into
the scene's re-forming box, settled, tipped out onto the area and settled again
(:func:`reform`).

Every formation ends by releasing items wedged into each other (:meth:`Pile.free_jams`):
such a wedge holds still at the pile's step, but blows up at the grip's.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from pbtangle.config import SceneConfig, SimConfig
from pbtangle.sim import soft
from pbtangle.sim.scene import Container, Scene
from pbtangle.sim.world import World

POUR_DROP = 0.012  # m above the pile top that each wave starts from
POUR_GAP = 0.002  # m between neighbouring items of a wave
POUR_YAW_JITTER = math.radians(3.0)  # rad: lying items turn at most this far off the box's long side
LANDED_SPEED = 0.05  # m/s: a wave has landed when its items are this slow
CHECK_EVERY = 10  # steps between velocity checks while settling
# An overlap between items deeper than half the thinnest feature (a blade, a wire) is no
# resting contact: one part has passed into the other.  Wedged so under friction, it does
# not come apart, and its contact force grows with the contact ERP: a 1.5 g wild rocket
# pile with a lobe 0.53 mm into a stem held it at 0.11 N (7 times the pile's weight) at the
# pile's step, and at the grip's finer steps at 1.5 N (ERP 0.025) to 16 N (ERP 0.8), when
# the strand shot off at 3.5 m/s with the robot parked above; every pick on that pile blew
# up, at 19-32 m/s (docs/herb_physics.md, "Wedged items").
JAM_DEPTH = 0.5  # of the material's thinnest feature
JAM_RELEASE_TIME = 0.1  # s stepped with the wedged links frictionless (that lobe was out within 20 ms, at rest by 80)
JAM_ROUNDS = 3  # release-and-settle rounds before a pile is left as it is


@dataclass
class SettleResult:
    settled: bool
    sim_time: float
    max_speed: float


@dataclass
class Pile:
    """The items of one pile, their masses and the world they live in."""

    world: World
    container: Container
    bodies: list[int]
    masses: np.ndarray
    formation: ReformResult | None = None  # how :func:`reform` made it (None: poured in place or rebuilt)
    jams_freed: int = 0  # wedged item parts :meth:`free_jams` has released (re-formed: in the box too)

    @property
    def client(self):
        return self.world.client

    def positions(self) -> np.ndarray:
        return np.array([self.client.getBasePositionAndOrientation(b)[0] for b in self.bodies])

    def speeds(self, bodies: list[int] | None = None) -> np.ndarray:
        """Fastest point speed of each item: base and every link of a multibody (a whipping leaf counts)."""
        return np.array([body_speed(self.client, b) for b in (bodies or self.bodies)])

    def top_z(self) -> float:
        """Height of the highest point of any item (m)."""
        return max(body_bounds(self.client, b)[1][2] for b in self.bodies)

    def escaped(self, ignore=()) -> int:
        """Items, other than those in ``ignore`` (e.g. the ones held up), no longer inside the container."""
        skip = set(ignore)
        kept = [i for i, b in enumerate(self.bodies) if b not in skip]
        return int(np.sum(~self.container.contains(self.positions()[kept], margin=0.002))) if kept else 0

    def settle(self, sim: SimConfig, bodies: list[int] | None = None, speed: float | None = None, max_time: float | None = None) -> SettleResult:
        """Step until every item (of ``bodies``) is slower than ``speed``, or time runs out."""
        threshold = sim.settle_speed if speed is None else speed
        limit = self.world.sim_time + (sim.settle_max_time if max_time is None else max_time)
        start = self.world.sim_time
        fastest = math.inf
        while self.world.sim_time < limit:
            self.world.step(CHECK_EVERY)
            fastest = float(self.speeds(bodies).max())
            if not np.isfinite(fastest) or fastest > sim.blowup_speed:
                return SettleResult(False, self.world.sim_time - start, fastest)
            if fastest < threshold:
                return SettleResult(True, self.world.sim_time - start, fastest)
        return SettleResult(False, self.world.sim_time - start, fastest)

    def vibrate(self, scene: SceneConfig, sim: SimConfig, rng: np.random.Generator) -> SettleResult:
        """Re-pack the pile as the rig's vibration motor does, then let it settle.

        The box is shaken on a circle in the vertical x-z plane (an eccentric coin
        motor), acceleration a(t) = A w^2 (cos(wt + phi) e, sin(wt + phi)) for a horizontal
        direction e; in the box's frame each item feels -a(t) on top of gravity.  The
        phase phi and the direction e are drawn from ``rng``: each trial's shaking differs,
        like the rig's motor starting at an arbitrary point of its turn.
        """
        omega = 2 * math.pi * scene.vibration_frequency
        peak = scene.vibration_amplitude * 1e-3 * omega**2
        steps = self.world.steps_for(scene.vibration_sim_time) if scene.vibration_sim_time > 0 else 0
        start, phi, heading = self.world.sim_time, rng.uniform(0, 2 * math.pi), rng.uniform(0, 2 * math.pi)
        sim_gravity = self.client.getPhysicsEngineParameters()["gravityAccelerationZ"]

        def shake() -> None:
            phase = omega * (self.world.sim_time - start) + phi
            horizontal = -peak * math.cos(phase)
            self.client.setGravity(
                horizontal * math.cos(heading), horizontal * math.sin(heading), sim_gravity - peak * math.sin(phase)
            )

        try:
            self.world.step(steps, before=shake)
        finally:
            self.client.setGravity(0.0, 0.0, sim_gravity)
        return self.settle(sim)

    def item_contacts(self) -> list[tuple]:
        """Bullet's contact points between two items of the pile (each pair seen from both sides)."""
        items = set(self.bodies)
        return [cp for body in self.bodies for cp in self.client.getContactPoints(bodyA=body) if cp[2] in items]

    def wedged_links(self, depth: float) -> set[tuple[int, int]]:
        """(body, link) of every item part that overlaps another item deeper than ``depth`` (m)."""
        return {part for cp in self.item_contacts() if -cp[8] > depth for part in ((cp[1], cp[3]), (cp[2], cp[4]))}

    def free_jams(self, sim: SimConfig, material) -> int:
        """Release items wedged into each other (see ``JAM_DEPTH``) and let the pile settle again.

        The wedged parts alone lose their friction for ``JAM_RELEASE_TIME``, so that the
        contact pushes them apart as it would have before they jammed, and then get it
        back.  Returns how many wedged parts this call released (0 for a pile without any,
        which is left untouched); ``jams_freed`` counts them over the pile's forming.
        """
        depth, freed = JAM_DEPTH * material.thinnest_feature, 0
        for _ in range(JAM_ROUNDS):
            wedged = self.wedged_links(depth)
            if not wedged:
                break
            friction = {part: self.client.getDynamicsInfo(*part)[1] for part in wedged}
            for body, link in wedged:
                self.client.changeDynamics(body, link, lateralFriction=0.0)
            self.world.step(self.world.steps_for(JAM_RELEASE_TIME))
            for (body, link), value in friction.items():
                self.client.changeDynamics(body, link, lateralFriction=value)
            self.settle(sim)
            freed += len(wedged)
        self.jams_freed += freed
        return freed

    def follow_retiming(self, material) -> None:
        """Have ``material`` command its items' joint motors again whenever the world's step changes (``World.retimed``)."""
        self.world.retimed.append(lambda: material.command_joints(self.client, self.bodies))

    def snapshot(self) -> PileSnapshot:
        """The pile's full state (bases and, for multibody items, their joints), to rebuild it in a fresh world."""
        poses = [self.client.getBasePositionAndOrientation(b) for b in self.bodies]
        velocities = [self.client.getBaseVelocity(b) for b in self.bodies]
        joints = [self.client.getJointStates(b, range(self.client.getNumJoints(b))) or [] for b in self.bodies]
        return PileSnapshot(
            positions=np.array([p for p, _ in poses]),
            orientations=np.array([q for _, q in poses]),
            linear=np.array([v for v, _ in velocities]),
            angular=np.array([w for _, w in velocities]),
            masses=self.masses.copy(),
            joint_counts=np.array([len(j) for j in joints], dtype=int),
            joint_positions=np.array([state[0] for j in joints for state in j], dtype=float),
            joint_velocities=np.array([state[1] for j in joints for state in j], dtype=float),
        )

    @classmethod
    def rebuild(cls, world: World, container: Container, material, snapshot: PileSnapshot) -> Pile:
        """The snapshot's pile in ``world``: same items, poses and velocities.

        A fresh world rebuilt from a snapshot replays identically every time, which
        ``restoreState`` in a used world does not (PHYSICS-NOTES.md: stale contacts);
        this is what makes trials paired, resumable and independent of their order.
        """
        client = world.client
        bodies = material.create_items(client, snapshot.positions, snapshot.orientations)
        starts = np.concatenate([[0], np.cumsum(snapshot.joint_counts)])
        for k, (body, v, w) in enumerate(zip(bodies, snapshot.linear, snapshot.angular)):
            client.resetBaseVelocity(body, v.tolist(), w.tolist())
            for joint, index in enumerate(range(starts[k], starts[k + 1])):
                client.resetJointState(body, joint, snapshot.joint_positions[index], snapshot.joint_velocities[index])
        pile = cls(world, container, bodies, snapshot.masses.copy())
        pile.follow_retiming(material)
        return pile


@dataclass(frozen=True)
class ReformResult:
    """What re-forming a pile took and left (times in s; lengths in m)."""

    settled: bool  # at rest on the area at the end
    escaped: int  # items not on the area at the end
    left_in_box: int  # items still inside the box when it was taken away (they drop onto the area)
    pour_time: float  # simulated: pouring into the box and settling there
    tip_time: float  # simulated: turning the box and holding it until empty
    settle_time: float  # simulated: settling on the area
    pour_wall: float  # wall clock of the same three phases
    tip_wall: float
    settle_wall: float
    footprint: tuple[float, float]  # x, y extent of every item's base and links
    height: float  # highest point above the area's surface
    max_speed: float  # fastest item point seen while tipping (a blow-up check)


@dataclass(frozen=True)
class PileSnapshot:
    """Poses (xyzw quaternions), velocities and masses of every item of a pile."""

    positions: np.ndarray
    orientations: np.ndarray
    linear: np.ndarray
    angular: np.ndarray
    masses: np.ndarray
    joint_counts: np.ndarray  # joints per item (0 for a rigid staple)
    joint_positions: np.ndarray  # all items' joint positions, concatenated in item order
    joint_velocities: np.ndarray

    def save(self, path: Path) -> None:
        """Write atomically, so a concurrent job never reads half a file."""
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_name(f".{path.name}.{os.getpid()}.npz")
        np.savez(partial, **{f.name: getattr(self, f.name) for f in fields(self)})
        os.replace(partial, path)

    @classmethod
    def load(cls, path: Path) -> PileSnapshot:
        with np.load(path) as data:
            return cls(**{f.name: data[f.name] for f in fields(cls)})


def body_bounds(client, body: int) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounds of a whole body: its base, every link and its soft parts (getAABB alone covers one link)."""
    boxes = [client.getAABB(body, link) for link in range(-1, client.getNumJoints(body))]
    boxes += [client.getAABB(part) for part in soft.attached(client, body)]
    return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)


def body_speed(client, body: int) -> float:
    """Fastest linear speed of the base or any link of ``body`` (m/s); soft parts report no speed (their anchors' counts)."""
    fastest = float(np.linalg.norm(client.getBaseVelocity(body)[0]))
    links = client.getNumJoints(body)
    if links:
        states = client.getLinkStates(body, range(links), computeLinkVelocity=1)
        fastest = max(fastest, max(float(np.linalg.norm(state[6])) for state in states))
    return fastest


def random_orientations(rng: np.random.Generator, count: int) -> np.ndarray:
    """Uniformly random unit quaternions (xyzw)."""
    q = rng.normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def wave_grid(container: Container, item_size: float) -> np.ndarray:
    """xy positions of one layer of items over the container, ``POUR_GAP`` apart."""
    pitch = item_size + POUR_GAP
    usable = container.inner[:2] - item_size - 2 * POUR_GAP
    counts = np.maximum(1, np.floor(usable / pitch).astype(int) + 1)
    xs = (np.arange(counts[0]) - (counts[0] - 1) / 2) * pitch + container.centre[0]
    ys = (np.arange(counts[1]) - (counts[1] - 1) / 2) * pitch + container.centre[1]
    return np.array([(x, y) for x in xs for y in ys])


@dataclass(frozen=True)
class LyingSlots:
    """Where a wave of elongated items lies: along one axis of the box, side by side across it."""

    along: int  # 0: the items' long axis follows the box's x, 1: its y
    offsets: np.ndarray  # m, slot centres across, relative to the box centre (one wave's worth)
    yaw_jitter: float  # rad an item may turn off the axis about the vertical
    slack_along: float  # m the items can shift along without leaving the box
    slack_across: float  # m the whole row can shift across
    height: float  # m, the lying item's vertical extent (its footprint width)


def lying_slots(container: Container, footprint: tuple[float, float]) -> LyingSlots | None:
    """Slots for items of ``footprint`` (length, width) lying along the container's long side.

    ``footprint`` is a box centred on the item's origin that holds the item with its own
    z axis horizontal, at any turn about that axis.  As many slots as fit straight items
    across the box, ``POUR_GAP`` from each other and the walls; each slot holds the box
    turned by up to the returned ``yaw_jitter`` about the vertical (``POUR_YAW_JITTER``,
    or less where that would cost a slot).  None when the item does not fit along the long side.
    """
    length, width = footprint
    along = 0 if container.inner[0] >= container.inner[1] else 1
    room_along, room_across = container.inner[along] - 2 * POUR_GAP, container.inner[1 - along] - 2 * POUR_GAP
    if length > room_along or width > room_across:
        return None
    count = int(math.floor((room_across - width) / (width + POUR_GAP))) + 1
    widest = (room_across - (count - 1) * POUR_GAP) / count  # a slot's room across
    jitter = min(POUR_YAW_JITTER, math.asin(min(1.0, (widest - width) / length)), math.asin(min(1.0, (room_along - length) / width)))
    span_along = length * math.cos(jitter) + width * math.sin(jitter)
    span_across = length * math.sin(jitter) + width * math.cos(jitter)
    pitch = span_across + POUR_GAP
    offsets = (np.arange(count) - (count - 1) / 2) * pitch
    return LyingSlots(along, offsets, jitter, max(0.0, room_along - span_along), max(0.0, room_across - (count * pitch - POUR_GAP)), width)


def quaternion_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of (n, 4) xyzw quaternions: the rotation b, then a."""
    ax, ay, az, aw = a.T
    bx, by, bz, bw = b.T
    return np.column_stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def lying_orientations(rng: np.random.Generator, count: int, along: int, jitter: float) -> np.ndarray:
    """xyzw that lay an item's z axis along the box's x (``along`` 0) or y, either way round.

    Random turn about the item's own axis, random flip end for end, and a random yaw
    of up to ``jitter`` off the axis.
    """
    roll = rng.uniform(0, 2 * math.pi, count)
    yaw = along * math.pi / 2 + math.pi * rng.integers(0, 2, count) + rng.uniform(-jitter, jitter, count)
    zeros, half = np.zeros(count), math.sqrt(0.5)
    spin = np.column_stack([zeros, zeros, np.sin(roll / 2), np.cos(roll / 2)])  # about the item's own z
    lay = np.tile([0.0, half, 0.0, half], (count, 1))  # z to x: a quarter turn about y
    turn = np.column_stack([zeros, zeros, np.sin(yaw / 2), np.cos(yaw / 2)])
    return quaternion_product(turn, quaternion_product(lay, spin))


def lying_wave(container: Container, slots: LyingSlots, rng: np.random.Generator, count: int, base: float):
    """Positions and orientations of ``count`` items lying in randomly chosen slots, their bottom at ``base``."""
    chosen = slots.offsets[rng.permutation(len(slots.offsets))[:count]]
    across = chosen + rng.uniform(-slots.slack_across / 2, slots.slack_across / 2)
    along = rng.uniform(-slots.slack_along / 2, slots.slack_along / 2, count)
    xy = np.column_stack([along, across] if slots.along == 0 else [across, along]) + container.centre[:2]
    xyz = np.column_stack([xy, np.full(count, base + slots.height / 2)])
    return xyz, lying_orientations(rng, count, slots.along, slots.yaw_jitter)


def pour(world: World, container: Container, material, sim: SimConfig, rng: np.random.Generator) -> Pile:
    """Pour ``material.item_count()`` items into ``container`` in waves and let them settle.

    Items with a ``footprint`` that fit lying along the box fall lying (:func:`lying_slots`);
    the others fall in random orientations on :func:`wave_grid`.
    """
    total = material.item_count()
    grid = wave_grid(container, material.size)
    footprint = getattr(material, "footprint", None)
    slots = None if footprint is None else lying_slots(container, footprint)
    if slots is not None and len(slots.offsets) < len(grid):
        slots = None  # the grid holds more of them (a short item in a large box)
    pile = Pile(world, container, [], material.item_masses(total))
    pile.follow_retiming(material)
    jitter = 0.25 * POUR_GAP
    while len(pile.bodies) < total:
        if slots is None:
            count = min(len(grid), total - len(pile.bodies))
            chosen = grid[rng.permutation(len(grid))[:count]]
            base = (pile.top_z() if pile.bodies else container.floor_z) + POUR_DROP
            xyz = np.column_stack([chosen + rng.uniform(-jitter, jitter, size=chosen.shape), np.full(count, base + material.size / 2)])
            orientations, height = random_orientations(rng, count), material.size
        else:
            count = min(len(slots.offsets), total - len(pile.bodies))
            base = (pile.top_z() if pile.bodies else container.floor_z) + POUR_DROP
            (xyz, orientations), height = lying_wave(container, slots, rng, count, base), slots.height
        wave = material.create_items(world.client, xyz, orientations)
        pile.bodies.extend(wave)
        world.step(world.steps_for(math.sqrt(2 * (POUR_DROP + height) / 9.81)))
        pile.settle(sim, bodies=wave, speed=LANDED_SPEED, max_time=0.3)
    pile.settle(sim)
    pile.free_jams(sim, material)
    return pile


def item_points(client, body: int) -> np.ndarray:
    """World positions of the base, every link frame and every soft-part node of ``body``, (n, 3)."""
    points = [client.getBasePositionAndOrientation(body)[0]]
    links = client.getNumJoints(body)
    if links:
        points.extend(state[0] for state in client.getLinkStates(body, range(links)))
    return np.concatenate([np.array(points), soft.attached_points(client, body)])


def reform(world: World, scene: Scene, material, sim: SimConfig, rng: np.random.Generator) -> Pile:
    """A fresh pile on the open area, made as the rig makes it (SPEC 3).

    Pours ``material`` into the scene's re-forming box (standing upright above the
    area), lets it settle, turns the box about its hinge at the scene's tip speed to
    its tip angle and holds it there until nothing is left inside (or the hold time
    runs out), parks the box under the floor, and lets the pile settle on the area.
    The returned pile lives in ``scene.container`` (the area); its ``formation`` says
    what it took, how many items escaped the area and how many were left in the box.
    Everything random is drawn from ``rng``.
    """
    box = scene.reform
    if box is None:
        raise ValueError("this scene has no re-forming box (scene.kind must be open_area)")
    client = world.client
    box.place(client)

    wall, start = time.perf_counter(), world.sim_time
    poured = pour(world, box.container, material, sim, rng)
    pour_wall, pour_time = time.perf_counter() - wall, world.sim_time - start

    wall, start = time.perf_counter(), world.sim_time
    pile = Pile(world, scene.container, poured.bodies, poured.masses, jams_freed=poured.jams_freed)
    fastest = 0.0

    def held(body: int) -> bool:
        return bool(np.any(box.inside(client, item_points(client, body))))

    box.turn(client, box.tip_speed)
    turning = world.steps_for(box.tip_angle / box.tip_speed)
    for done in range(0, turning, CHECK_EVERY):
        world.step(min(CHECK_EVERY, turning - done))
        fastest = max(fastest, float(pile.speeds().max()))
    box.drive(client, box.tip_angle)
    hold_until = world.sim_time + box.hold_time
    while world.sim_time < hold_until and any(held(b) for b in pile.bodies):
        world.step(CHECK_EVERY)
        fastest = max(fastest, float(pile.speeds().max()))
    left = sum(held(b) for b in pile.bodies)
    box.stow(client)
    tip_wall, tip_time = time.perf_counter() - wall, world.sim_time - start

    wall = time.perf_counter()
    settled = pile.settle(sim)
    if pile.free_jams(sim, material):
        settled = pile.settle(sim)  # the record of how the pile ended
    settle_wall = time.perf_counter() - wall

    points = np.concatenate([item_points(client, b) for b in pile.bodies])
    extent = np.ptp(points[:, :2], axis=0)
    pile.formation = ReformResult(
        settled=settled.settled,
        escaped=pile.escaped(),
        left_in_box=int(left),
        pour_time=pour_time,
        tip_time=tip_time,
        settle_time=settled.sim_time,
        pour_wall=pour_wall,
        tip_wall=tip_wall,
        settle_wall=settle_wall,
        footprint=(float(extent[0]), float(extent[1])),
        height=pile.top_z() - scene.container.floor_z,
        max_speed=max(fastest, settled.max_speed),
    )
    return pile
