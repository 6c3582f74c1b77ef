"""Does longer shaking make a staple pile entangle differently, and does the order across PLs change?

    python benchmarks/pile_entanglement.py [overrides...] [--lengths 6 8 10 12] [--times 0.3 1 3 10] [--out rows.csv]

The rig shakes its box for 10 s before every pick; the simulation compresses that into
``scene.vibration_sim_time`` (0.3 s by default, 0.1-0.6 s in the staple search). For each
PL this pours the job's pile (seed ``[seed, 0]``, from the pile cache when given), then
shakes it as :meth:`Pile.vibrate` does, chunk after chunk, up to each cumulative time in
``--times``, letting it settle after each chunk and measuring it
(:func:`pbtangle.materials.entanglement.pile_structure`). Rows go to ``--out`` as they
come. A settle between chunks is not in the rig's continuous shaking; it lets every
measurement see a resting pile, as a pick would.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np
import pandas as pd
from hydra import compose, initialize_config_dir

from pbtangle.config import build, register, resolve
from pbtangle.experiment import settled_pile, stage
from pbtangle.materials.entanglement import pile_structure
from pbtangle.materials.pile import Pile
from pbtangle.sim.assets import resource_dir


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lengths", type=float, nargs="+", default=[6.0, 8.0, 10.0, 12.0])
    parser.add_argument("--times", type=float, nargs="+", default=[0.3, 1.0, 3.0, 10.0], help="cumulative s of shaking")
    parser.add_argument("--out", type=Path)
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    register()
    rows = []
    for length in args.lengths:
        with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
            run = resolve(compose(config_name="config", overrides=[*args.overrides, f"material.protrusion_length={length}"]))
        material = build(run.material)
        snapshot, _ = settled_pile(run, material, None if run.pile_cache is None else Path(run.pile_cache))
        rng = np.random.default_rng([run.seed, 2])
        with stage(run, material.deformable) as st:
            pile = Pile.rebuild(st.world, st.scene.container, material, snapshot)
            shaken, started = 0.0, time.perf_counter()
            for total in [0.0, *sorted(args.times)]:
                settled = pile.vibrate(replace(run.scene, vibration_sim_time=total - shaken), run.sim, rng) if total > shaken else None
                shaken = total
                row = {"protrusion_length_mm": length, "shaken_s": total, "settled": None if settled is None else settled.settled}
                row |= asdict(pile_structure(material, pile.snapshot())) | {"wall_s": time.perf_counter() - started}
                rows.append(row)
                print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in row.items()), flush=True)
                if args.out is not None:
                    pd.DataFrame(rows).to_csv(args.out, index=False)
    table = pd.DataFrame(rows).pivot(index="shaken_s", columns="protrusion_length_mm", values="entanglements_per_staple")
    print("\nentanglements per staple, by cumulative shaking (rows) and PL (columns):\n" + table.to_markdown(floatfmt=".2f"))


if __name__ == "__main__":
    main()
