"""One physics world per job.

Every job opens its own ``BulletClient`` (never the global ``pybullet`` module),
because Hydra's joblib launcher reuses worker processes and any module-level
engine state would leak from one job into the next.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
import pybullet
from pybullet_utils.bullet_client import BulletClient

from pbtangle.config import SimConfig

GRAVITY = -9.81  # m/s^2


def configure(client: BulletClient, settings: SimConfig) -> None:
    """Apply ``settings`` to an open client (also after ``resetSimulation``)."""
    client.setGravity(0.0, 0.0, GRAVITY)
    client.setPhysicsEngineParameter(
        fixedTimeStep=settings.time_step,
        numSolverIterations=settings.solver_iterations,
        numSubSteps=0,
        contactERP=settings.contact_erp,
        contactBreakingThreshold=settings.contact_breaking_threshold,
        deterministicOverlappingPairs=1,
    )


@contextlib.contextmanager
def physics_client(settings: SimConfig, deformable: bool = False) -> Iterator[BulletClient]:
    """A headless (DIRECT) client, configured, and always disconnected on exit.

    ``deformable``: a deformable world, which soft bodies (cloth leaves, :mod:`pbtangle.sim.soft`)
    need; only then, as it steps rigid bodies through another solver pipeline.  A material
    says whether it needs one (its ``deformable`` attribute).
    """
    client = BulletClient(connection_mode=pybullet.DIRECT)
    try:
        if deformable:
            client.resetSimulation(pybullet.RESET_USE_DEFORMABLE_WORLD)
        configure(client, settings)
        yield client
    finally:
        client.disconnect()
