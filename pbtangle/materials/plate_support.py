"""What lies under the plate tips at a staple pick: the wires that can hold the plates above the floor.

On the rig the plate tips reach the box's floor (SPEC 4.1); in the simulation a pile can
stop them millimetres above it (``tip_height_mm`` in trials.csv), however hard the
sprung mount presses. This looks, for every trial whose prepared pile the cache kept, at
that pile before the plates came down: the staples with a wire under each plate's tip,
the highest of them, and those standing on their legs, columns that a plate pressing
straight down cannot push aside.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd

from pbtangle.config import MM
from pbtangle.experiment import trial_pile_path
from pbtangle.materials.entanglement import spine_points, staple_job, staple_table_command, standing
from pbtangle.materials.pile import PileSnapshot
from pbtangle.materials.staples import StapleMaterial
from pbtangle.report import RUN_FILE, TRIALS_FILE, ReportError
from pbtangle.sim.robot import PlateGeometry
from pbtangle.sim.scene import container_for


def plate_centres(x: float, y: float, yaw: float, aperture: float, plates: PlateGeometry) -> np.ndarray:
    """(2, 2) m: the two plates' centres in the plane, half the aperture and half a plate out along the opening (yaw, rad)."""
    along = np.array([np.cos(yaw), np.sin(yaw)])
    offset = 0.5 * (aperture + plates.thickness)
    return np.array([x, y]) + np.outer([-offset, offset], along)


def supports(
    material: StapleMaterial, snapshot: PileSnapshot, centre: np.ndarray, yaw: float, plates: PlateGeometry, floor: float
) -> dict:
    """The staples with a wire under the plate whose tip is centred at ``centre``, and how high they reach above ``floor``.

    A wire counts when its centreline passes within half a wire of the tip's footprint;
    heights add half the wire's wider side to the centreline (within 0.1 mm of its top).
    The standing staples' tops are all listed, lowest first: an upright column ends at its
    legs' height, one leaning within the standing tilt reaches higher and can give way.
    """
    along, across = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
    points = spine_points(material, snapshot)
    offset = points[..., :2] - centre
    half_wire = 0.5 * material.wire_width * MM
    inside = (np.abs(offset @ along) <= 0.5 * plates.thickness + half_wire) & (np.abs(offset @ across) <= 0.5 * plates.width + half_wire)
    under = inside.any(axis=1)
    tops = (np.where(inside, points[..., 2], -np.inf).max(axis=1) + half_wire - floor) / MM
    upright = under & standing(snapshot)
    return {
        "staples_under": int(under.sum()),
        "standing_under": int(upright.sum()),
        "top_mm": float(tops[under].max()) if under.any() else np.nan,
        "standing_tops_mm": " ".join(f"{top:.2f}" for top in np.sort(tops[upright])),
    }


def job_supports(job: Path, cache: Path | None = None) -> pd.DataFrame:
    """One row per plate and trial of a staple job whose prepared pile is in the cache: what lay under the plate."""
    run, material, folder = staple_job(job, cache)
    plates, floor = PlateGeometry.from_urdf(), container_for(run.scene).floor_z
    rows = []
    for trial in pd.read_csv(job / TRIALS_FILE).itertuples():
        path = trial_pile_path(run, material, int(trial.trial), folder)
        if not path.exists():
            continue
        snapshot, yaw = PileSnapshot.load(path), np.radians(trial.yaw_deg)
        opening = max(trial.aperture_mm, trial.spread_width_mm if np.isfinite(trial.spread_width_mm) else 0.0) * MM
        for side, centre in zip(("first", "second"), plate_centres(trial.x, trial.y, yaw, opening, plates)):
            rows.append(
                {
                    "job": str(job), "protrusion_length_mm": material.protrusion_length, "trial": int(trial.trial), "plate": side,
                    "tip_height_mm": trial.tip_height_mm, **supports(material, snapshot, centre, yaw, plates, floor),
                }
            )
    return pd.DataFrame(rows)


def measure(paths: list[Path], cache: Path | None = None) -> pd.DataFrame:
    """Every staple job's rows under ``paths`` (a job, or a sweep dir of them)."""
    jobs = sorted({run.parent for path in paths for run in path.rglob(RUN_FILE) if (run.parent / TRIALS_FILE).exists()})
    frames = [frame for job in jobs if not (frame := job_supports(job, cache)).empty]
    if not frames:
        raise ReportError(f"no staple trial with a cached pile under {', '.join(map(str, paths))}")
    return pd.concat(frames, ignore_index=True)


def main(argv: list[str] | None = None) -> int:
    def shown(rows: pd.DataFrame) -> str:
        return rows.assign(job=[Path(job).name for job in rows["job"]]).to_markdown(index=False, floatfmt=".2f")

    return staple_table_command("pbtangle.materials.plate_support", __doc__, measure, shown, "plate", argv)


if __name__ == "__main__":
    sys.exit(main())
