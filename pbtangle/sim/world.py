"""The stepping clock of one physics world.

Every simulated second passes through :meth:`World.step`, so the simulated time of a
trial and the wall time spent inside physics are counted in one place (the benchmark
compares the two to measure overhead).
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator

from pybullet_utils.bullet_client import BulletClient

from pbtangle.config import Refinement, SimConfig

StepHook = Callable[[], None]
# Split impulse undoes an overlap between rigid (maximal-coordinate) bodies by moving them
# apart without giving them speed; Bullet uses it only for overlaps deeper than its
# threshold (default 4 cm: in effect never, measured), otherwise the overlap is undone by
# a velocity that stays in the body -- a wire jammed between wires then flies out.  It never
# applies to contacts with multibodies (the plates, the containers; measured).
BULLET_SPLIT_THRESHOLD = -0.04  # m, Bullet's default
SPLIT_EVERY_OVERLAP = 0.0


class World:
    """A configured client plus the count of simulated and physics wall time."""

    def __init__(self, client: BulletClient, settings: SimConfig):
        self.client = client
        self.settings = settings
        self.time_step = settings.time_step
        self.sim_time = 0.0
        self.physics_wall = 0.0
        # Called after every change of the time step.  PyBullet turns a motor's force
        # limit into an impulse limit with the step in force when the motor is commanded,
        # so a motor commanded at 1 ms and stepped at 1/8 ms pushes 8 times its limit
        # (measured: a 3 N sprung mount pressed 25 N); its owner must command it again.
        self.retimed: list[Callable[[], None]] = []

    def step(self, steps: int = 1, before: StepHook | None = None, after: StepHook | None = None) -> None:
        """Advance ``steps`` fixed steps, calling ``before``/``after`` around each one."""
        step_simulation = self.client.stepSimulation  # bound once: each BulletClient lookup builds a partial
        for _ in range(steps):
            if before is not None:
                before()
            start = time.perf_counter()
            step_simulation()
            self.physics_wall += time.perf_counter() - start
            self.sim_time += self.time_step
            if after is not None:
                after()

    @contextlib.contextmanager
    def refined(self, settings: Refinement) -> Iterator[None]:
        """Finer steps, more solver iterations, stiffer contact ERP and split impulse for a while (the grip)."""
        coarse = self.time_step
        self.time_step = coarse / settings.substeps
        self.client.setPhysicsEngineParameter(
            fixedTimeStep=self.time_step,
            numSolverIterations=settings.solver_iterations,
            contactERP=settings.contact_erp,
            splitImpulsePenetrationThreshold=SPLIT_EVERY_OVERLAP if settings.split_impulse else BULLET_SPLIT_THRESHOLD,
        )
        self._notify_retimed()
        try:
            yield
        finally:
            self.time_step = coarse
            self.client.setPhysicsEngineParameter(
                fixedTimeStep=coarse,
                numSolverIterations=self.settings.solver_iterations,
                contactERP=self.settings.contact_erp,
                splitImpulsePenetrationThreshold=BULLET_SPLIT_THRESHOLD,
            )
            self._notify_retimed()

    def _notify_retimed(self) -> None:
        for command_again in self.retimed:
            command_again()

    def steps_for(self, duration: float) -> int:
        """Whole steps covering ``duration`` seconds (at least one)."""
        return max(1, int(round(duration / self.time_step)))
