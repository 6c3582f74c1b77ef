"""Structured-config schemas and the checks that stop a bad run before it starts.

User-facing keys speak the study's units (millimetres, grams, newtons); each schema
offers SI properties that the rest of the code uses.  Hydra composes YAML into these
schemas (type checking), and :func:`resolve` builds the typed objects, whose
``__post_init__`` checks ranges and relations, so that every bad value stops with one
:class:`ConfigError` that names the field.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from hydra.errors import InstantiationException
from hydra.utils import instantiate
from hydra_plugins.hydra_optuna_sweeper.config import TPESamplerConfig
from omegaconf import MISSING, DictConfig, OmegaConf

MAX_APERTURE_MM = 71.12  # Actobotics 637092: 2.8 in (SPEC 2, HARDWARE.md)
MM = 1e-3
G = 1e-3


class ConfigError(ValueError):
    """A configuration value that cannot be simulated; the message names the field."""


def require(condition: bool, field_name: str, message: str) -> None:
    """Raise a :class:`ConfigError` for ``field_name`` unless ``condition`` holds."""
    if not condition:
        raise ConfigError(f"{field_name}: {message}")


@dataclass
class GripperConfig:
    """How the gripper is used in a pick (its geometry lives in the URDF)."""

    aperture: float = 40.0  # mm, opening before the close (w in SPEC 1)
    squeeze_force: float = 13.0  # N, sum over both jaws; HARDWARE.md EST 10-16 N
    full_stroke_time: float = 0.35  # s, open -> closed; HARDWARE.md EST 0.3-0.4 s

    def __post_init__(self) -> None:
        require(
            0.0 < self.aperture <= MAX_APERTURE_MM,
            "gripper.aperture",
            f"{self.aperture} mm is outside (0, {MAX_APERTURE_MM}] mm, the gripper's opening range",
        )
        require(self.squeeze_force > 0.0, "gripper.squeeze_force", f"{self.squeeze_force} N must be positive")
        require(self.full_stroke_time > 0.0, "gripper.full_stroke_time", "must be positive")

    @property
    def aperture_m(self) -> float:
        return self.aperture * MM

    @property
    def plate_speed(self) -> float:
        """m/s of one plate, from the servo's full-stroke time."""
        return 0.5 * MAX_APERTURE_MM * MM / self.full_stroke_time

    @property
    def plate_force(self) -> float:
        """N one plate presses with when stalled: half the squeeze (the jaws share it)."""
        return 0.5 * self.squeeze_force


@dataclass(frozen=True)
class Refinement:
    """Engine settings while the plates squeeze (see conf/sim/default.yaml, grip_*)."""

    substeps: int
    solver_iterations: int
    contact_erp: float
    split_impulse: bool
    erp_ramp: float = 0.0  # s over which the contact ERP rises to ``contact_erp``; 0: at once


@dataclass
class SimConfig:
    """Physics settings; conf/sim/default.yaml says why each was chosen."""

    time_step: float = 1e-3  # s
    solver_iterations: int = 50
    contact_erp: float = 0.2
    contact_breaking_threshold: float = 1e-3  # m
    settle_speed: float = 0.005  # m/s: an item is at rest below this
    settle_max_time: float = 3.0  # s of simulated time before settling gives up
    blowup_speed: float = 5.0  # m/s: any item faster than this means the physics blew up
    grip_substeps: int = 8  # steps per time_step while the plates squeeze
    grip_solver_iterations: int = 100
    grip_contact_erp: float = 0.8
    grip_split_impulse: bool = True  # overlaps are undone without adding speed (no wire thrown out from under a tip)
    grip_erp_ramp: float = 0.0  # s: the grip's contact ERP rises from the pile's rate to grip_contact_erp over this; 0: at once
    grip_refine_descent: bool = True  # the descent into the pile at the grip's steps too; false: at the pile's, refined at the bottom
    rest_margin: float | None = 5.0  # mm beyond the plates' reach where settled rigid items rest until touched; null: none rest
    wake_travel: float = 0.5  # mm: an item moved this far from where it lay wakes the resting items it touches
    wake_check_time: float = 5e-4  # s between checks of the wake rule
    rest_after: float | None = 0.02  # s still, touching nothing that moves, before an awake item rests again; null: never
    wake_force: float | None = 0.02  # N: a resting item pressed harder than this (~25 staple weights) wakes; null: only travel wakes

    def __post_init__(self) -> None:
        require(0.0 < self.time_step <= 0.01, "sim.time_step", f"{self.time_step} s must be in (0, 0.01]")
        require(self.solver_iterations >= 1, "sim.solver_iterations", "must be at least 1")
        require(self.settle_speed > 0.0, "sim.settle_speed", "must be positive")
        require(self.settle_max_time > 0.0, "sim.settle_max_time", "must be positive")
        require(self.grip_substeps >= 1, "sim.grip_substeps", "must be at least 1")
        require(0.0 < self.grip_contact_erp <= 1.0, "sim.grip_contact_erp", "must be in (0, 1]")
        require(self.grip_erp_ramp >= 0.0, "sim.grip_erp_ramp", "must be >= 0 s")
        require(self.rest_margin is None or self.rest_margin >= 0.0, "sim.rest_margin", "must be >= 0 mm, or null")
        require(
            self.grip_refine_descent or self.rest_margin is None, "sim.grip_refine_descent",
            "false needs sim.rest_margin: null (the wake rule counts grip steps, which a descent at the pile's step would check grip_substeps times too seldom)",
        )
        require(self.wake_travel > 0.0, "sim.wake_travel", "must be positive")
        require(self.wake_check_time > 0.0, "sim.wake_check_time", "must be positive")
        require(self.rest_after is None or self.rest_after > 0.0, "sim.rest_after", "must be positive, or null")
        require(self.wake_force is None or self.wake_force > 0.0, "sim.wake_force", "must be positive, or null")

    @property
    def grip_refinement(self) -> Refinement:
        return Refinement(self.grip_substeps, self.grip_solver_iterations, self.grip_contact_erp, self.grip_split_impulse, self.grip_erp_ramp)


SCENE_KINDS = ("box", "open_area")


@dataclass
class SceneConfig:
    """The table, the picking container and the scale (SPEC 2, 5).

    ``kind: box`` (E2-E3): a box of ``box_inner`` on the scale.  ``kind: open_area``
    (E1, E4-E7): a flat, rimless area of ``area`` on the table, and a ``reform_box``
    that re-forms the pile before every trial (SPEC 3: poured in, tipped out).
    """

    name: str = MISSING
    kind: str = "box"  # box | open_area
    table_height: float = 0.75  # m, top surface above the floor
    centre_x: float = 0.65  # m, picking-area centre in front of the robot
    centre_y: float = 0.0
    box_inner: list[float] = field(default_factory=lambda: [128.0, 106.0, 20.0])  # mm, x y z
    box_wall: float = 3.0  # mm
    box_mass: float = 0.25  # kg
    scale_platform: list[float] = field(default_factory=lambda: [180.0, 180.0, 30.0])  # mm
    vibration_time: float = 10.0  # s on the rig (SPEC 2)
    vibration_sim_time: float = 0.3  # s simulated: the time compression, see conf/scene
    vibration_frequency: float = 50.0  # Hz in simulation
    vibration_amplitude: float = 0.3  # mm
    scale_capacity: float = 10000.0  # g
    scale_error: float = 0.0005  # combined error 0.05 %, applied as a gain error
    scale_noise: float = 0.15  # g RMS (HX711 noise floor)
    scale_resolution: float = 0.2  # g
    # open_area only (conf/scene/herb_area.yaml says where each value comes from)
    area: list[float] = field(default_factory=lambda: [300.0, 250.0])  # mm, x y of the open picking area
    area_board: float = 5.0  # mm, thickness of the board that is the area (rimless)
    reform_box: list[float] | None = None  # mm, x y z inside the re-forming box; null for kind: box
    reform_tip_angle: float = 135.0  # deg the box is turned through to empty it
    reform_tip_speed: float = 90.0  # deg/s, a hand turning the box
    reform_hold: float = 1.0  # s at most held tipped, until the box is empty
    reform_clearance: float = 10.0  # mm between the tipped box's lowest point and the area

    def __post_init__(self) -> None:
        require(self.kind in SCENE_KINDS, "scene.kind", f"{self.kind!r} is not one of {SCENE_KINDS}")
        require(len(self.box_inner) == 3 and min(self.box_inner) > 0, "scene.box_inner", "needs three positive sizes (mm)")
        require(self.box_wall > 0, "scene.box_wall", "must be positive")
        if self.kind == "open_area":
            require(len(self.area) == 2 and min(self.area) > 0, "scene.area", f"{list(self.area)} needs two positive sizes (mm)")
            require(self.area_board > 0, "scene.area_board", "must be positive")
            require(self.reform_box is not None, "scene.reform_box", "an open area needs the box that re-forms its pile (x y z, mm)")
            box = list(self.reform_box)
            require(len(box) == 3 and min(box) > 0, "scene.reform_box", f"{box} needs three positive sizes (mm)")
            require(
                box[0] + 2 * self.box_wall <= self.area[0] and box[1] + 2 * self.box_wall <= self.area[1],
                "scene.reform_box",
                f"{box[0]:g} x {box[1]:g} mm (walls {self.box_wall:g} mm) is larger than the {self.area[0]:g} x {self.area[1]:g} mm area it empties onto",
            )
            require(90.0 < self.reform_tip_angle <= 180.0, "scene.reform_tip_angle", f"{self.reform_tip_angle} deg must be in (90, 180] to empty the box")
            require(self.reform_tip_speed > 0, "scene.reform_tip_speed", "must be positive")
            require(self.reform_hold >= 0, "scene.reform_hold", "must not be negative")
            require(self.reform_clearance >= 0, "scene.reform_clearance", "must not be negative")
        else:
            require(self.reform_box is None, "scene.reform_box", "only an open_area scene re-forms its pile from a box; use null")
        require(self.vibration_sim_time >= 0, "scene.vibration_sim_time", "must not be negative")
        require(self.vibration_frequency > 0, "scene.vibration_frequency", "must be positive")


@dataclass
class RobotConfig:
    """Where the arm stands and how fast it moves (SPEC 4.1)."""

    name: str = MISSING
    base: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # m, pedestal on the floor
    neutral: list[float] = field(default_factory=lambda: [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, 3.3161])
    approach_clearance: float = 3.0  # mm above the highest item before lowering
    approach_above_material: bool = False  # true: the free-space approach ends approach_clearance above what lies under the gripper
    lower_speed: float = 0.02  # m/s
    lift_speed: float = 0.2  # m/s
    max_acceleration: float = 1.0  # m/s^2 of the tool along a straight-line move
    lift_height: float = 40.0  # mm above the pile top: where the scale is read
    tip_clearance: float = 0.1  # mm between plate tips and the container floor at insertion
    press_limit: float = 3.0  # N: the most the sprung mount presses the plates down; beyond it the mount gives
    hold_time: float = 0.1  # s held still at the lift height before the reading

    def __post_init__(self) -> None:
        require(len(self.base) == 3, "robot.base", "needs x, y, z")
        require(len(self.neutral) == 7, "robot.neutral", "needs 7 joint angles")
        require(self.lower_speed > 0 and self.lift_speed > 0, "robot.lower_speed", "speeds must be positive")
        require(self.max_acceleration > 0, "robot.max_acceleration", f"{self.max_acceleration} m/s^2 must be positive")
        require(self.lift_height > 0, "robot.lift_height", "must be positive")
        require(self.press_limit > 0, "robot.press_limit", f"{self.press_limit} N must be positive")


@dataclass
class SkillConfig:
    """Mass-constrained picking (SPEC 4.6): which model turns a target mass into an aperture."""

    kind: str = "linear"  # linear (the study's least-squares line) | monotone (isotonic, SPEC 7)
    model: str | None = None  # a saved model (JSON) to apply; needed when target_mass is set

    def __post_init__(self) -> None:
        require(self.kind in ("linear", "monotone"), "skill.kind", f"'{self.kind}' is not one of linear, monotone")


@dataclass
class RunConfig:
    """The whole resolved run; materials and strategies stay ``_target_`` nodes."""

    trials: int = 5
    seed: int = 0
    pile_cache: str | None = "runs/piles"  # settled piles kept by what shapes them; null: always pour
    gripper: GripperConfig = field(default_factory=GripperConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    scene: SceneConfig = field(default_factory=SceneConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    material: Any = MISSING
    strategy: Any = MISSING
    camera: Any = MISSING
    experiment: Any = None
    save_maps: bool = False  # PNGs of the depth image and the GI / entanglement maps for every trial
    trials_scale: float = 1.0  # presets multiply their trial counts by this (${scaled:60} in a preset)
    paired: bool = True  # trial i of every condition starts from the same pile; false: each condition its own
    target_mass: float | None = None  # g: pick this much; the aperture comes from the skill model
    skill: SkillConfig = field(default_factory=SkillConfig)
    models_dir: str = "runs/models"  # where experiments save fitted picking models (E6) for others (E7)
    sweep_limit: int | None = None  # suites: keep this many values of each sweep axis but strategy and material (smoke)

    def __post_init__(self) -> None:
        require(self.trials >= 1, "trials", f"{self.trials} must be at least 1")
        require(self.seed >= 0, "seed", f"{self.seed} must not be negative")
        require(self.trials_scale > 0.0, "trials_scale", f"{self.trials_scale} must be positive")
        require(self.sweep_limit is None or self.sweep_limit >= 1, "sweep_limit", f"{self.sweep_limit} must be at least 1")
        require(self.target_mass is None or self.target_mass > 0.0, "target_mass", f"{self.target_mass} g must be positive")
        require(
            self.target_mass is None or self.skill.model is not None,
            "skill.model",
            "a target_mass needs a fitted picking model (run the training experiment first, e.g. experiment=e6_mass_skill)",
        )


SCHEMA_NAME = "run_schema"


def scaled_trials(count: int, *, _root_: DictConfig) -> int:
    """A preset's trial count times ``trials_scale``, never below one trial."""
    return max(1, round(count * _root_.trials_scale))


SQLITE = "sqlite:///"
STUDY_SEED_SPAN = 1_000_000  # names' offsets; wide, so two studies' seeds rarely come within a study's length


def continued_seed(seed: int, storage: str | None, study_name: str) -> int:
    """An Optuna sampler's seed: ``seed``, offset by the study's name and by the evaluations it holds.

    TPE seeds its start-up draws afresh in every run, so a search continued from a
    database with the preset's seed would repeat its first run's parameters; offsetting
    by the study's length draws fresh ones.  Two studies of the same length would still
    draw the same values for the parameters they share (the 10 s staple search replayed
    three of the earlier search's draws), so the name offsets it too.  Reproducible from
    the name and the database.
    """
    seed += int(hashlib.sha256(study_name.encode()).hexdigest(), 16) % STUDY_SEED_SPAN
    if not storage:
        return seed
    import optuna  # only calibration searches need it

    if storage.startswith(SQLITE):  # its folder may not exist yet, as runs/ on a fresh clone
        Path(storage.removeprefix(SQLITE)).parent.mkdir(parents=True, exist_ok=True)
    try:
        study = optuna.load_study(study_name=study_name, storage=storage)
    except KeyError:  # a new study in this database
        return seed
    return seed + len(study.trials)


NAME_MAX = 255  # bytes in one file name on Linux and macOS file systems
DIGEST_CHARS = 12


def sweep_subdir(number: int, overrides: str) -> str:
    """A sweep job's directory name: its number and its overrides, as Hydra's default names it.

    A sweep that fixes many parameters on the command line (a calibrated parameter set,
    say) makes a longer name than a file system allows, and Hydra stops with "File name
    too long".  Such a name keeps its first part and ends with a digest of the whole,
    so that two jobs never share a directory.
    """
    name = f"{number}_{overrides}"
    if len(name.encode()) <= NAME_MAX:
        return name
    digest = hashlib.sha1(overrides.encode()).hexdigest()[:DIGEST_CHARS]
    head = name.encode()[: NAME_MAX - DIGEST_CHARS - 1].decode(errors="ignore")
    return f"{head}_{digest}"


RESOLVERS = {"scaled": scaled_trials, "continued_seed": continued_seed, "sweep_subdir": sweep_subdir}


@dataclass
class ParallelTPESamplerConfig(TPESamplerConfig):
    """TPE for evaluations that run side by side (``hydra/sweeper/sampler=tpe_parallel``).

    An evaluation still running counts as a bad one (Optuna's constant liar), so the next
    draw, in the same batch or in another process on the same study, moves away from it.
    Without it, two evaluations started 95 s apart drew within 4 % of each range.
    """

    constant_liar: bool = True


def register() -> None:
    """Put the run schema in Hydra's ConfigStore; conf/config.yaml builds on it, so every
    YAML value is type-checked (and unknown keys refused) as Hydra composes."""
    ConfigStore.instance().store(name=SCHEMA_NAME, node=RunConfig)
    ConfigStore.instance().store(group="hydra/sweeper/sampler", name="tpe_parallel", node=ParallelTPESamplerConfig)
    for name, resolver in RESOLVERS.items():
        if not OmegaConf.has_resolver(name):
            OmegaConf.register_new_resolver(name, resolver)


def build(node: Any) -> Any:
    """Instantiate a ``_target_`` node (a material, a strategy), keeping a :class:`ConfigError` as it is.

    Hydra wraps errors raised inside a target's constructor; the user should see the
    one-line message naming the field, not the wrapper.
    """
    try:
        return instantiate(node)
    except InstantiationException as error:
        cause = error.__cause__
        if isinstance(cause, ConfigError):
            raise cause from None
        raise


def resolve(cfg: DictConfig) -> RunConfig:
    """Typed, range-checked run config; raises :class:`ConfigError` naming the bad field."""
    run = OmegaConf.to_object(cfg)
    if not isinstance(run, RunConfig):
        raise ConfigError(f"the config was not composed on the {SCHEMA_NAME!r} schema")
    return run
