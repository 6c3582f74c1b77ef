"""The stepping clock of one physics world.

Every simulated second passes through :meth:`World.step`, so the simulated time of a
trial and the wall time spent inside physics are counted in one place (the benchmark
compares the two to measure overhead).
"""

from __future__ import annotations

import time
from collections.abc import Callable

from pybullet_utils.bullet_client import BulletClient

StepHook = Callable[[], None]


class World:
    """A configured client plus the count of simulated and physics wall time."""

    def __init__(self, client: BulletClient, time_step: float):
        self.client = client
        self.time_step = time_step
        self.sim_time = 0.0
        self.physics_wall = 0.0

    def step(self, steps: int = 1, before: StepHook | None = None, after: StepHook | None = None) -> None:
        """Advance ``steps`` fixed steps, calling ``before``/``after`` around each one."""
        for _ in range(steps):
            if before is not None:
                before()
            start = time.perf_counter()
            self.client.stepSimulation()
            self.physics_wall += time.perf_counter() - start
            self.sim_time += self.time_step
            if after is not None:
                after()

    def steps_for(self, duration: float) -> int:
        """Whole steps covering ``duration`` seconds (at least one)."""
        return max(1, int(round(duration / self.time_step)))
