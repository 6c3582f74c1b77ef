"""Does letting settled items rest change what a pick lifts?  Paired trials with and without it.

    python -m pbtangle -m material.pile_mass=30 sim.rest_margin=5.0,null trials=40 \
        hydra/launcher=local_parallel hydra.sweep.dir=runs/resting_paired
    python benchmarks/resting_equivalence.py runs/resting_paired

Resting (``pbtangle/sim/resting.py``) changes the trajectory, so the throughput issue asks
that the picked-mass distributions of at least 40 paired trials be shown indistinguishable.
``rest_margin`` only acts during the pick, so both jobs of the sweep pick from the same
re-packed piles.  Compares, over the trials valid in both jobs, the mass the physics lifted
(``true_mass_g``, before the load cell's noise; lifting nothing counts as 0 g here: resting
must not change how often a pick lifts nothing either) with the report's tests, and prints
what resting buys in wall time, trial by trial.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pandas as pd
from scipy import stats

from pbtangle.experiment import RUN_FILE, TRIALS_FILE
from pbtangle.report import compare_samples


def job_trials(root: Path) -> dict[str, pd.DataFrame]:
    """Each job's rows under ``root``, keyed 'resting' or 'awake' by its ``sim.rest_margin``."""
    jobs = {}
    for file in sorted(root.rglob(TRIALS_FILE)):
        margin = json.loads((file.parent / RUN_FILE).read_text())["config"]["sim"]["rest_margin"]
        name = "awake" if margin is None else "resting"
        if name in jobs:
            raise SystemExit(f"{root}: more than one {name} job ({file.parent})")
        jobs[name] = pd.read_csv(file).drop_duplicates("trial").set_index("trial").sort_index()
    if set(jobs) != {"awake", "resting"}:
        raise SystemExit(f"{root}: needs one job with sim.rest_margin=null and one with a margin, found {sorted(jobs)}")
    return jobs


def discordant(what: str, in_awake: pd.Series, in_resting: pd.Series) -> str:
    """How many trials had ``what`` in one job only, with McNemar's exact test (same piles)."""
    in_awake, in_resting = in_awake.astype(bool), in_resting.astype(bool)
    only_awake, only_resting = int((in_awake & ~in_resting).sum()), int((in_resting & ~in_awake).sum())
    p = stats.binomtest(only_awake, only_awake + only_resting).pvalue if only_awake + only_resting else float("nan")
    return f"  {what} in one job only: awake {only_awake}, resting {only_resting} (McNemar exact p = {p:.3f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", type=Path, help="the sweep dir holding both jobs")
    args = parser.parse_args()
    jobs = job_trials(args.sweep)
    awake, resting = jobs["awake"], jobs["resting"]
    both = awake.index.intersection(resting.index)
    awake, resting = awake.loc[both], resting.loc[both]
    print(f"{len(both)} trials run both ways (piles shared: {bool((awake['seed'] == resting['seed']).all())})")
    for name, rows in (("awake", awake), ("resting", resting)):
        print(f"  {name}: {int((~rows['valid']).sum())} invalid, {int((rows['valid'] & rows['discarded']).sum())} lifted nothing")
    valid = awake["valid"].astype(bool) & resting["valid"].astype(bool)
    a, b = awake.loc[valid, "true_mass_g"].to_numpy(), resting.loc[valid, "true_mass_g"].to_numpy()
    result = compare_samples(a, b, matched=(a, b))
    print(
        f"lifted mass over the {result.n_pairs} trials valid both ways: awake {result.mean_a:.3f} ± {result.sd_a:.3f} g, "
        f"resting {result.mean_b:.3f} ± {result.sd_b:.3f} g; difference {result.difference:+.3f} g "
        f"(95 % bootstrap CI {result.ci_low:+.3f} to {result.ci_high:+.3f})"
    )
    print(
        f"  paired Wilcoxon p = {result.wilcoxon_p:.3f}; Mann-Whitney p = {result.mannwhitney_p:.3f}; "
        f"Welch p = {result.welch_p:.3f}; Brown-Forsythe p = {result.brown_forsythe_p:.3f}; "
        f"Kolmogorov-Smirnov p = {stats.ks_2samp(a, b).pvalue:.3f}{'; ' + result.note if result.note else ''}"
    )
    print(discordant("lifted nothing", awake.loc[valid, "discarded"], resting.loc[valid, "discarded"]))
    deepest = stats.wilcoxon(resting["max_penetration_mm"], awake["max_penetration_mm"]).pvalue
    print(
        f"  deepest plate overlap: median {awake['max_penetration_mm'].median():.3f} mm awake, "
        f"{resting['max_penetration_mm'].median():.3f} mm resting (paired Wilcoxon p = {deepest:.3f})"
    )
    print(discordant("invalid", ~awake["valid"].astype(bool), ~resting["valid"].astype(bool)))
    for column, what in (("wall_s", "pick"), ("trial_wall_s", "whole trial")):
        ratio = (awake[column] / resting[column]).median()
        print(f"{what}: median {awake[column].median():.1f} s awake, {resting[column].median():.1f} s resting; awake/resting median x{ratio:.2f}")
    print(f"items awake at the pick's start with resting: median {resting['awake_items'].median():.0f}")


if __name__ == "__main__":
    main()
