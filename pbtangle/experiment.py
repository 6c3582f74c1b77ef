"""The trial loop: seeds, worlds, progress, results written the moment they exist.

Each trial's pile is prepared as the rig prepares it -- the job's settled staple pile
re-packed by a vibration drawn from the trial's seed, or a herb pile tipped fresh out of
the re-forming box -- and kept as a snapshot; the trial rebuilds it in a fresh physics
world (see :meth:`Pile.rebuild`), looks, plans, picks and measures.  Trials are therefore
independent of their order: the same config and seed give the same rows, an interrupted
run resumes where it stopped, and with ``paired=true`` every condition of a sweep meets
the very same piles.
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import hashlib
import json
import os
import subprocess
import time
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from tqdm import tqdm

import pbtangle
from pbtangle.config import MM, ConfigError, RunConfig, build, resolve
from pbtangle.materials.pile import Pile, PileSnapshot, pour, reform
from pbtangle.scale import ScaleModel
from pbtangle.sim.camera import CameraSpec, OverheadCamera
from pbtangle.sim.client import physics_client
from pbtangle.sim.robot import Robot
from pbtangle.sim.scene import Container, Scene, build_scene, container_for, reform_geometry
from pbtangle.sim.world import World
from pbtangle.skill import SkillError, load_model
from pbtangle.strategies import PickContext
from pbtangle.trial import TrialRecord, run_pick

TRIALS_FILE = "trials.csv"
RUN_FILE = "run.json"
SNAPSHOT_FORMAT = 7  # bump when PileSnapshot or the way piles form changes (7: wedged items released), so old caches are not read
PICK_ONLY_SETTINGS = (
    "grip_substeps", "grip_solver_iterations", "grip_contact_erp", "grip_split_impulse", "grip_erp_ramp",
    "grip_refine_descent", "rest_margin", "wake_travel", "wake_check_time", "rest_after", "wake_force")
PICK_ONLY_MATERIAL = ("plate_friction", "squash_stiffness", "squash_damping")  # how items meet the plates: no plate touches a forming pile


@dataclass
class Stage:
    """One trial's world: the physics, the static scene, the robot and the pile."""

    world: World
    scene: Scene
    robot: Robot


@contextlib.contextmanager
def stage(run: RunConfig, deformable: bool = False) -> Iterator[Stage]:
    """A fresh world with the scene and the robot (parked high above it); ``deformable`` as the material needs."""
    with physics_client(run.sim, deformable) as client:
        world = World(client, run.sim)
        scene = build_scene(client, run.scene)
        robot = Robot(world, run.robot, run.gripper)
        centre = scene.container.centre
        robot.move_above(centre[0], centre[1], centre[2] + 0.25, 0.0, robot.plates.max_aperture)
        yield Stage(world, scene, robot)


def check_fits(material, container: Container) -> None:
    """Stop before any physics when the pile cannot fit its container."""
    need, have = material.bulk_volume(), container.volume
    if need > have:
        raise ConfigError(
            f"material.pile_mass: {material.pile_mass} g of {material.name} needs about {need * 1e6:.0f} cm^3 "
            f"loose, but the container holds {have * 1e6:.0f} cm^3"
        )


def pile_key(run: RunConfig) -> str:
    """Name of a pile in the cache: everything that shapes it, and nothing else.

    Numbers count by value: ``material.pile_mass=60`` and ``=60.0`` name the same pile
    (the material config is not typed before it is built).
    """
    shaping = {
        "format": SNAPSHOT_FORMAT,
        "material": {k: v for k, v in run.material.items() if k not in PICK_ONLY_MATERIAL},
        "scene": asdict(run.scene),
        "sim": {k: v for k, v in asdict(run.sim).items() if k not in PICK_ONLY_SETTINGS},
        "seed": run.seed,
    }
    return hashlib.sha256(json.dumps(by_value(shaping), sort_keys=True, default=str).encode()).hexdigest()[:16]


def by_value(value):
    """``value`` with every int (but not bool) as a float, in nested dicts and lists."""
    if isinstance(value, bool):
        return value
    if isinstance(value, int):
        return float(value)
    if isinstance(value, dict):
        return {key: by_value(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [by_value(item) for item in value]
    return value


def settled_pile(run: RunConfig, material, cache: Path | None) -> tuple[PileSnapshot, float]:
    """The job's poured, settled pile (from the cache when one exists) and the wall time it took."""
    path = None if cache is None else cache / f"{material.name}-{pile_key(run)}.npz"
    if path is not None and path.exists():
        return PileSnapshot.load(path), 0.0
    start = time.perf_counter()
    with stage(run, material.deformable) as st:
        pile = pour(st.world, st.scene.container, material, run.sim, np.random.default_rng([run.seed, 0]))
        snapshot = pile.snapshot()
    if path is not None:
        snapshot.save(path)
    return snapshot, time.perf_counter() - start


CODE_VERSION_VARIABLE = "PBTANGLE_CODE_VERSION"


def code_version() -> str:
    """The git commit of the source (with +dirty), or the package version outside a checkout.

    ``PBTANGLE_CODE_VERSION`` in the environment names it instead: a run from a copy
    without git (``git archive``, a cluster's staged code) then still records its commit.
    """
    if os.environ.get(CODE_VERSION_VARIABLE):
        return os.environ[CODE_VERSION_VARIABLE]
    root = Path(pbtangle.__file__).resolve().parent.parent
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "describe", "--always", "--dirty=+dirty"], capture_output=True, text=True, timeout=5
        )
    except (OSError, subprocess.SubprocessError):
        return pbtangle.__version__
    return commit.stdout.strip() if commit.returncode == 0 and commit.stdout.strip() else pbtangle.__version__


def finished_trials(path: Path) -> set[int]:
    """Trial numbers already in a results file (an interrupted run resumes after them).

    A job killed before its first row leaves an empty file: it holds no trial.
    """
    if not path.exists() or path.stat().st_size == 0:
        return set()
    return set(pd.read_csv(path, usecols=["trial"])["trial"].astype(int))


def append_row(path: Path, row: dict) -> None:
    """Append one finished trial and flush it to disk at once.

    A file begun by a version of pbtangle with other columns is rewritten once with both
    versions' columns (the cells neither wrote stay empty), so a resumed run stays one table.
    """
    header = []
    if path.exists():
        with path.open(newline="") as handle:
            header = next(csv.reader(handle), [])
    if header and not set(row) <= set(header):
        pd.concat([pd.read_csv(path), pd.DataFrame([row])], ignore_index=True).to_csv(path, index=False)
        return
    with path.open("a", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=header or list(row))
        if not header:
            writer.writeheader()
        writer.writerow(row)
        handle.flush()


def run_trials(cfg, output_dir: Path, experiment: str = "default", progress: bool = True) -> pd.DataFrame:
    """Run every trial of one job into ``output_dir``; returns the job's rows."""
    run = resolve(cfg)
    material = build(run.material)
    strategy = build(run.strategy)
    camera = build(run.camera)
    output_dir.mkdir(parents=True, exist_ok=True)
    results = output_dir / TRIALS_FILE
    cache = None if run.pile_cache is None else Path(run.pile_cache)
    started = time.perf_counter()

    open_area = run.scene.kind == "open_area"
    check_fits(material, reform_geometry(run.scene)[1] if open_area else container_for(run.scene))
    job_aperture(run)  # a missing or refused skill model stops here, before any physics
    snapshot, pile_wall = (None, 0.0) if open_area else settled_pile(run, material, cache)
    version = code_version()
    meta = {
        "config": OmegaConf.to_container(cfg, resolve=True),
        "seed": run.seed,
        "code_version": version,
        "pile_formation_wall_s": pile_wall,
        "pile_items": material.item_count() if open_area else int(len(snapshot.masses)),
    }
    (output_dir / RUN_FILE).write_text(json.dumps(meta, indent=2, default=str))  # there even if interrupted
    done = finished_trials(results)
    todo = [i for i in range(run.trials) if i not in done]
    for trial in tqdm(todo, desc=f"{strategy.name} {material.name}", unit="pick", disable=not progress):
        maps = output_dir / "maps" / f"trial{trial:04d}" if run.save_maps else None
        record = one_trial(run, material, strategy, camera, snapshot, trial, experiment, maps, cache)
        append_row(results, record.as_row() | {"code_version": version})
    meta["total_wall_s"] = time.perf_counter() - started
    (output_dir / RUN_FILE).write_text(json.dumps(meta, indent=2, default=str))
    return pd.read_csv(results)


def job_aperture(run: RunConfig) -> float:
    """The opening w (mm) of this job: the configured one, or the skill model's choice for the target mass."""
    if run.target_mass is None:
        return run.gripper.aperture
    try:
        choice = load_model(run.skill.model).aperture_for(run.target_mass)
    except SkillError as error:
        raise ConfigError(f"skill.model: {error}") from None
    return choice.aperture_mm


def trial_seed(run: RunConfig, trial: int) -> list[int]:
    """Seed of trial ``trial``'s re-packing and random choices.

    Paired (the default), it depends on the seed and the trial number only, so trial i of
    every condition meets the same pile; unpaired, each condition (strategy, gripper,
    target) draws its own, like separate sessions on the rig.
    """
    if run.paired:
        return [run.seed, 1, trial]
    condition = json.dumps([run.strategy, asdict(run.gripper), run.target_mass], sort_keys=True, default=str)
    return [run.seed, 1, trial, int(hashlib.sha256(condition.encode()).hexdigest()[:8], 16)]


def prepare_pile(st: Stage, run: RunConfig, material, base: PileSnapshot | None, rng: np.random.Generator) -> Pile:
    """A trial's pile in ``st``'s world, prepared as the rig does: re-formed on an open area, or ``base`` vibrated in the box."""
    if st.scene.reform is not None:
        return reform(st.world, st.scene, material, run.sim, rng)
    pile = Pile.rebuild(st.world, st.scene.container, material, base)
    pile.vibrate(run.scene, run.sim, rng)
    pile.free_jams(run.sim, material)
    return pile


def trial_pile_path(run: RunConfig, material, trial: int, cache: Path | None) -> Path | None:
    """Where the pile cache keeps trial ``trial``'s prepared pile (None without a cache)."""
    seed = trial_seed(run, trial)
    return None if cache is None else cache / f"{material.name}-{pile_key(run)}-trial-{'-'.join(map(str, seed))}.npz"


def trial_pile(run: RunConfig, material, base: PileSnapshot | None, trial: int, cache: Path | None) -> tuple[PileSnapshot, float]:
    """Trial ``trial``'s pile as the rig prepares it (from the cache when it exists), and the physics wall time it took.

    In the staple box the job's settled pile is re-packed by this trial's vibration; on
    the open area a fresh pile is poured into the re-forming box and tipped out.  The
    result depends on the trial's seed only (paired) or on the condition too, so the
    conditions of a paired experiment form each trial's pile once and share it.
    """
    path = trial_pile_path(run, material, trial, cache)
    if path is not None and path.exists():
        return PileSnapshot.load(path), 0.0
    with stage(run, material.deformable) as st:
        pile = prepare_pile(st, run, material, base, np.random.default_rng([*trial_seed(run, trial), 0]))
        snapshot, physics = pile.snapshot(), st.world.physics_wall
    if path is not None:
        snapshot.save(path)
    return snapshot, physics


def one_trial(
    run: RunConfig,
    material,
    strategy,
    camera: CameraSpec,
    base: PileSnapshot | None,
    trial: int,
    experiment: str,
    maps: Path | None = None,
    cache: Path | None = None,
) -> TrialRecord:
    """Trial ``trial``: prepare its pile (see :func:`trial_pile`), look, plan, pick, measure."""
    started = time.perf_counter()
    snapshot, preparing = trial_pile(run, material, base, trial, cache)
    rng = np.random.default_rng([*trial_seed(run, trial), 1])
    aperture_mm = job_aperture(run)
    with stage(run, material.deformable) as st:
        pile = Pile.rebuild(st.world, st.scene.container, material, snapshot)
        container = st.scene.container
        context = PickContext(
            area_centre=(float(container.centre[0]), float(container.centre[1])),
            area_size=(float(container.inner[0]), float(container.inner[1])),
            aperture=aperture_mm * MM,
            max_aperture=st.robot.plates.max_aperture,
            rng=rng,
        )
        observation = None
        if strategy.needs_observation:
            area = (float(container.inner[0]), float(container.inner[1]))
            observation = OverheadCamera(st.world.client, camera, container.centre, area).render(rng)
        plan = strategy.plan(observation, context)
        if maps is not None and observation is not None:
            maps.parent.mkdir(parents=True, exist_ok=True)
            strategy.save_debug_maps(observation, maps)
        scale = ScaleModel.from_scene(run.scene, np.random.default_rng([run.seed, 2]))
        record = run_pick(
            run,
            st.robot,
            pile,
            plan,
            scale,
            rng,
            experiment=experiment,
            trial=trial,
            seed=run.seed,
            material=material,
            strategy_name=strategy.name,
            discard_empty=material.discard_empty,
            target_mass_g=run.target_mass,
        )
        physics = preparing + st.world.physics_wall
    return dataclasses.replace(record, trial_wall_s=time.perf_counter() - started, trial_physics_s=physics)


def summary(frame: pd.DataFrame) -> str:
    """The study's headline: picked mass mean +- s.d. over the valid, kept trials, and what became of the others."""
    valid = frame["valid"].astype(bool)
    discarded = valid & frame["discarded"].astype(bool)
    kept = frame[valid & ~discarded]
    others = f"{int((~valid).sum())} invalid, {int(discarded.sum())} discarded (lifted nothing, SPEC 3) of {len(frame)}"
    penetration = f"worst plate penetration {frame['max_penetration_mm'].max():.3f} mm"
    if kept.empty:
        return f"no kept trials: {others}; {penetration}"
    mass = kept["picked_mass_g"]
    sd = mass.std(ddof=1) if len(mass) > 1 else float("nan")
    return f"picked mass {mass.mean():.3f} +- {sd:.3f} g over {len(kept)} kept trials ({others}); {penetration}"
