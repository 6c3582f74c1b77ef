"""How densely a staple pile packs and how much it entangles: measures of a pile's state (SPEC 7).

SPEC 6 explains the rig's peak at l = 10 mm by two abilities that pull apart as the
legs grow: to entangle (longer legs hook more) and to pack (they pack less densely),
after Gravish, Franklin, Hu & Goldman, "Entangled granular media" (PRL 108, 208001,
2012). These measures put numbers on both for a simulated pile, so that a model's PL
curve can be explained, or its missing peak traced, from the piles it forms.

- *Entanglement*, as in that paper's simulations: two staples are entangled when a
  segment of one's spine (its crown and legs, as wire centrelines) passes through the
  other's "U", the rectangle its crown and legs enclose. Each staple's count is the
  number of others entangled with it.
- *Packing fraction*: the staples' solid volume over the pile's bulk, the volume under
  its top surface (the highest wire in each 4 mm cell of its footprint).
- *Lying fraction*: staples whose U lies within 25 degrees of the horizontal; a staple
  that lies flat can be threaded only by one that stands or leans.
- *Standing fraction*: staples standing on their legs, the legs within 25 degrees of
  straight down; each is a column that can carry a plate tip at its leg's height.

Pure numpy and scipy on a :class:`~pbtangle.materials.pile.PileSnapshot`, which holds
each body's centre of mass and orientation as PyBullet reports them.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from pbtangle.config import MM, RunConfig, build
from pbtangle.experiment import pile_key
from pbtangle.materials.pile import PileSnapshot
from pbtangle.materials.staples import StapleMaterial
from pbtangle.report import RUN_FILE, ReportError, command_line, mean_sd

LYING_TILT = np.radians(25.0)  # also the standing staple's legs from the vertical
SAMPLES_PER_SEGMENT = 8  # points along each spine segment for the pile's top surface
# The top surface's cell: a third of the crown. The packing fraction's absolute value depends on it (on the
# search's piles 2 mm cells gave 1.3 times, 6 mm 0.88 times the 4 mm value), its order across PLs did not:
# compare piles at one cell size.
SURFACE_CELL = 4 * MM


@dataclass(frozen=True)
class PileStructure:
    """What one pile's state says about its ability to entangle and to pack."""

    staples: int
    entanglements_per_staple: float  # mean over staples of the others entangled with it
    entangled_fraction: float  # staples entangled with at least one other
    packing_fraction: float
    lying_fraction: float  # staples lying: their U within LYING_TILT of the horizontal
    standing_fraction: float  # staples on their legs: the legs within LYING_TILT of straight down
    height_mm: float  # mean height of the top surface above the lowest wire's underside


def spine_local(material: StapleMaterial) -> np.ndarray:
    """(4, 3) m: leg tip, crown corner, crown corner, leg tip along the wire's centreline, in the staple's frame."""
    a = (material.crown - material.wire_thickness) / 2 * MM  # leg centreline from the crown centre
    tip = -(material.protrusion_length - material.wire_thickness / 2) * MM
    return np.array([[-a, 0.0, tip], [-a, 0.0, 0.0], [a, 0.0, 0.0], [a, 0.0, tip]])


def spines(material: StapleMaterial, snapshot: PileSnapshot) -> np.ndarray:
    """(N, 4, 3) m: every staple's spine in the world; the snapshot's positions are centres of mass."""
    rotation = Rotation.from_quat(snapshot.orientations)
    local = spine_local(material) - material.solid.center_mass
    return snapshot.positions[:, None, :] + np.stack([rotation.apply(point) for point in local], axis=1)


def spine_points(material: StapleMaterial, snapshot: PileSnapshot, samples: int = SAMPLES_PER_SEGMENT) -> np.ndarray:
    """(N, 3 * samples, 3) m: points along every staple's spine (both legs and the crown) in the world."""
    world = spines(material, snapshot)
    along = np.linspace(0.0, 1.0, samples)[None, :, None]
    return np.concatenate([world[:, [n]] + along * (world[:, [n + 1]] - world[:, [n]]) for n in range(3)], axis=1)


def standing(snapshot: PileSnapshot) -> np.ndarray:
    """(N,) bool: staples on their legs, the legs within LYING_TILT of straight down (along the staple's -z)."""
    return Rotation.from_quat(snapshot.orientations).apply([0.0, 0.0, 1.0])[:, 2] > np.cos(LYING_TILT)


def entangled_pairs(material: StapleMaterial, snapshot: PileSnapshot) -> np.ndarray:
    """(k, 2) indices of every entangled pair (i < j): a segment of one's spine through the other's U."""
    world = spines(material, snapshot)
    centres = world[:, 1:3].mean(axis=1)  # crown centres: the staples' own frames
    reach = 2 * float(np.linalg.norm(spine_local(material), axis=1).max())  # farther apart, no segment meets the other's U
    pairs = cKDTree(centres).query_pairs(reach, output_type="ndarray").reshape(-1, 2)
    rotations = Rotation.from_quat(snapshot.orientations)
    through = passes_through(material, world, centres, rotations, pairs[:, 0], pairs[:, 1])
    through |= passes_through(material, world, centres, rotations, pairs[:, 1], pairs[:, 0])
    return pairs[through]


def passes_through(
    material: StapleMaterial, world: np.ndarray, centres: np.ndarray, rotations: Rotation, owners: np.ndarray, others: np.ndarray
) -> np.ndarray:
    """Whether any spine segment of staple ``others[k]`` crosses the U of staple ``owners[k]``."""
    if len(owners) == 0:
        return np.zeros(0, dtype=bool)
    local = spine_local(material)
    half_crown, tip = local[2, 0], local[0, 2]
    inverse = rotations[owners].inv()
    points = np.stack([inverse.apply(world[others, n] - centres[owners]) for n in range(4)], axis=1)  # in the owner's frame
    start, end = points[:, :-1], points[:, 1:]  # the three segments
    y0, y1 = start[..., 1], end[..., 1]
    crosses = y0 * y1 < 0  # the segment's ends lie on either side of the U's plane
    t = np.where(crosses, y0 / np.where(crosses, y0 - y1, 1.0), 0.0)
    hit = start + t[..., None] * (end - start)
    inside = crosses & (np.abs(hit[..., 0]) < half_crown) & (hit[..., 2] < 0.0) & (hit[..., 2] > tip)
    return inside.any(axis=1)


def pile_structure(material: StapleMaterial, snapshot: PileSnapshot, cell: float = SURFACE_CELL) -> PileStructure:
    """Entanglement and packing of one pile; ``cell`` (m) is the side of the top surface's cells."""
    count = len(snapshot.positions)
    pairs = entangled_pairs(material, snapshot)
    per_staple = np.bincount(pairs.ravel(), minlength=count)
    points = spine_points(material, snapshot).reshape(-1, 3)
    half_wire = material.wire_width * MM / 2
    floor = points[:, 2].min() - half_wire
    cells = np.floor(points[:, :2] / cell).astype(int)
    tops = pd.Series(points[:, 2]).groupby([cells[:, 0], cells[:, 1]]).max() + half_wire - floor
    return PileStructure(
        staples=count,
        entanglements_per_staple=float(per_staple.mean()),
        entangled_fraction=float((per_staple > 0).mean()),
        packing_fraction=count * float(material.solid.volume) / (float(tops.sum()) * cell**2),
        lying_fraction=float(np.mean(np.abs(Rotation.from_quat(snapshot.orientations).apply([0.0, 1.0, 0.0])[:, 2]) > np.cos(LYING_TILT))),
        standing_fraction=float(np.mean(standing(snapshot))),
        height_mm=float(tops.mean()) / MM,
    )


def staple_job(job: Path, cache: Path | None = None) -> tuple[RunConfig, StapleMaterial, Path]:
    """A staple job's config as its ``run.json`` saved it, its material, and its pile cache (or ``cache``)."""
    saved = json.loads((job / RUN_FILE).read_text())["config"]
    run = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(RunConfig), saved))
    material = build(run.material)
    if not isinstance(material, StapleMaterial):
        raise ReportError(f"{job}: material {material.name!r} is not staples; only staple piles are measured")
    folder = cache or (Path(run.pile_cache) if run.pile_cache else None)
    if folder is None:
        raise ReportError(f"{job}: the job kept no pile cache (pile_cache=null); give --piles")
    return run, material, folder


def job_piles(job: Path, cache: Path | None = None) -> tuple[StapleMaterial, str, list[tuple[str, PileSnapshot]]]:
    """A staple job's material, pile key and the piles it met, from the pile cache its ``run.json`` names (or ``cache``)."""
    run, material, folder = staple_job(job, cache)
    key = pile_key(run)
    stem = f"{material.name}-{key}"
    repacked = {tuple(int(n) for n in path.stem.split("-trial-")[1].split("-")): path for path in folder.glob(f"{stem}-trial-*.npz")}
    piles = [("poured", folder / f"{stem}.npz")] + [(f"trial seed {list(seed)}", repacked[seed]) for seed in sorted(repacked)]
    return material, key, [(label, PileSnapshot.load(path)) for label, path in piles if path.exists()]


def measure_jobs(paths: list[Path], cache: Path | None = None) -> pd.DataFrame:
    """One row per pile that the staple jobs under ``paths`` met; jobs that share piles (paired conditions) count them once."""
    rows, seen = [], set()
    for job in sorted({run.parent for path in paths for run in path.rglob(RUN_FILE)}):
        material, key, piles = job_piles(job, cache)
        if key in seen:
            continue
        seen.add(key)
        for label, snapshot in piles:
            rows.append(
                {"job": str(job), "pile_key": key, "protrusion_length_mm": material.protrusion_length, "pile": label, **asdict(pile_structure(material, snapshot))}
            )
    if not rows:
        raise ReportError(f"no staple job with cached piles under {', '.join(map(str, paths))}")
    return pd.DataFrame(rows)


def summary_table(rows: pd.DataFrame) -> pd.DataFrame:
    """Per PL: piles measured and each measure's mean ± s.d. over them."""
    measures = ["entanglements_per_staple", "entangled_fraction", "packing_fraction", "lying_fraction", "standing_fraction", "height_mm", "staples"]
    grouped = rows.groupby("protrusion_length_mm")
    table = pd.DataFrame({"piles": grouped.size()})
    for name in measures:
        table[name] = [plus_minus(*mean_sd(group[name])) for _, group in grouped]
    return table.reset_index()


def plus_minus(mean: float, sd: float) -> str:
    """'mean ± s.d.' to three significant figures (the s.d. left off where there is one pile)."""
    return f"{mean:.3g}" + (f" ± {sd:.2g}" if np.isfinite(sd) else "")


def staple_table_command(
    module: str,
    doc: str,
    rows_of: Callable[[list[Path], Path | None], pd.DataFrame],
    shown: Callable[[pd.DataFrame], str],
    noun: str,
    argv: list[str] | None,
) -> int:
    """The CLI every pile measure shares: staple jobs (and a pile cache) in, ``shown(rows)`` printed, the rows optionally to a CSV.

    ``noun`` names what one row measures ("pile", "plate") in the help and the closing line.
    """
    parser = argparse.ArgumentParser(prog=f"python -m {module}", description=doc.splitlines()[0])
    parser.add_argument("paths", type=Path, nargs="+", help="staple jobs or sweep dirs (every run.json below them)")
    parser.add_argument("--piles", type=Path, help="the pile cache (default: the one each job's config names)")
    parser.add_argument("--out", type=Path, help=f"write every {noun}'s row to this CSV")

    def write(args) -> str:
        rows = rows_of(args.paths, args.piles)
        print(shown(rows))
        if args.out is None:
            return f"{len(rows)} {noun}s measured"
        rows.to_csv(args.out, index=False)
        return f"{len(rows)} {noun}s measured, one row each in {args.out}"

    return command_line(parser, write, argv)


def main(argv: list[str] | None = None) -> int:
    def shown(rows: pd.DataFrame) -> str:
        return summary_table(rows).to_markdown(index=False)

    return staple_table_command("pbtangle.materials.entanglement", __doc__, measure_jobs, shown, "pile", argv)


if __name__ == "__main__":
    sys.exit(main())
