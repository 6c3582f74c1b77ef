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
        self._erp_ramp: tuple[float, float, float, float] | None = None  # start time, duration, from, to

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
            if self._erp_ramp is not None:
                self._ramp_erp()
            if after is not None:
                after()

    @contextlib.contextmanager
    def refined(self, settings: Refinement) -> Iterator[None]:
        """Finer steps, more solver iterations, stiffer contact ERP and split impulse for a while (the grip).

        With ``settings.erp_ramp``, the ERP starts where it undoes an overlap as fast per
        second as at the coarse step, and rises geometrically to ``settings.contact_erp``.
        A jointed item's overlap is undone at about ERP x depth / step (split impulse never
        acts on multibodies), so switching at once kicks every resting overlap: a still
        30 g herb pile (0.21 mm deepest) reached 3.6 m/s in 20 ms at 1/8 ms and ERP 0.8, and
        0.16 m/s at most with the ramp over 25 ms, then 0.05 at ERP 0.8 (measured).
        """
        coarse = self.time_step
        self.time_step = coarse / settings.substeps
        erp = settings.contact_erp
        if settings.erp_ramp > 0.0:
            start = min(erp, self.settings.contact_erp / settings.substeps)
            self._erp_ramp = (self.sim_time, settings.erp_ramp, start, erp)
            erp = start
        self.client.setPhysicsEngineParameter(
            fixedTimeStep=self.time_step,
            numSolverIterations=settings.solver_iterations,
            contactERP=erp,
            splitImpulsePenetrationThreshold=SPLIT_EVERY_OVERLAP if settings.split_impulse else BULLET_SPLIT_THRESHOLD,
        )
        self._notify_retimed()
        try:
            yield
        finally:
            self._erp_ramp = None
            self.time_step = coarse
            self.client.setPhysicsEngineParameter(
                fixedTimeStep=coarse,
                numSolverIterations=self.settings.solver_iterations,
                contactERP=self.settings.contact_erp,
                splitImpulsePenetrationThreshold=BULLET_SPLIT_THRESHOLD,
            )
            self._notify_retimed()

    def _ramp_erp(self) -> None:
        begun, duration, low, high = self._erp_ramp
        progress = (self.sim_time - begun) / duration
        if progress >= 1.0:
            self._erp_ramp = None
        self.client.setPhysicsEngineParameter(contactERP=high if progress >= 1.0 else low * (high / low) ** progress)

    def _notify_retimed(self) -> None:
        for command_again in self.retimed:
            command_again()

    def steps_for(self, duration: float) -> int:
        """Whole steps covering ``duration`` seconds (at least one)."""
        return max(1, int(round(duration / self.time_step)))
