"""Picking strategies: an observation of the pile in, a :class:`PickPlan` out.

Strategies are pure: they never see the simulator, only what the rig's robot would
know (the picking area, the commanded aperture, the camera's observation), so the same
code could drive a real arm.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from pbtangle.config import MM


@dataclass(frozen=True)
class PickPlan:
    """Where and how to pick: the study's delta = (r_x, r_y, r_theta, w) plus the spread."""

    x: float  # m, world frame
    y: float  # m
    yaw: float  # rad: direction along which the plates open
    aperture: float  # m, before closing
    spread_direction: float | None = None  # rad: line the plates open along before closing
    spread_width: float | None = None  # m: aperture reached by the spread

    def as_row(self) -> dict[str, float | None]:
        row = asdict(self)
        return {
            "x": row["x"],
            "y": row["y"],
            "yaw_deg": math.degrees(row["yaw"]),
            "spread_direction_deg": None if self.spread_direction is None else math.degrees(self.spread_direction),
            "spread_width_mm": None if self.spread_width is None else self.spread_width / MM,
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
