"""Cost of one depth render and one Graspability/Spread-and-Pick plan on a settled staple pile.

    python benchmarks/gi_cost.py --pile-mass 60 --repeats 5 --maps docs/maps/staples

Times the render and the plan (GI over the strategy's yaw sweep, plus the entanglement
map) at the default 424x240 and at the full 848x480 resolution, and optionally saves the
debug pictures of the last plan.  Compare the plan time with a pick's wall time
(benchmarks/pick_cost.py) measured in the same run of the machine.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

from pbtangle.config import build, register, resolve
from pbtangle.experiment import settled_pile, stage
from pbtangle.materials.pile import Pile
from pbtangle.sim.assets import resource_dir
from pbtangle.sim.camera import OverheadCamera
from pbtangle.strategies import PickContext


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pile-mass", type=float, default=60.0, help="g of staples")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--maps", type=Path, default=None, help="prefix for the debug PNGs of the last plan")
    args = parser.parse_args()
    register()
    with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"material.pile_mass={args.pile_mass}", "strategy=snp"])
    run = resolve(cfg)
    material, strategy, camera = build(run.material), build(run.strategy), build(run.camera)
    snapshot, _ = settled_pile(run, material, cache=Path(tempfile.gettempdir()) / "pbtangle-bench-piles")
    rng = np.random.default_rng(0)
    with stage(run) as st:
        pile = Pile.rebuild(st.world, st.scene.container, material, snapshot)
        pile.vibrate(run.scene, run.sim, rng)
        container = st.scene.container
        area = (float(container.inner[0]), float(container.inner[1]))
        context = PickContext(tuple(container.centre[:2]), area, run.gripper.aperture_m, st.robot.plates.max_aperture, rng)
        for width, height in ((camera.width, camera.height), (848, 480)):
            spec = dataclasses.replace(camera, width=width, height=height)
            view = OverheadCamera(st.world.client, spec, container.centre, area)
            renders, plans = [], []
            for _ in range(args.repeats):
                began = time.perf_counter()
                observation = view.render(rng)
                renders.append(time.perf_counter() - began)
                began = time.perf_counter()
                plan = strategy.plan(observation, context)
                plans.append(time.perf_counter() - began)
            print(
                f"{width}x{height}: render {1e3 * statistics.median(renders):.0f} ms, "
                f"plan ({strategy.name}, {strategy.n_yaws} yaws) {1e3 * statistics.median(plans):.0f} ms "
                f"(medians of {args.repeats}); plan: x={plan.x:.4f} y={plan.y:.4f} yaw={np.degrees(plan.yaw):.0f} deg "
                f"{plan.note}"
            )
            if args.maps is not None:
                args.maps.parent.mkdir(parents=True, exist_ok=True)
                strategy.save_debug_maps(observation, f"{args.maps}_{width}x{height}")


if __name__ == "__main__":
    main()
