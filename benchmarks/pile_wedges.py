"""Do a material's fresh piles form wedged items, and do they keep still at the grip's steps?

    python benchmarks/pile_wedges.py [--trials 10] [overrides...]
    python benchmarks/pile_wedges.py --trials 10 material=wild_rocket scene=herb_area material.pile_mass=1.5

For each trial it forms the trial's pile as the run would (an open area's re-forming, or a
staple box's vibration of the job's pile), then reports the deepest overlap between two
items, how many wedged parts :meth:`Pile.free_jams` released, and the fastest item over
200 ms stepped at the grip's settings with the robot parked 25 cm above.  That last figure
is what a pick starts from: above a few cm/s the pile moves by itself
(docs/herb_physics.md, "Wedged items").
"""

from __future__ import annotations

import argparse

import numpy as np
from hydra import compose, initialize_config_dir

from pbtangle.config import build, register, resolve
from pbtangle.experiment import prepare_pile, settled_pile, stage, trial_seed
from pbtangle.sim.assets import resource_dir

PARKED_TIME = 0.2  # s stepped at the grip's settings
CHECK = 0.005  # s between speed checks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    register()
    with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
        run = resolve(compose(config_name="config", overrides=args.overrides))
    material = build(run.material)
    base = None if run.scene.kind == "open_area" else settled_pile(run, material, None)[0]
    for trial in range(args.trials):
        with stage(run, material.deformable) as st:
            pile = prepare_pile(st, run, material, base, np.random.default_rng([*trial_seed(run, trial), 0]))
            overlap = max([0.0, *(-cp[8] for cp in pile.item_contacts())])
            fastest = 0.0
            with st.world.refined(run.sim.grip_refinement):
                for _ in range(round(PARKED_TIME / CHECK)):
                    st.robot.step(st.world.steps_for(CHECK))
                    fastest = max(fastest, float(pile.speeds().max()))
        print(
            f"trial {trial}: {len(pile.bodies)} items, deepest item overlap {overlap * 1e3:.3f} mm, "
            f"{pile.jams_freed} wedged parts freed, fastest item parked at the grip's settings {fastest:.3f} m/s",
            flush=True,
        )


if __name__ == "__main__":
    main()
