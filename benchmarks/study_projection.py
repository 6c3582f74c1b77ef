"""How long the whole study (E1-E7 at full trial counts) takes, from measured per-pick costs.

    python benchmarks/study_projection.py RESULTS_DIR [RESULTS_DIR ...] [--cores 2] [--cost MATERIAL=SECONDS ...]

Counts the picks of every preset in conf/experiment (conditions of its sweep times its
trials, E6 summed over its parts) and prices them with the median whole-trial wall time
(``trial_wall_s``: rebuild, re-pack, look, plan, pick, measure) measured per material in
the given results directories: a job's or sweep's ``trials.csv`` files, or the
``all_trials.csv`` of a report (``docs/results/``).  ``--cost`` prices a material from a
measurement kept elsewhere (a herb trial's wall time from the README, say).  Materials
without a measurement are listed as such.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import pandas as pd
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from pbtangle.config import register
from pbtangle.sim.assets import resource_dir

STUDY = ["e1_protrusions", "e2_protrusion_length", "e3_snp_consistency", "e4_collision_free", "e5_spread_direction",
         "e6_mass_skill", "e7_transfer"]


def preset_picks(name: str) -> dict[str, int]:
    """Picks per material of one preset at full size."""
    with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"experiment={name}", "skill.model=x.json"], return_hydra_config=True)
    if cfg.experiment.get("parts"):
        total: dict[str, int] = {}
        for part in cfg.experiment.parts:
            if "run" in part:
                for material, picks in preset_picks(part.run).items():
                    total[material] = total.get(material, 0) + picks
        return total
    params = OmegaConf.to_container(cfg.hydra.sweeper.params)
    conditions = {key: str(value).split(",") for key, value in params.items()}
    materials = conditions.pop("material", [cfg.material.name])
    per_material = math.prod(len(v) for v in conditions.values()) * cfg.trials
    return {m: per_material for m in materials}


def measured_costs(directories: list[Path]) -> pd.Series:
    """Median whole-trial wall time (s) per material over every trials.csv found."""
    files = [f for d in directories for pattern in ("trials.csv", "all_trials.csv") for f in d.rglob(pattern)]
    if not files:
        raise SystemExit(f"no trials.csv or all_trials.csv under {', '.join(map(str, directories))}")
    frame = pd.concat([pd.read_csv(f) for f in files], ignore_index=True)
    column = "trial_wall_s" if "trial_wall_s" in frame else "wall_s"
    return frame.groupby("material")[column].median()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, nargs="+")
    parser.add_argument("--cores", type=int, default=2, help="jobs run side by side (the joblib launcher)")
    parser.add_argument("--cost", action="append", default=[], metavar="MATERIAL=SECONDS",
                        help="a whole trial's wall time measured elsewhere; wins over the results")
    args = parser.parse_args()
    register()
    costs = measured_costs(args.results)
    for given in args.cost:
        material, _, seconds = given.partition("=")
        try:
            costs[material] = float(seconds)
        except ValueError:
            parser.error(f"--cost {given}: expected MATERIAL=SECONDS, e.g. plastic_herb=4600")
    rows, total = [], 0.0
    for name in STUDY:
        for material, picks in preset_picks(name).items():
            cost = costs.get(material, math.nan)
            hours = picks * cost / 3600 / args.cores
            total += 0.0 if math.isnan(hours) else hours
            rows.append({"experiment": name, "material": material, "picks": picks, "s_per_pick": cost, "hours": hours})
    table = pd.DataFrame(rows)
    print(table.to_string(index=False, float_format=lambda v: f"{v:.1f}"))
    missing = sorted(set(table.loc[table["s_per_pick"].isna(), "material"]))
    print(f"\n{table['picks'].sum()} picks; {total:.1f} h on {args.cores} cores for the measured materials"
          + (f"; not measured: {', '.join(missing)}" if missing else ""))


if __name__ == "__main__":
    main()
