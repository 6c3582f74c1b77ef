"""Cost of forming a staple pile and of one fixed-point pick, and the pick's overhead.

    python benchmarks/pick_cost.py --pile-mass 60 --picks 3

Prints, per pick, wall time, time inside ``stepSimulation`` and their ratio (the
overhead target of the throughput issue is <= 1.15), with the pile-formation time.
Run it on an otherwise idle machine and compare ratios from one run only.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from hydra import compose, initialize_config_dir

from pbtangle.config import build, register, resolve
from pbtangle.experiment import one_trial, settled_pile
from pbtangle.sim.assets import resource_dir


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pile-mass", type=float, default=60.0, help="g of staples")
    parser.add_argument("--protrusion-length", type=float, default=10.0, help="mm")
    parser.add_argument("--picks", type=int, default=3)
    parser.add_argument("overrides", nargs="*", help="extra Hydra overrides, e.g. sim.grip_substeps=4")
    args = parser.parse_args()
    register()
    overrides = [f"material.pile_mass={args.pile_mass}", f"material.protrusion_length={args.protrusion_length}", *args.overrides]
    with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
        cfg = compose(config_name="config", overrides=overrides)
    run = resolve(cfg)
    material, strategy, camera = build(run.material), build(run.strategy), build(run.camera)
    start = time.perf_counter()
    snapshot, _ = settled_pile(run, material, cache=Path(tempfile.mkdtemp()))
    print(f"pile: {len(snapshot.masses)} staples, formed in {time.perf_counter() - start:.1f} s wall")
    ratios = []
    for trial in range(args.picks):
        began = time.perf_counter()
        record = one_trial(run, material, strategy, camera, snapshot, trial, "benchmark")
        whole = time.perf_counter() - began
        ratio = record.wall_s / record.physics_s
        ratios.append(ratio)
        print(
            f"pick {trial}: {record.wall_s:.1f} s wall, {record.physics_s:.1f} s in physics steps, "
            f"{record.sim_s:.3f} s simulated, wall/physics {ratio:.3f}; whole trial with rebuild and "
            f"vibration {whole:.1f} s; lifted {record.n_lifted} "
            f"({record.true_mass_g:.2f} g), max penetration {record.max_penetration_mm:.3f} mm"
        )
    print(f"median wall/physics over {len(ratios)} picks: {statistics.median(ratios):.3f}")


if __name__ == "__main__":
    main()
