"""Pile measures: a spine through another staple's U entangles the pair; packing is solid over bulk volume."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf
from scipy.spatial.transform import Rotation

from pbtangle.config import MM, SimConfig, resolve
from pbtangle.materials.entanglement import entangled_pairs, main, pile_structure, spine_local, spines
from pbtangle.experiment import pile_key
from pbtangle.materials.pile import PileSnapshot
from pbtangle.materials.staples import StapleMaterial
from pbtangle.sim.client import physics_client

STAPLE = StapleMaterial(protrusion_length=10.0)


def snapshot_of(frames: list[tuple[list[float], Rotation]]) -> PileSnapshot:
    """Staples whose own frames (crown centre) sit at the given places, as PyBullet would report them (centres of mass)."""
    positions = np.array([np.array(origin) + rotation.apply(STAPLE.solid.center_mass) for origin, rotation in frames])
    orientations = np.array([rotation.as_quat() for _, rotation in frames])
    zeros = np.zeros((len(frames), 3))
    return PileSnapshot(positions, orientations, zeros, zeros, np.full(len(frames), STAPLE.item_mass), np.zeros(len(frames), int), np.zeros(0), np.zeros(0))


UPRIGHT = Rotation.identity()
ACROSS = Rotation.from_euler("z", 90, degrees=True)  # its crown runs along y, through an upright staple's U plane


def test_a_crown_through_another_staples_u_entangles_the_pair():
    depth = -4 * MM  # inside the U: between the crown (z = 0) and the leg tips (z = -9.7 mm)
    hooked = snapshot_of([([0.0, 0.0, 0.0], UPRIGHT), ([1 * MM, 0.0, depth], ACROSS)])
    assert entangled_pairs(STAPLE, hooked).tolist() == [[0, 1]]
    structure = pile_structure(STAPLE, hooked)
    assert structure.entanglements_per_staple == 1.0 and structure.entangled_fraction == 1.0


@pytest.mark.parametrize(
    "place",
    [
        [7 * MM, 0.0, -4 * MM],  # beside the U, past the leg
        [0.0, 0.0, -11 * MM],  # below the leg tips
        [0.0, 0.0, 11 * MM],  # above: its U's lower edge clears the crown (at 2 mm its U would straddle it)
        [0.0, 8 * MM, -4 * MM],  # its crown stops short of the U's plane
    ],
)
def test_a_staple_that_misses_the_u_is_not_entangled(place):
    apart = snapshot_of([([0.0, 0.0, 0.0], UPRIGHT), (place, ACROSS)])
    assert entangled_pairs(STAPLE, apart).shape == (0, 2)
    assert pile_structure(STAPLE, apart).entanglements_per_staple == 0.0


FLAT = Rotation.from_euler("x", 90, degrees=True)  # lying, its U in the horizontal plane, legs along +y


def flat_layers(layers: int) -> PileSnapshot:
    """A 5 x 5 tiling of flat staples, ``layers`` of them stacked wire on wire."""
    return snapshot_of(
        [
            ([i * 12.5 * MM, j * 10.5 * MM, k * STAPLE.wire_width * MM], FLAT)
            for i in range(5)
            for j in range(5)
            for k in range(layers)
        ]
    )


def test_flat_stacked_staples_do_not_entangle_and_pack_the_same_however_high_the_stack():
    one, three = pile_structure(STAPLE, flat_layers(1)), pile_structure(STAPLE, flat_layers(3))
    assert one.entanglements_per_staple == three.entanglements_per_staple == 0.0
    assert one.height_mm == pytest.approx(STAPLE.wire_width) and three.height_mm == pytest.approx(3 * STAPLE.wire_width)
    assert three.packing_fraction == pytest.approx(one.packing_fraction)
    assert one.lying_fraction == 1.0 and pile_structure(STAPLE, snapshot_of([([0.0, 0.0, 0.0], UPRIGHT)])).lying_fraction == 0.0
    assert one.standing_fraction == 0.0
    # the solid over the cells the wire crosses times the height: below 1, and at least the wire's share of its cells
    assert 0.05 < one.packing_fraction < 1.0


@pytest.mark.parametrize(
    ("rotation", "standing"),
    [
        (UPRIGHT, 1.0),
        (Rotation.from_euler("y", 20, degrees=True), 1.0),  # leaning 20 degrees, still on its legs
        (Rotation.from_euler("y", 40, degrees=True), 0.0),  # leaning on its side
        (Rotation.from_euler("x", 180, degrees=True), 0.0),  # on its crown, legs up
        (FLAT, 0.0),
    ],
)
def test_a_staple_stands_when_its_legs_point_down(rotation, standing):
    assert pile_structure(STAPLE, snapshot_of([([0.0, 0.0, 0.0], rotation)])).standing_fraction == standing


def test_the_spine_runs_inside_the_staples_collision_shape_in_pybullet():
    """Snapshot poses are PyBullet's centres of mass: the spine runs inside the body's wire.

    Points a quarter, half and three quarters along each segment: at a face or corner
    Bullet's closest-point query reports a few tenths of a millimetre either way.
    """
    rotation = Rotation.from_euler("xyz", [30, -50, 70], degrees=True)
    with physics_client(SimConfig()) as client:
        body = STAPLE.create_items(client, np.array([[0.01, 0.02, 0.05]]), np.array([rotation.as_quat()]))[0]
        position, orientation = client.getBasePositionAndOrientation(body)
        zeros = np.zeros((1, 3))
        snapshot = PileSnapshot(np.array([position]), np.array([orientation]), zeros, zeros, np.ones(1), np.zeros(1, int), np.zeros(0), np.zeros(0))
        probe_shape = client.createCollisionShape(client.GEOM_SPHERE, radius=1e-5)
        world = spines(STAPLE, snapshot)[0]
        points = np.concatenate([world[:-1] + f * (world[1:] - world[:-1]) for f in (0.25, 0.5, 0.75)])
        for point in points:
            probe = client.createMultiBody(0.0, probe_shape, basePosition=point.tolist())
            contacts = client.getClosestPoints(body, probe, distance=1e-3)
            assert contacts and min(c[8] for c in contacts) < 0.0, point  # the probe lies inside the wire
            client.removeBody(probe)
    assert spine_local(STAPLE)[0, 2] == pytest.approx(-(10.0 - 0.55 / 2) * MM)


def test_the_command_measures_every_staple_job_from_its_pile_cache(tmp_path, capsys, compose_config):
    piles = tmp_path / "piles"
    job = tmp_path / "sweep" / "0" / "l10"
    job.mkdir(parents=True)
    cfg = compose_config([f"pile_cache={piles}", "material.protrusion_length=10"])
    for folder in (job, tmp_path / "sweep" / "1" / "l10"):  # a second job on the same piles (another strategy) adds none
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "run.json").write_text(json.dumps({"config": OmegaConf.to_container(cfg, resolve=True)}))
    stem = f"staples-{pile_key(resolve(cfg))}"
    hooked = snapshot_of([([0.0, 0.0, 0.0], UPRIGHT), ([1 * MM, 0.0, -4 * MM], ACROSS)])
    hooked.save(piles / f"{stem}.npz")
    hooked.save(piles / f"{stem}-trial-0-1-0.npz")
    out = tmp_path / "piles.csv"
    assert main([str(tmp_path / "sweep"), "--out", str(out)]) == 0
    table = capsys.readouterr().out
    assert "entanglements_per_staple" in table and "|                     10 |       2 |" in table and "2 piles measured" in table
    rows = pd.read_csv(out)
    assert rows["pile"].tolist() == ["poured", "trial seed [0, 1, 0]"] and (rows["entanglements_per_staple"] == 1.0).all()
    assert main([str(tmp_path / "nothing")]) == 2  # no job there: one clear line, not a traceback
