"""What lies under the plate tips: the staples whose wires the tips would come down on, and which of them stand."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf
from scipy.spatial.transform import Rotation

from pbtangle.config import MM, build, resolve
from pbtangle.experiment import trial_pile_path
from pbtangle.materials.pile import PileSnapshot
from pbtangle.materials.plate_support import main, plate_centres, supports
from pbtangle.materials.staples import StapleMaterial
from pbtangle.sim.robot import PlateGeometry
from pbtangle.sim.scene import container_for

STAPLE = StapleMaterial(protrusion_length=10.0)
PLATES = PlateGeometry.from_urdf()
FLOOR = 0.1  # m
ON_ITS_LEGS = Rotation.identity()  # legs straight down, the U in the x-z plane
LYING = Rotation.from_euler("x", 90, degrees=True)


def staples_at(crowns: list[list[float]], rotations: list[Rotation], material: StapleMaterial = STAPLE) -> PileSnapshot:
    """Staples whose crown centres sit at ``crowns``, as a pile snapshot holds them (poses of their centres of mass)."""
    positions = np.array([np.array(c) + r.apply(material.solid.center_mass) for c, r in zip(crowns, rotations)])
    count, none = len(crowns), np.zeros(0)
    return PileSnapshot(positions, np.array([r.as_quat() for r in rotations]), np.zeros((count, 3)), np.zeros((count, 3)),
                        np.full(count, material.item_mass), np.zeros(count, int), none, none)


STANDING_CROWN = FLOOR + STAPLE.protrusion_length * MM  # its leg tips' wire rests on the floor


def test_the_plates_stand_half_the_aperture_and_half_a_plate_out_along_the_opening():
    centres = plate_centres(0.65, 0.0, np.radians(90.0), 0.040, PLATES)
    assert centres == pytest.approx(np.array([[0.65, -0.0215], [0.65, 0.0215]]), abs=1e-12)


def test_a_staple_standing_under_the_tip_is_a_column_as_high_as_its_legs():
    centre = np.array([0.0, 0.0])
    snapshot = staples_at([[0.0, 0.0, STANDING_CROWN], [0.0, 0.0, FLOOR + 0.5 * STAPLE.wire_width * MM]], [ON_ITS_LEGS, LYING])
    found = supports(STAPLE, snapshot, centre, 0.0, PLATES, FLOOR)
    assert (found["staples_under"], found["standing_under"]) == (2, 1)
    assert float(found["standing_tops_mm"]) == pytest.approx(STAPLE.protrusion_length + 0.5 * STAPLE.wire_width, abs=0.01)
    assert found["top_mm"] == pytest.approx(float(found["standing_tops_mm"]), abs=0.01)


def test_every_standing_staple_s_top_is_listed_lowest_first():
    leaning = Rotation.from_euler("y", 20, degrees=True)  # within the standing tilt: its crown's -x end rises 2 mm
    snapshot = staples_at([[5 * MM, 0.0, STANDING_CROWN], [0.0, 0.0, STANDING_CROWN]], [leaning, ON_ITS_LEGS])  # that end under the tip
    tops = [float(top) for top in supports(STAPLE, snapshot, np.zeros(2), 0.0, PLATES, FLOOR)["standing_tops_mm"].split()]
    assert len(tops) == 2 and tops[0] == pytest.approx(STAPLE.protrusion_length + 0.5 * STAPLE.wire_width, abs=0.01) and tops[1] > tops[0] + 1


@pytest.mark.parametrize("crown", [[0.0, 20 * MM], [10 * MM, 0.0]])  # beyond the plate's width; beyond its thickness
def test_a_staple_beside_the_tip_is_not_under_it(crown):
    found = supports(STAPLE, staples_at([[*crown, STANDING_CROWN]], [ON_ITS_LEGS]), np.zeros(2), 0.0, PLATES, FLOOR)
    assert found["staples_under"] == 0 and np.isnan(found["top_mm"]) and found["standing_tops_mm"] == ""


def test_the_command_reads_each_trial_s_cached_pile_and_plan(tmp_path, capsys, compose_config):
    cfg = compose_config([f"pile_cache={tmp_path / 'piles'}"])
    run = resolve(cfg)
    material = build(run.material)
    job = tmp_path / "sweep" / "0"
    job.mkdir(parents=True)
    (job / "run.json").write_text(json.dumps({"config": OmegaConf.to_container(cfg, resolve=True)}))
    floor = container_for(run.scene).floor_z
    rows = [{"trial": trial, "x": 0.65, "y": 0.0, "yaw_deg": 90.0, "aperture_mm": 40.0, "spread_width_mm": np.nan,
             "tip_height_mm": 10.3} for trial in (0, 1)]
    pd.DataFrame(rows).to_csv(job / "trials.csv", index=False)
    under_first_plate = [0.65, -0.0215, floor + material.protrusion_length * MM]
    staples_at([under_first_plate], [ON_ITS_LEGS], material).save(trial_pile_path(run, material, 0, tmp_path / "piles"))  # trial 1's was not kept
    out = tmp_path / "support.csv"
    assert main([str(tmp_path / "sweep"), "--out", str(out)]) == 0
    assert "2 plates measured" in capsys.readouterr().out
    table = pd.read_csv(out)
    assert table["trial"].tolist() == [0, 0] and table["plate"].tolist() == ["first", "second"]
    assert table["standing_under"].tolist() == [1, 0] and table["standing_tops_mm"].iloc[0] == pytest.approx(10 + 0.5 * material.wire_width, abs=0.01)
    assert main([str(tmp_path / "nothing")]) == 2  # no job there: one clear line, not a traceback
