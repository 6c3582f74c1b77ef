"""What one physics step of a re-formed herb pile costs, and where Bullet spends it.

    python benchmarks/herb_step_cost.py [--material plastic_herb] [--pile-mass 30] [--steps 200] [--repeats 5]

A herb pick is stepped through its descent, close and lift (about 3 s simulated from a
30 g pile) at the grip's settings; this prints the median wall time per step at the
pile's settings and at the grip's (same run, so their ratio holds on a busy machine),
the floor that puts under one pick, and Bullet's own profile of the grip steps
(``STATE_LOGGING_PROFILE_TIMINGS``): the share in the constraint solver against
collision detection.
"""

from __future__ import annotations

import argparse
import collections
import json
import statistics
import tempfile
import time
from pathlib import Path

from hydra import compose, initialize_config_dir

from pbtangle.config import build, register, resolve
from pbtangle.experiment import stage, trial_pile
from pbtangle.materials.pile import Pile
from pbtangle.sim.assets import resource_dir

PICK_SIM_TIME = 3.0  # s: descent into a 30 g pile at 2 cm/s, close and lift (measured 2.47 + 0.16 + 0.60 s on one pile)


def step_cost(run, material, snapshot, settings: dict, steps: int, profile: Path | None = None) -> float:
    """Wall ms per step of the pile rebuilt in a fresh world and stepped with ``settings``."""
    with stage(run, material.deformable) as st:
        pile = Pile.rebuild(st.world, st.scene.container, material, snapshot)
        client = st.world.client
        client.setPhysicsEngineParameter(**settings)
        material.command_joints(client, pile.bodies)
        for _ in range(20):
            client.stepSimulation()
        log = None if profile is None else client.startStateLogging(client.STATE_LOGGING_PROFILE_TIMINGS, str(profile))
        start = time.perf_counter()
        for _ in range(steps):
            client.stepSimulation()
        wall = time.perf_counter() - start
        if log is not None:
            client.stopStateLogging(log)
    return wall / steps * 1e3


def profile_shares(path: Path, names: tuple[str, ...]) -> dict[str, float]:
    """Share of the profiled step time spent in each of the named Bullet sections."""
    totals, stack = collections.Counter(), []
    for event in json.loads(path.read_text())["traceEvents"]:
        if event["ph"] == "B":
            stack.append(event)
        elif event["ph"] == "E" and stack:
            begin = stack.pop()
            totals[begin["name"].rstrip("0123456789")] += event["ts"] - begin["ts"]
    whole = totals["internalSingleStepSimulation"]
    return {name: totals[name] / whole for name in names}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--material", default="plastic_herb")
    parser.add_argument("--pile-mass", type=float, default=30.0)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--cache", type=Path, default=None, help="pile cache (default: a fresh temporary one)")
    args = parser.parse_args()
    register()
    overrides = ["scene=herb_area", f"material={args.material}", f"material.pile_mass={args.pile_mass}"]
    with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
        run = resolve(compose(config_name="config", overrides=overrides))
    material = build(run.material)
    start = time.perf_counter()
    snapshot, _ = trial_pile(run, material, None, 0, args.cache or Path(tempfile.mkdtemp()))
    print(f"pile: {len(snapshot.masses)} strands ({args.pile_mass:g} g), ready in {time.perf_counter() - start:.0f} s wall")
    sim, grip = run.sim, run.sim.grip_refinement
    settings = {
        "pile": dict(fixedTimeStep=sim.time_step, numSolverIterations=sim.solver_iterations, contactERP=sim.contact_erp),
        "grip": dict(
            fixedTimeStep=sim.time_step / grip.substeps, numSolverIterations=grip.solver_iterations, contactERP=grip.contact_erp
        ),
    }
    cost = {name: [] for name in settings}
    for _ in range(args.repeats):
        for name, values in settings.items():
            cost[name].append(step_cost(run, material, snapshot, values, args.steps))
    median = {name: statistics.median(values) for name, values in cost.items()}
    for name, values in cost.items():
        print(f"{name:5s} settings {settings[name]}: median {median[name]:.1f} ms/step ({', '.join(f'{v:.1f}' for v in values)})")
    grip_steps = PICK_SIM_TIME / (sim.time_step / grip.substeps)
    print(f"grip / pile step cost {median['grip'] / median['pile']:.2f} (same run)")
    print(f"a pick's {PICK_SIM_TIME:g} s at grip settings: {grip_steps:.0f} steps, at least {grip_steps * median['grip'] / 1e3:.0f} s wall")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "timings.json"
        step_cost(run, material, snapshot, settings["grip"], 50, profile=path)
        files = list(Path(folder).glob("timings.json*"))
        shares = profile_shares(files[0], ("processIslands", "performDiscreteCollisionDetection", "updateAabbs"))
    print("Bullet profile of 50 grip steps: " + ", ".join(f"{name} {share:.0%}" for name, share in shares.items()))


if __name__ == "__main__":
    main()
