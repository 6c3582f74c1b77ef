"""What one physics step costs, and the floor that puts under one trial's wall time.

    python benchmarks/step_cost.py [--material staples] [--pile-mass 60] [--steps 200] [--repeats 5] [--cache DIR] [overrides...]

The throughput issue asks for 20 trials a minute per core (3 s each).  Physics is a
trial's cost, so this measures, in one run (ratios hold on a busy machine):

- the trial's pile stepped at the pile's settings with every item awake, which is what
  preparing it costs: vibration moves every staple, tipping the box moves every strand;
- the same pile at the grip's settings (every item awake, as herb strands always are);
- the robot alone at the grip's settings: the cheapest a grip step can be, as if every
  item rested.

It then prints a floor for one trial with the physics unchanged: the preparation the rig
prescribes (the vibration's simulated time for staples; for herbs the box's turn alone,
before the pour and the settling) at the pile's step cost, plus the grip the method
prescribes (lowered from above the pile top to the floor, SPEC 4.1; closed at the servo's
speed; lifted to the reading height; held) at the robot's own step cost, with no
acceleration and nothing settling.  Bullet's profile of the grip steps says where the
time goes (constraint solver against collision detection).
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import json
import statistics
import tempfile
import time
from pathlib import Path

from hydra import compose, initialize_config_dir

from pbtangle.config import MAX_APERTURE_MM, MM, Refinement, build, register, resolve
from pbtangle.experiment import settled_pile, stage, trial_pile
from pbtangle.materials.pile import Pile
from pbtangle.sim.assets import resource_dir


def step_cost(run, material, snapshot, refinement: Refinement | None, steps: int, profile: Path | None = None) -> float:
    """Wall ms per step of the pile (None: the robot alone) rebuilt in a fresh world, at the pile's
    settings or, with ``refinement``, inside ``World.refined`` exactly as a pick's grip runs."""
    with stage(run, material.deformable) as st:
        client, world = st.world.client, st.world
        if snapshot is not None:
            pile = Pile.rebuild(world, st.scene.container, material, snapshot)
            material.command_joints(client, pile.bodies)
        with world.refined(refinement) if refinement is not None else contextlib.nullcontext():
            world.step(20)
            log = None if profile is None else client.startStateLogging(client.STATE_LOGGING_PROFILE_TIMINGS, str(profile))
            start = time.perf_counter()
            world.step(steps)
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


def pile_height(run, material, snapshot) -> float:
    """Height of the pile's top above its floor (m)."""
    with stage(run, material.deformable) as st:
        pile = Pile.rebuild(st.world, st.scene.container, material, snapshot)
        return pile.top_z() - st.scene.container.floor_z


def grip_time(run, height: float) -> dict[str, float]:
    """Simulated seconds of each grip phase the method prescribes, without acceleration."""
    robot, gripper = run.robot, run.gripper
    return {
        "lower": (height + robot.approach_clearance * MM) / robot.lower_speed,
        "close": gripper.full_stroke_time * gripper.aperture / MAX_APERTURE_MM,
        "lift": (height + robot.lift_height * MM) / robot.lift_speed,
        "hold": robot.hold_time,
    }


def preparation_time(run) -> float:
    """Simulated seconds of the rig's preparation that must move every item: vibration, or the box's turn."""
    scene = run.scene
    if scene.reform_box is not None:
        return scene.reform_tip_angle / scene.reform_tip_speed
    return scene.vibration_sim_time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--material", default="staples")
    parser.add_argument("--pile-mass", type=float, default=None, help="g (default: the material's)")
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--cache", type=Path, default=None, help="pile cache (default: a fresh temporary one)")
    parser.add_argument("overrides", nargs="*", help="extra Hydra overrides, e.g. sim.solver_iterations=150")
    args = parser.parse_args()
    register()
    overrides = [f"material={args.material}", *args.overrides]
    if args.material != "staples":
        overrides.insert(0, "scene=herb_area")
    if args.pile_mass is not None:
        overrides.append(f"material.pile_mass={args.pile_mass}")
    with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
        run = resolve(compose(config_name="config", overrides=overrides))
    material = build(run.material)
    cache = args.cache or Path(tempfile.mkdtemp())
    start = time.perf_counter()
    base = None if run.scene.reform_box is not None else settled_pile(run, material, cache)[0]
    snapshot, _ = trial_pile(run, material, base, 0, cache)
    height = pile_height(run, material, snapshot)
    print(
        f"pile: {len(snapshot.masses)} items ({material.pile_mass:g} g of {material.name}), {height / MM:.1f} mm high, "
        f"ready in {time.perf_counter() - start:.0f} s wall"
    )
    sim, grip = run.sim, run.sim.grip_refinement
    cases = {"pile": (snapshot, None), "grip": (snapshot, grip), "robot": (None, grip)}
    cost = {name: [] for name in cases}
    for _ in range(args.repeats):
        for name, (pile, refinement) in cases.items():
            cost[name].append(step_cost(run, material, pile, refinement, args.steps))
    median = {name: statistics.median(values) for name, values in cost.items()}
    labels = {"pile": "pile, pile settings", "grip": "pile, grip settings", "robot": "robot alone, grip settings"}
    for name, values in cost.items():
        print(f"{labels[name]:27s}: median {median[name]:7.3f} ms/step ({', '.join(f'{v:.3f}' for v in values)})")
    print(f"grip / pile step cost {median['grip'] / median['pile']:.2f}; pile / robot alone at grip settings {median['grip'] / median['robot']:.0f} (same run)")

    phases = grip_time(run, height)
    grip_steps = sum(phases.values()) / (sim.time_step / grip.substeps)
    preparing = preparation_time(run) / sim.time_step
    floor = {
        "preparation": preparing * median["pile"] / 1e3,
        "grip, robot's own steps": grip_steps * median["robot"] / 1e3,
        "grip, every item awake": grip_steps * median["grip"] / 1e3,
    }
    print(
        "grip the method prescribes: " + ", ".join(f"{name} {seconds:.2f} s" for name, seconds in phases.items())
        + f" = {grip_steps:.0f} steps of {sim.time_step / grip.substeps * 1e3:g} ms"
    )
    print(f"preparation that moves every item: {preparing:.0f} steps of {sim.time_step * 1e3:g} ms")
    for name, seconds in floor.items():
        print(f"  {name:24s} {seconds:8.1f} s wall")
    least = floor["preparation"] + floor["grip, robot's own steps"]
    print(f"floor of one trial: {least:.1f} s wall, at most {60 / least:.1f} trials per minute per core (target 20)")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "timings.json"
        step_cost(run, material, snapshot, grip, 50, profile=path)
        files = list(Path(folder).glob("timings.json*"))
        shares = profile_shares(files[0], ("processIslands", "performDiscreteCollisionDetection", "updateAabbs"))
    print("Bullet profile of 50 grip steps: " + ", ".join(f"{name} {share:.0%}" for name, share in shares.items()))


if __name__ == "__main__":
    main()
