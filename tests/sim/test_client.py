"""Each job's physics client carries the job's settings and is always closed."""

from __future__ import annotations

import dataclasses

import pytest

from pbtangle.config import SimConfig
from pbtangle.sim.client import GRAVITY, physics_client


def test_a_client_steps_with_the_jobs_settings():
    """Bullet reads back the step, iterations and gravity (not ERP); a free ball shows the step."""
    settings = dataclasses.replace(SimConfig(), time_step=1 / 500, solver_iterations=37)
    with physics_client(settings) as client:
        applied = client.getPhysicsEngineParameters()
        ball = client.createMultiBody(0.01, client.createCollisionShape(client.GEOM_SPHERE,
                                                                        radius=0.01))
        client.stepSimulation()
        fall_speed = client.getBaseVelocity(ball)[0][2]
    assert applied["fixedTimeStep"] == pytest.approx(1 / 500)
    assert applied["numSolverIterations"] == 37
    assert applied["gravityAccelerationZ"] == pytest.approx(GRAVITY)
    assert fall_speed == pytest.approx(GRAVITY / 500)


def test_two_clients_do_not_share_a_world_and_each_is_closed_even_on_error():
    settings = SimConfig()
    with pytest.raises(RuntimeError, match="inside"):
        with physics_client(settings) as first, physics_client(settings) as second:
            first.createMultiBody(0.01, first.createCollisionShape(first.GEOM_SPHERE, radius=0.01))
            assert (first.getNumBodies(), second.getNumBodies()) == (1, 0)
            clients = (first, second)
            raise RuntimeError("inside")
    for client in clients:
        assert not client.isConnected()
