"""How the cost of a staple pick grows with the pile: 15, 30, 60 and 120 g, and the exponent.

    python benchmarks/scaling.py --masses 15 30 60 120 --picks 5

Runs ``--picks`` whole FP trials per pile mass (``pick_cost.measure``) and fits
cost = a * mass^k by least squares on the log-log medians, for the pick alone and for the
whole trial (re-pack included).  A pile that cannot fit the box stops with its message.
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np
from pick_cost import measure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--masses", type=float, nargs="+", default=[15.0, 30.0, 60.0, 120.0], help="g of staples")
    parser.add_argument("--picks", type=int, default=5)
    args = parser.parse_args()
    medians = {}
    for mass in args.masses:
        records = measure(mass, args.picks)
        medians[mass] = (statistics.median(r.wall_s for r in records), statistics.median(r.trial_wall_s for r in records))
    masses = np.log(list(medians))
    for name, column in (("pick", 0), ("whole trial", 1)):
        exponent = np.polyfit(masses, np.log([m[column] for m in medians.values()]), 1)[0]
        costs = ", ".join(f"{mass:g} g: {m[column]:.1f} s" for mass, m in medians.items())
        print(f"{name}: {costs}; cost grows as mass^{exponent:.2f}")


if __name__ == "__main__":
    main()
