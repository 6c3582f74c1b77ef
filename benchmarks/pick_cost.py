"""Cost of forming a staple pile and of fixed-point picks from it, and the picks' overhead.

    python benchmarks/pick_cost.py --pile-mass 60 --picks 5 [--cache runs/piles] [overrides...]

Prints, per pick, the whole trial's wall time (rebuild, re-pack by vibration, pick,
measure), the pick's wall time, the time inside ``stepSimulation`` and their ratio (the
throughput issue's overhead target is <= 1.15), then the medians and picks per minute.
Quote ratios from one run only: the machine is shared and its speed varies.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from pbtangle.config import build, register, resolve
from pbtangle.experiment import one_trial, settled_pile
from pbtangle.sim.assets import resource_dir


def measure(pile_mass: float, picks: int, overrides=(), cache: Path | None = None, protrusion_length: float = 10.0) -> list:
    """``picks`` whole FP trials on a pile of ``pile_mass`` g, printing each; returns their records."""
    register()
    every = [f"material.pile_mass={pile_mass}", f"material.protrusion_length={protrusion_length}", *overrides]
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
        cfg = compose(config_name="config", overrides=every)
    run = resolve(cfg)
    material, strategy, camera = build(run.material), build(run.strategy), build(run.camera)
    start = time.perf_counter()
    snapshot, _ = settled_pile(run, material, cache=cache or Path(tempfile.mkdtemp()))
    print(f"pile: {len(snapshot.masses)} staples ({pile_mass:g} g), ready in {time.perf_counter() - start:.1f} s wall")
    records = []
    for trial in range(picks):
        record = one_trial(run, material, strategy, camera, snapshot, trial, "benchmark")
        records.append(record)
        print(
            f"pick {trial}: trial {record.trial_wall_s:.1f} s, pick {record.wall_s:.1f} s wall, "
            f"{record.physics_s:.1f} s in physics steps (wall/physics {record.wall_s / record.physics_s:.3f}), "
            f"{record.sim_s:.3f} s simulated; {record.awake_items} items awake ({record.woken_items} woken); "
            f"tips {record.tip_height_mm:.1f} mm above the floor (wrist gave {record.wrist_give_mm:.1f}), {record.n_engaged} items between them; lifted {record.n_lifted} ({record.true_mass_g:.2f} g), "
            f"max penetration {record.max_penetration_mm:.3f} mm{'' if record.valid else '; INVALID: ' + record.invalid_reason}"
        )
    trial_s = statistics.median(r.trial_wall_s for r in records)
    print(
        f"median of {len(records)}: trial {trial_s:.1f} s ({60 / trial_s:.2f} picks/min), "
        f"pick {statistics.median(r.wall_s for r in records):.1f} s, "
        f"wall/physics {statistics.median(r.wall_s / r.physics_s for r in records):.3f} (pick), "
        f"{statistics.median(r.trial_wall_s / r.trial_physics_s for r in records):.3f} (whole trial)"
    )
    return records


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pile-mass", type=float, default=60.0, help="g of staples")
    parser.add_argument("--protrusion-length", type=float, default=10.0, help="mm")
    parser.add_argument("--picks", type=int, default=5)
    parser.add_argument("--cache", type=Path, help="pile cache dir (default: a fresh temporary one, so the pour is timed)")
    parser.add_argument("overrides", nargs="*", help="extra Hydra overrides, e.g. sim.grip_substeps=4")
    args = parser.parse_args()
    measure(args.pile_mass, args.picks, args.overrides, args.cache, args.protrusion_length)


if __name__ == "__main__":
    main()
