"""Staple geometry: legs are the protrusions, mass is steel's, bodies match the solid."""

from __future__ import annotations

import numpy as np
import pytest

from pbtangle.materials.staples import StapleMaterial
from pbtangle.config import SimConfig
from pbtangle.sim.client import physics_client


@pytest.mark.parametrize("length", [6.0, 8.0, 10.0, 12.0])
def test_overall_leg_length_is_the_protrusion_length(length):
    staple = StapleMaterial(protrusion_length=length)
    lows = [b.centre[2] - b.half_extents[2] for b in staple.boxes]
    highs = [b.centre[2] + b.half_extents[2] for b in staple.boxes]
    assert max(highs) - min(lows) == pytest.approx(length * 1e-3)
    xs = [b.centre[0] + s * b.half_extents[0] for b in staple.boxes for s in (-1, 1)]
    assert max(xs) - min(xs) == pytest.approx(staple.crown * 1e-3)


def test_mass_is_steel_volume_of_the_wire():
    staple = StapleMaterial(protrusion_length=10.0)
    wire_length_mm = 12.0 + 2 * (10.0 - 0.55)
    expected = wire_length_mm * 0.75 * 0.55 * 1e-9 * 7850
    assert staple.item_mass == pytest.approx(expected, rel=1e-9)
    assert 0.073e-3 <= staple.item_mass <= 0.103e-3  # HARDWARE.md: 10 mm staples weigh 73-103 mg


def test_pile_mass_sets_the_item_count():
    staple = StapleMaterial(protrusion_length=6.0, pile_mass=60.0)
    assert staple.item_count() == round(0.060 / staple.item_mass)
    assert StapleMaterial(protrusion_length=12.0).item_count() < StapleMaterial(protrusion_length=6.0).item_count()


def test_created_bodies_carry_the_mass_inertia_and_pose():
    staple = StapleMaterial()
    positions = np.array([[0.0, 0.0, 0.1], [0.05, 0.0, 0.1]])
    orientations = np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.7071068, 0.7071068]])
    with physics_client(SimConfig()) as client:
        bodies = staple.create_items(client, positions, orientations)
        assert len(bodies) == 2
        for body, position, orientation in zip(bodies, positions, orientations):
            info = client.getDynamicsInfo(body, -1)
            assert info[0] == pytest.approx(staple.item_mass)
            assert np.allclose(info[2], np.diag(staple.solid.moment_inertia), rtol=1e-6)
            pos, orn = client.getBasePositionAndOrientation(body)
            assert np.allclose(pos, position) and abs(abs(np.dot(orn, orientation)) - 1) < 1e-6
