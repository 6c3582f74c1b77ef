"""Picking strategies: an observation of the pile in, a :class:`PickPlan` out.

Strategies are pure: they never see the simulator, only what the rig's robot would
know (the picking area, the commanded aperture, the camera's observation), so the same
code could drive a real arm.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import cv2
import numpy as np

from pbtangle.config import MM, require
from pbtangle.perception.debug_maps import save_debug_maps
from pbtangle.perception.graspability import (
    GraspabilityParams,
    GraspResult,
    GripperFootprint,
    evaluate_graspability,
    gripper_masks,
)
from pbtangle.perception.observation import Observation

FALLBACK_YAW = math.radians(90.0)  # FP's yaw (SPEC 4.1), used where GI finds no pose
# The container's inner walls are seen edge-on: their pixels land on the area's edge,
# give or take the depth noise (~0.1 mm there), and must not count as pile.
EDGE_TOLERANCE = 1.0 * MM


@dataclass(frozen=True)
class PickPlan:
    """Where and how to pick: the study's delta = (r_x, r_y, r_theta, w) plus the spread."""

    x: float  # m, world frame
    y: float  # m
    yaw: float  # rad: direction along which the plates open
    aperture: float  # m, before closing
    spread_direction: float | None = None  # rad: line the plates open along before closing
    spread_width: float | None = None  # m: aperture reached by the spread
    note: str = ""  # why the plan departs from its method (a fallback), "" when it does not

    def as_row(self) -> dict[str, float | str | None]:
        row = asdict(self)
        return {
            "x": row["x"],
            "y": row["y"],
            "yaw_deg": math.degrees(row["yaw"]),
            "spread_direction_deg": None if self.spread_direction is None else math.degrees(self.spread_direction),
            "spread_width_mm": None if self.spread_width is None else self.spread_width / MM,
            "plan_note": self.note,
        }


@dataclass(frozen=True)
class PickContext:
    """What a strategy may know besides the image: the area and the commanded aperture."""

    area_centre: tuple[float, float]  # m
    area_size: tuple[float, float]  # m, x and y extent of the pile's area
    aperture: float  # m
    max_aperture: float  # m
    rng: np.random.Generator


@dataclass
class FixedPoint:
    """SPEC 4.1: the centre of the pile, plates opening at yaw 90 degrees."""

    name: str = "fp"
    yaw_deg: float = 90.0
    needs_observation: bool = False

    def plan(self, observation, context: PickContext) -> PickPlan:
        x, y = context.area_centre
        return PickPlan(x=x, y=y, yaw=math.radians(self.yaw_deg), aperture=context.aperture)


@dataclass
class _Plates:
    """The plates seen from above, mm: urdf/actobotics_gripper.urdf makes them 3 × 25 × 40 mm boxes."""

    plate_width: float = 25.0  # mm, along each plate (across the opening)
    plate_thickness: float = 3.0  # mm, along the opening

    def __post_init__(self) -> None:
        require(self.plate_width > 0.0 and self.plate_thickness > 0.0, "strategy.plate_width", "plate sizes must be positive")

    def footprint(self, aperture: float) -> GripperFootprint:
        return GripperFootprint(aperture=aperture, plate_width=self.plate_width * MM, plate_thickness=self.plate_thickness * MM)


@dataclass
class RandomPoint(_Plates):
    """SPEC 4.2: FP at a point drawn uniformly over the area where both plates fit.

    The area shrinks on each side by the plates' reach from the tool axis along that
    axis (at this yaw and the commanded aperture) plus ``wall_clearance``, so that a
    random pick never lands a plate on the container's wall.
    """

    name: str = "random"
    yaw_deg: float = 90.0
    wall_clearance: float = 2.0  # mm left between a plate and the area's edge
    needs_observation: bool = False

    def __post_init__(self) -> None:
        super().__post_init__()
        require(self.wall_clearance >= 0.0, "strategy.wall_clearance", "must not be negative")

    def plan(self, observation, context: PickContext) -> PickPlan:
        yaw = math.radians(self.yaw_deg)
        along = 0.5 * context.aperture + self.plate_thickness * MM  # plate's outer face from the axis
        across = 0.5 * self.plate_width * MM
        cos, sin = abs(math.cos(yaw)), abs(math.sin(yaw))
        reach = np.array([along * cos + across * sin, along * sin + across * cos]) + self.wall_clearance * MM
        half = 0.5 * np.asarray(context.area_size) - reach
        if np.any(half < 0.0):
            raise ValueError(f"the plates ({2 * reach[0] / MM:.1f} × {2 * reach[1] / MM:.1f} mm) do not fit in the area")
        x, y = np.asarray(context.area_centre) + context.rng.uniform(-half, half)
        return PickPlan(x=float(x), y=float(y), yaw=yaw, aperture=context.aperture)


@dataclass
class _GraspabilityStrategy(_Plates):
    """GI (SPEC 4.3) on the observed pile: the pick point shared by gi, random_spread and snp.

    Levels are set relative to the observed surface, since a pile's height changes
    from pick to pick. The "highest point" is the ``robust_percentile`` % shallowest
    depth inside the area, so stray pixels (stereo noise, a lone spike) cannot define
    it; the "floor" is the ``robust_percentile`` % deepest, the floor itself where it
    shows and the deepest gap where the pile hides it (deeper the camera sees nothing).

    * O_c' (collision): surface above the insertion level, ``collision_band`` mm below
      the highest point, but at least ``floor_clearance`` mm above the floor so that
      the floor and its noise never count as collision; in a shallow pile the plates
      then reach the floor, as in the study's three-block illustration.
    * O_c (top of the target): surface within ``contact_band`` mm of the highest point
      and above the insertion level (the plates close on nothing deeper).

    Pixels outside the area count as collision (and never as target), so the plates
    stay inside the box. When GI finds no pose the plan falls back to the area centre
    at FP's yaw and says so in its note. ``last_result`` keeps the latest evaluation,
    with the entanglement map G' and its peak v recomputed over the pile's material
    only (the area's outside would otherwise always be the densest "entanglement").
    """

    contact_band: float = 1.0  # mm
    collision_band: float = 2.0  # mm
    floor_clearance: float = 0.5  # mm
    robust_percentile: float = 1.0  # %
    n_yaws: int = 18
    sigma: float = 4.0  # mm, Gaussian X
    needs_observation: bool = True
    last_result: GraspResult | None = field(default=None, init=False, repr=False, compare=False)
    _last_footprint: tuple[GripperFootprint, float] | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        super().__post_init__()
        require(self.contact_band > 0.0, "strategy.contact_band", "must be positive")
        require(self.collision_band >= self.contact_band, "strategy.collision_band", "must be at least contact_band")
        require(self.floor_clearance >= 0.0, "strategy.floor_clearance", "must not be negative")
        require(0.0 <= self.robust_percentile < 50.0, "strategy.robust_percentile", "must lie in [0, 50) %")
        require(self.n_yaws >= 1 and self.sigma > 0.0, "strategy.n_yaws", "need n_yaws >= 1 and sigma > 0")

    def _evaluate(self, observation: Observation, context: PickContext) -> GraspResult:
        """GI on the area's pixels at the levels above; kept as ``last_result``."""
        rows, cols = np.indices(observation.shape)
        seen_xy = observation.pixel_to_world(cols, rows)[..., :2]
        half_area = 0.5 * np.asarray(context.area_size) - EDGE_TOLERANCE
        in_area = np.all(np.abs(seen_xy - context.area_centre) < half_area, axis=-1)
        if not in_area.any():
            raise ValueError("the picking area is not in the camera's view")
        low = self.robust_percentile
        top, floor = map(float, np.percentile(observation.depth[in_area], [low, 100.0 - low]))
        # float32 like the depth image, so that the outside pixels set to it compare equal.
        insertion_depth = float(np.float32(min(top + self.collision_band * MM, floor - self.floor_clearance * MM)))
        contact_depth = min(top + self.contact_band * MM, insertion_depth)
        depth = np.where(in_area, observation.depth, np.float32(insertion_depth))
        gripper = self.footprint(context.aperture)
        pixel_size = float(observation.pixel_size_at(top))  # largest footprint in pixels: errs towards collision
        params = GraspabilityParams(n_yaws=self.n_yaws, sigma=self.sigma * MM)
        result = evaluate_graspability(depth, pixel_size, gripper, contact_depth, insertion_depth, params)
        if result.found:
            result = self._with_material_entanglement(result, in_area, gripper, pixel_size, params)
        self.last_result, self._last_footprint = result, (gripper, pixel_size)
        return result

    def _gi_plan(self, observation: Observation, context: PickContext) -> PickPlan:
        """The GI pick u in the world, or the area centre with a note when there is none."""
        result = self._evaluate(observation, context)
        if not result.found:
            x, y = context.area_centre
            note = f"GI fell back to the area centre: {result.reason}"
            return PickPlan(x=x, y=y, yaw=FALLBACK_YAW, aperture=context.aperture, note=note)
        x, y, _ = observation.pixel_to_world(*result.pixel)
        yaw = float(observation.image_angle_to_world_yaw(result.yaw)) % math.pi  # the plates are symmetric
        return PickPlan(x=float(x), y=float(y), yaw=yaw, aperture=context.aperture)

    @staticmethod
    def _with_material_entanglement(
        result: GraspResult, in_area: np.ndarray, gripper: GripperFootprint, pixel_size: float, params: GraspabilityParams
    ) -> GraspResult:
        """G' = W_c' ⊛ X and v (SPEC 4.4) over the collision region inside the area only."""
        _, plates = gripper_masks(gripper, result.yaw, pixel_size)
        material = (result.collision_region & in_area).astype(np.float32)
        counts = np.rint(cv2.filter2D(material, -1, plates, borderType=cv2.BORDER_CONSTANT))
        sigma_px = params.sigma / pixel_size
        side = 2 * math.ceil(3.0 * sigma_px) + 1
        entanglement = cv2.GaussianBlur(counts, (side, side), sigma_px, borderType=cv2.BORDER_CONSTANT)
        candidates = (counts > 0.0) & in_area
        if not candidates.any():
            return replace(result, entanglement=entanglement, entanglement_pixel=None, line_angle=None)
        row, col = np.unravel_index(int(np.argmax(np.where(candidates, entanglement, -np.inf))), counts.shape)
        u_col, u_row = result.pixel
        return replace(
            result,
            entanglement=entanglement,
            entanglement_pixel=(int(col), int(row)),
            line_angle=math.atan2(row - u_row, col - u_col),
        )

    def save_debug_maps(self, observation: Observation, path_prefix: str | Path) -> list[Path]:
        """Pictures of the latest evaluation (see :func:`pbtangle.perception.debug_maps.save_debug_maps`)."""
        if self.last_result is None:
            raise RuntimeError("no evaluation yet: call plan() first")
        gripper, pixel_size = self._last_footprint
        return save_debug_maps(self.last_result, observation, path_prefix, gripper, pixel_size)


@dataclass
class GraspabilityPick(_GraspabilityStrategy):
    """SPEC 4.3: close on the target at the collision-free pose u."""

    name: str = "gi"

    def plan(self, observation: Observation, context: PickContext) -> PickPlan:
        return self._gi_plan(observation, context)


@dataclass
class RandomSpread(_GraspabilityStrategy):
    """SPEC 4.5: at u, spread to the maximum aperture along a random direction (SnP's control)."""

    name: str = "random_spread"

    def plan(self, observation: Observation, context: PickContext) -> PickPlan:
        pick = self._gi_plan(observation, context)
        direction = float(context.rng.uniform(0.0, math.pi))
        return replace(pick, yaw=direction, spread_direction=direction, spread_width=context.max_aperture)


@dataclass
class SpreadAndPick(_GraspabilityStrategy):
    """SPEC 4.4: at u, open along the line of peak entanglement u→v to push v's material away."""

    name: str = "snp"

    def plan(self, observation: Observation, context: PickContext) -> PickPlan:
        pick = self._gi_plan(observation, context)
        result = self.last_result
        if result.entanglement_pixel is None:
            direction = pick.yaw
            note = "; ".join(filter(None, [pick.note, "no entanglement peak: spread along the GI yaw"]))
        else:
            u = observation.pixel_to_world(*result.pixel)
            v = observation.pixel_to_world(*result.entanglement_pixel)
            direction, note = math.atan2(v[1] - u[1], v[0] - u[0]), pick.note
        return replace(pick, yaw=direction, spread_direction=direction, spread_width=context.max_aperture, note=note)
