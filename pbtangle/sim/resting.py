"""Items at rest, held still as static bodies until something moving touches them.

A pick disturbs the few dozen staples around the plates; the other hundreds lie still
in a settled pile, yet a full step solves all of their contacts (PHYSICS-NOTES.md: the
step cost grows faster than the item count).  This is Bullet's sleeping, done per item
instead of per contact island -- in a pile every item touches another, so the whole pile
is one island that never sleeps while the plates are in it.

A resting item gets zero mass (a static body: it neither moves nor costs solver work
against other resting items), is put to sleep, and joins Bullet's collision group of
static bodies, which never pair with each other: Bullet would otherwise keep the contact
pairs between resting items and visit them every step (measured: 2.4 ms a step for 600
static, sleeping staples in a heap against 0.02 ms once they do not pair). After every
step, the robot and every awake item that has moved more than ``wake_travel`` from where
it lay wake the resting items they touch: those get their mass back and take part in the
physics from that step on. A disturbance therefore spreads through the pile exactly as
far as it displaces things, and the set of awake items grows with it; items that have
come to rest again, touching nothing that moves, rest again (optional, ``rest_after``),
so the set also shrinks once the plates have passed. Travel, not speed, is the trigger:
under the grip's stiff contact settings every item of a settled pile jitters at tens of
mm/s while going nowhere, and a speed rule wakes the whole pile (measured: 457 of 600
staples in one pick).

A jointed item (a herb strand) rests the same way, every link at once: each link gets
zero mass and joins the static group, and its joint motors let go. Bullet's own
sleeping does not hold a multibody (``activationState``: 5 strands put to sleep fell
through the floor once they stopped pairing with it), but a multibody whose links all
weigh nothing does not move, and without motors costs nothing (measured, 5 strands of
27 links on a floor: 5.2 ms a step awake, 2.2 resting with their motors on, 0.13 with
them off; 0.05 for the world without them). Its travel is its farthest-moved link's,
since a strand dragged by one end hardly moves its middle. A resting strand also wakes
when any item it lay against travels, touching it or not: a strand pressed down or
pulled away from under another would otherwise leave it floating where it lay. A woken
strand does not rest again: resting again, a bare stem under a plate tip pressed by the
mount's 3 N rested and woke over and over and the pick blew up (7.2 m/s, 2.6 mm into a
plate; the pinched-stem replay of tests/materials/test_herbs.py), and the carry test of
tests/test_trial.py lost its hooked strand; on the same piles (formed at 50 solver
iterations) both were as without resting when only the first rest applied. An item with soft
parts (cloth leaves) stays awake: its cloth would fall off a static stem.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pybullet_utils.bullet_client import BulletClient

from pbtangle.sim import soft

# Bullet's broadphase filters (btBroadphaseProxy): a body that moves is in the default
# group and meets everything; a static one is in the static group and meets all but statics.
DEFAULT_GROUP, STATIC_GROUP, EVERY_GROUP = 1, 2, -1


class RestingItems:
    """The resting subset of a pile's items, and the rule that wakes them."""

    def __init__(
        self,
        client: BulletClient,
        items: list[int],
        movers: list[int],
        wake_travel: float,
        every: int = 1,
        rest_after: int | None = None,
        rest_below: float = np.inf,
        wake_force: float | None = None,
        hold_shape: Callable[[list[int]], None] | None = None,
    ):
        """``movers`` (the robot) always count as moving; the rules run after every ``every``-th step.

        With ``rest_after``, an awake item that has stayed within a fifth of ``wake_travel``
        of one place for that many checks, touching nothing that moves and lying below
        ``rest_below`` (m, the pile's top), rests again.
        With ``wake_force``, a resting item pressed harder than that at any contact wakes
        too: an item pushed against resting ones cannot travel, so travel alone would
        leave them a wall (measured: closing plates stalled 2 mm into a 60 g pile).
        ``hold_shape`` commands woken jointed items' motors again (the material's
        ``command_joints``); without it, jointed items never rest.
        """
        self.client = client
        self._links = {body: client.getNumJoints(body) for body in items}  # joints per item: none for a rigid one
        self._width = 1 + max(self._links.values(), default=0)  # points per item in _where
        self._pose = client.getBasePositionAndOrientation  # bound once: each BulletClient lookup builds a partial
        self._contacts = client.getContactPoints
        self.movers = list(movers)
        self.wake_travel = wake_travel
        self.every = every
        self.rest_after = rest_after
        self.rest_below = rest_below
        self.wake_force = wake_force
        self.hold_shape = hold_shape
        self.calls = 0
        self.checks = 0
        self.resting: dict[int, list[tuple[float, list[float]]]] = {}  # body -> each link's mass and inertia to give back
        self.rested_at = dict(zip(items, self._where(list(items))))  # where each awake item lay (base, then links)
        self.still_since: dict[int, tuple[np.ndarray, int]] = {}  # awake item -> where it has stayed, since which check
        self.leaning: dict[int, set[int]] = {}  # item -> the resting strands that lay against it when they began to rest
        self.woken = 0
        self.most_awake = 0  # the most items awake at any check

    @property
    def awake(self) -> list[int]:
        return list(self.rested_at)

    def _where(self, bodies: list[int]) -> np.ndarray:
        """Where each item is: rows of its base and every link (x, y, z), padded with its base to the widest item's."""
        bases = [self._pose(body)[0] for body in bodies]
        if self._width == 1:
            return np.array(bases).reshape(-1, 1, 3)
        rows = []
        for body, base in zip(bodies, bases):
            links = [state[0] for state in self.client.getLinkStates(body, range(self._links[body]))] if self._links[body] else []
            rows.append([base, *links] + [base] * (self._width - 1 - len(links)))
        return np.array(rows).reshape(-1, self._width, 3)

    def _stack(self, rows: list[np.ndarray]) -> np.ndarray:
        """Items' rows from _where, kept one by one, as one array again (concatenate: np.array of 600 is slower)."""
        return np.concatenate(rows).reshape(-1, self._width, 3) if rows else np.zeros((0, self._width, 3))

    @staticmethod
    def _farthest(now: np.ndarray, then: np.ndarray) -> np.ndarray:
        """Per item, the largest distance any of its points has moved."""
        return np.linalg.norm(now - then, axis=2).max(axis=1)

    def _can_rest(self, body: int) -> bool:
        if not self._links[body]:
            return True
        return self.hold_shape is not None and not soft.attached(self.client, body)

    def rest(self, bodies) -> None:
        """Hold ``bodies`` (items of this pile) still until they are touched."""
        client = self.client
        bodies = [body for body in bodies if body not in self.resting and self._can_rest(body)]
        if any(self._links[body] for body in bodies):
            client.performCollisionDetection()  # what each strand lies against: the pick may not have stepped yet
        for body in bodies:
            links = range(-1, self._links[body])
            if self._links[body]:
                for other in {contact[2] for contact in self._contacts(bodyA=body)} - {body}:
                    self.leaning.setdefault(other, set()).add(body)
            self.resting[body] = [(info[0], list(info[2])) for info in (client.getDynamicsInfo(body, link) for link in links)]
            client.resetBaseVelocity(body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
            self._release_joints(body)
            for link in links:
                client.changeDynamics(body, link, mass=0.0)
                client.setCollisionFilterGroupMask(body, link, STATIC_GROUP, EVERY_GROUP ^ STATIC_GROUP)
            client.changeDynamics(body, -1, activationState=client.ACTIVATION_STATE_SLEEP)
            del self.rested_at[body]
            self.still_since.pop(body, None)

    def _release_joints(self, body: int) -> None:
        """Stop a resting item's joints and let its motors go: a motor costs solver work even on a weightless link."""
        joints = list(range(self._links[body]))
        if joints:
            for joint, state in zip(joints, self.client.getJointStates(body, joints)):
                self.client.resetJointState(body, joint, state[0], 0.0)
            self.client.setJointMotorControlArray(body, joints, self.client.VELOCITY_CONTROL, forces=[0.0] * len(joints))

    def release_resting_joints(self) -> None:
        """After a change of the world's step (``World.retimed``), when the material has commanded every motor again."""
        for body in self.resting:
            self._release_joints(body)

    def wake(self, body: int) -> None:
        client = self.client
        for link, (mass, inertia) in zip(range(-1, self._links[body]), self.resting.pop(body)):
            client.changeDynamics(body, link, mass=mass, localInertiaDiagonal=inertia)
            client.setCollisionFilterGroupMask(body, link, DEFAULT_GROUP, EVERY_GROUP)
        if self._links[body]:
            self.hold_shape([body])
        client.changeDynamics(body, -1, activationState=client.ACTIVATION_STATE_WAKE_UP)
        self.rested_at[body] = self._where([body])[0]
        self.woken += 1

    def __call__(self) -> None:
        """After a step: wake every resting item that a moving body touches; rest the still ones again."""
        self.calls += 1
        if self.calls % self.every:
            return
        if not (self.resting or self.rest_after is not None):
            self.most_awake = max(self.most_awake, len(self.rested_at))  # nothing rests or can: every item is stepped
            return
        self.checks += 1
        bodies = list(self.rested_at)
        now = self._where(bodies)
        travelled = self._farthest(now, self._stack([self.rested_at[b] for b in bodies]))
        moving = [b for b, far in zip(bodies, travelled > self.wake_travel) if far]
        for body in moving:
            for strand in self.leaning.pop(body, ()):
                if strand in self.resting:
                    self.wake(strand)
        touched = set()
        for body in moving + self.movers:
            for contact in self._contacts(bodyA=body):
                touched.add(contact[2])
                if contact[2] in self.resting:
                    self.wake(contact[2])
        if self.wake_force is not None:
            for contact in self._contacts():
                if contact[9] > self.wake_force:
                    for body in (contact[1], contact[2]):
                        if body in self.resting:
                            self.wake(body)
        self.most_awake = max(self.most_awake, len(self.rested_at))
        if self.rest_after is not None:
            self._rest_still(bodies, now, touched)

    def _rest_still(self, bodies: list[int], now: np.ndarray, touched: set[int]) -> None:
        """Rest the items that have stayed still long enough, that nothing moving touches, and that lie in the pile.

        A still item has stopped travelling, so it lies where it is now: it no longer
        counts as moving, however far it came.  Otherwise displaced items at rest against
        each other keep each other awake for good (measured: 355-370 of 600 staples stayed
        awake through a whole lift, which then cost 5 times the descent).  Only an item
        below ``rest_below`` (the pile's top) rests again: one that hangs still from what
        the plates hold must stay free to drop (until this version it froze in mid-air
        during the hold before the reading).  Only rigid items rest again (module docstring).
        """
        anchors = self._stack([self.still_since.setdefault(b, (p, self.checks))[0] for b, p in zip(bodies, now)])
        shifted = self._farthest(now, anchors) > 0.2 * self.wake_travel
        for body, points, moved in zip(bodies, now, shifted):
            if moved:
                self.still_since[body] = (points, self.checks)
            elif self.checks - self.still_since[body][1] >= self.rest_after:
                if body in touched or points[:, 2].max() > self.rest_below or self._links[body]:
                    self.rested_at[body] = points
                else:
                    self.rest([body])
