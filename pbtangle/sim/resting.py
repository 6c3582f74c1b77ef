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
staples in one pick). Only rigid (single-body) items can rest; jointed ones stay awake.
"""

from __future__ import annotations

import numpy as np
from pybullet_utils.bullet_client import BulletClient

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
    ):
        """``movers`` (the robot) always count as moving; the rules run after every ``every``-th step.

        With ``rest_after``, an awake item that has stayed within a fifth of ``wake_travel``
        of one place for that many checks, touching nothing that moves and lying below
        ``rest_below`` (m, the pile's top), rests again.
        With ``wake_force``, a resting item pressed harder than that at any contact wakes
        too: an item pushed against resting ones cannot travel, so travel alone would
        leave them a wall (measured: closing plates stalled 2 mm into a 60 g pile).
        """
        self.client = client
        self._pose = client.getBasePositionAndOrientation  # bound once: each BulletClient lookup builds a partial
        self._contacts = client.getContactPoints
        self.movers = list(movers)
        self.wake_travel = wake_travel
        self.every = every
        self.rest_after = rest_after
        self.rest_below = rest_below
        self.wake_force = wake_force
        self.calls = 0
        self.checks = 0
        self.resting: dict[int, tuple[float, list[float]]] = {}  # body -> mass and inertia to give back
        self.rested_at = {body: self._position(body) for body in items}  # where each awake item lay
        self.still_since: dict[int, tuple[np.ndarray, int]] = {}  # awake item -> where it has stayed, since which check
        self.woken = 0
        self.most_awake = 0  # the most items awake at any check

    @property
    def awake(self) -> list[int]:
        return list(self.rested_at)

    def _position(self, body: int) -> np.ndarray:
        return np.array(self._pose(body)[0])

    def rest(self, bodies) -> None:
        """Hold ``bodies`` (rigid items of this pile) still until they are touched."""
        for body in bodies:
            if body in self.resting or self.client.getNumJoints(body) > 0:
                continue
            info = self.client.getDynamicsInfo(body, -1)
            self.resting[body] = (info[0], list(info[2]))
            self.client.resetBaseVelocity(body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
            self.client.changeDynamics(body, -1, mass=0.0)
            self.client.setCollisionFilterGroupMask(body, -1, STATIC_GROUP, EVERY_GROUP ^ STATIC_GROUP)
            self.client.changeDynamics(body, -1, activationState=self.client.ACTIVATION_STATE_SLEEP)
            del self.rested_at[body]
            self.still_since.pop(body, None)

    def wake(self, body: int) -> None:
        mass, inertia = self.resting.pop(body)
        self.client.changeDynamics(body, -1, mass=mass, localInertiaDiagonal=inertia)
        self.client.setCollisionFilterGroupMask(body, -1, DEFAULT_GROUP, EVERY_GROUP)
        self.client.changeDynamics(body, -1, activationState=self.client.ACTIVATION_STATE_WAKE_UP)
        self.rested_at[body] = self._position(body)
        self.woken += 1

    def __call__(self) -> None:
        """After a step: wake every resting item that a moving body touches; rest the still ones again."""
        self.calls += 1
        if self.calls % self.every or not (self.resting or self.rest_after is not None):
            return
        self.checks += 1
        bodies = list(self.rested_at)
        now = np.array([self._pose(b)[0] for b in bodies]).reshape(-1, 3)
        lay = np.array([self.rested_at[b] for b in bodies]).reshape(-1, 3)
        moving = [b for b, far in zip(bodies, np.linalg.norm(now - lay, axis=1) > self.wake_travel) if far]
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
        during the hold before the reading).
        """
        anchors = np.array([self.still_since.setdefault(b, (p, self.checks))[0] for b, p in zip(bodies, now)]).reshape(-1, 3)
        shifted = np.linalg.norm(now - anchors, axis=1) > 0.2 * self.wake_travel
        for body, position, moved in zip(bodies, now, shifted):
            if moved:
                self.still_since[body] = (position, self.checks)
            elif self.checks - self.still_since[body][1] >= self.rest_after:
                if body in touched or position[2] > self.rest_below:
                    self.rested_at[body] = position
                else:
                    self.rest([body])
