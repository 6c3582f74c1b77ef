"""Throughput of a sweep on both cores (joblib launcher) against the same sweep on one.

    python benchmarks/parallel.py --pile-mass 20 --trials 2 --jobs 4

Runs a sweep of ``--jobs`` FP jobs (seeds 0, 1, ...) twice into fresh directories --
one job at a time, then two at once -- with the pile cache warmed beforehand so both
runs do the same work, and prints both wall times, their ratio (the throughput issue
asks >= 1.8) and the mean pick time in each (how much two jobs slow each other down).
Jobs differ in cost, so use at least four to keep the two workers evenly loaded.
Run it on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd


def sweep(out: Path, cache: Path, workers: int, args) -> float:
    """Wall time of the sweep with ``workers`` processes."""
    seeds = ",".join(str(s) for s in range(args.jobs))
    command = [
        sys.executable, "-m", "pbtangle", "-m", f"seed={seeds}",
        f"material.pile_mass={args.pile_mass}", f"trials={args.trials}", f"pile_cache={cache}",
        "hydra/launcher=local_parallel", f"hydra.launcher.n_jobs={workers}", f"hydra.sweep.dir={out}",
    ]
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pile-mass", type=float, default=20.0, help="g of staples")
    parser.add_argument("--trials", type=int, default=2, help="picks per job")
    parser.add_argument("--jobs", type=int, default=4, help="jobs in the sweep (seeds 0..jobs-1)")
    args = parser.parse_args()
    root = Path(tempfile.mkdtemp())
    cache = root / "piles"
    sweep(root / "warm", cache, 2, args)  # pours the pile and prepares every trial's pile once
    one = sweep(root / "one", cache, 1, args)
    two = sweep(root / "two", cache, 2, args)
    picks = {run: pd.concat(map(pd.read_csv, (root / run).rglob("trials.csv")))["wall_s"].mean() for run in ("one", "two")}
    print(
        f"{args.jobs} jobs x {args.trials} picks: {one:.1f} s on one core, {two:.1f} s on two; throughput x{one / two:.2f}; "
        f"mean pick {picks['one']:.1f} s alone, {picks['two']:.1f} s two at a time"
    )


if __name__ == "__main__":
    main()
