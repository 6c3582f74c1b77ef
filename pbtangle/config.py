"""Structured-config schemas and the checks that stop a bad run before it starts.

User-facing keys speak the study's units (millimetres, grams, newtons); each schema
offers SI properties that the rest of the code uses.  Hydra composes YAML into these
schemas (type checking), and :func:`resolve` builds the typed objects, whose
``__post_init__`` checks ranges and relations, so that every bad value stops with one
:class:`ConfigError` that names the field.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from hydra.errors import InstantiationException
from hydra.utils import instantiate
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


@dataclass(frozen=True)
class Refinement:
    """Engine settings while the plates squeeze (see conf/sim/default.yaml, grip_*)."""

    substeps: int
    solver_iterations: int
    contact_erp: float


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

    def __post_init__(self) -> None:
        require(0.0 < self.time_step <= 0.01, "sim.time_step", f"{self.time_step} s must be in (0, 0.01]")
        require(self.solver_iterations >= 1, "sim.solver_iterations", "must be at least 1")
        require(self.settle_speed > 0.0, "sim.settle_speed", "must be positive")
        require(self.settle_max_time > 0.0, "sim.settle_max_time", "must be positive")
        require(self.grip_substeps >= 1, "sim.grip_substeps", "must be at least 1")
        require(0.0 < self.grip_contact_erp <= 1.0, "sim.grip_contact_erp", "must be in (0, 1]")

    @property
    def grip_refinement(self) -> Refinement:
        return Refinement(self.grip_substeps, self.grip_solver_iterations, self.grip_contact_erp)


@dataclass
class SceneConfig:
    """The table, the picking container and the scale (SPEC 2, 5)."""

    name: str = MISSING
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

    def __post_init__(self) -> None:
        require(len(self.box_inner) == 3 and min(self.box_inner) > 0, "scene.box_inner", "needs three positive sizes (mm)")
        require(self.box_wall > 0, "scene.box_wall", "must be positive")
        require(self.vibration_sim_time >= 0, "scene.vibration_sim_time", "must not be negative")
        require(self.vibration_frequency > 0, "scene.vibration_frequency", "must be positive")


@dataclass
class RobotConfig:
    """Where the arm stands and how fast it moves (SPEC 4.1)."""

    name: str = MISSING
    base: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # m, pedestal on the floor
    neutral: list[float] = field(default_factory=lambda: [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, 3.3161])
    approach_clearance: float = 3.0  # mm above the highest item before lowering
    lower_speed: float = 0.05  # m/s
    lift_speed: float = 0.2  # m/s
    lift_height: float = 40.0  # mm above the pile top: where the scale is read
    tip_clearance: float = 0.5  # mm between plate tips and the container floor at insertion
    insertion_force: float = 10.0  # N of resistance that halts the guarded descent into the pile
    backoff: float = 0.5  # mm the tool retracts after a halted descent, to free what the tips pressed
    hold_time: float = 0.1  # s held still at the lift height before the reading

    def __post_init__(self) -> None:
        require(len(self.base) == 3, "robot.base", "needs x, y, z")
        require(len(self.neutral) == 7, "robot.neutral", "needs 7 joint angles")
        require(self.lower_speed > 0 and self.lift_speed > 0, "robot.lower_speed", "speeds must be positive")
        require(self.lift_height > 0, "robot.lift_height", "must be positive")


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

    def __post_init__(self) -> None:
        require(self.trials >= 1, "trials", f"{self.trials} must be at least 1")
        require(self.seed >= 0, "seed", f"{self.seed} must not be negative")


SCHEMA_NAME = "run_schema"


def register() -> None:
    """Put the run schema in Hydra's ConfigStore; conf/config.yaml builds on it, so every
    YAML value is type-checked (and unknown keys refused) as Hydra composes."""
    ConfigStore.instance().store(name=SCHEMA_NAME, node=RunConfig)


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
