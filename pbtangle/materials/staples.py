"""Office staples (Rapesco 923 type) as rigid bodies whose legs are the protrusions.

A staple is three boxes -- the crown and two legs -- in one compound collision shape
on a maximal-coordinates body: PHYSICS-NOTES.md measured this as the fastest staple
body, and box-box contact uses the exact wire size (no collision margin).  Mass and
inertia come from the trimesh solid of the same three boxes, because Bullet would
otherwise derive the inertia of a compound from its bounding box.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import trimesh
from pybullet_utils.bullet_client import BulletClient

from pbtangle.config import MM, require
from pbtangle.materials.friction import check_pair, item_surface
from pbtangle.materials.squash import check_squash


@dataclass(frozen=True)
class Box:
    half_extents: tuple[float, float, float]
    centre: tuple[float, float, float]


@dataclass
class StapleMaterial:
    """A pile of identical staples (SPEC 3); lengths in mm, pile mass in g."""

    name: str = "staples"
    protrusion_length: float = 10.0  # mm: leg length l, the protrusion (SPEC 3)
    crown: float = 12.0  # mm: d
    wire_width: float = 0.75  # mm, across the staple plane (HARDWARE.md EST)
    wire_thickness: float = 0.55  # mm, in the staple plane (HARDWARE.md EST)
    density: float = 7850.0  # kg/m^3, steel
    pile_mass: float = 60.0  # g
    friction: float = 0.5  # staple on staple (steel-steel), HARDWARE.md EST 0.4-0.6 kinetic
    plate_friction: float = 0.45  # staple on the aluminium plates (EST: steel-aluminium ~0.45 kinetic)
    squash_stiffness: float | None = None  # N/m (materials/squash.py); None: steel wire gives nothing at the servo's force
    squash_damping: float | None = None  # N s/m, with it
    restitution: float = 0.0
    bulk_packing: float = 0.1  # solid fraction of a loose staple pile, for the fit-in-box check

    def __post_init__(self) -> None:
        require(self.protrusion_length > 0, "material.protrusion_length", f"{self.protrusion_length} mm must be positive")
        require(self.crown > 0, "material.crown", f"{self.crown} mm must be positive")
        require(
            0 < self.wire_thickness < min(self.crown, self.protrusion_length) / 2,
            "material.wire_thickness",
            f"{self.wire_thickness} mm must be positive and well below the crown and leg length",
        )
        require(self.wire_width > 0, "material.wire_width", "must be positive")
        require(self.density > 0, "material.density", "must be positive")
        require(self.pile_mass > 0, "material.pile_mass", f"{self.pile_mass} g must be positive")
        check_pair(self.friction, self.plate_friction)
        check_squash(self.squash_stiffness, self.squash_damping)
        require(0 < self.bulk_packing <= 1, "material.bulk_packing", "must be in (0, 1]")

    # --- geometry ---------------------------------------------------------------------

    @cached_property
    def boxes(self) -> tuple[Box, ...]:
        """Crown along x on top, legs hanging down (-z) from its ends; staple frame at the crown centre."""
        d, l, w, t = (v * MM for v in (self.crown, self.protrusion_length, self.wire_width, self.wire_thickness))
        leg = l - t  # legs start under the crown, so the overall leg length is l
        crown = Box((d / 2, w / 2, t / 2), (0.0, 0.0, 0.0))
        legs = tuple(Box((t / 2, w / 2, leg / 2), (s * (d / 2 - t / 2), 0.0, -t / 2 - leg / 2)) for s in (-1, 1))
        return (crown, *legs)

    @cached_property
    def solid(self) -> trimesh.Trimesh:
        parts = []
        for box in self.boxes:
            part = trimesh.creation.box(extents=2 * np.array(box.half_extents))
            part.apply_translation(box.centre)
            parts.append(part)
        mesh = trimesh.util.concatenate(parts)
        mesh.density = self.density
        return mesh

    @property
    def item_mass(self) -> float:
        """kg per staple."""
        return float(self.solid.mass)

    @property
    def thinnest_feature(self) -> float:
        """m: the wire thickness, the scale of an acceptable overlap."""
        return self.wire_thickness * MM

    @property
    def discard_empty(self) -> bool:
        """SPEC 3: a staple trial whose picked mass is 0 is discarded."""
        return True

    @property
    def deformable(self) -> bool:
        """Staples are rigid: no deformable world (:func:`pbtangle.sim.client.physics_client`)."""
        return False

    @property
    def protrusion_length_mm(self) -> float:
        return self.protrusion_length

    def item_count(self) -> int:
        """Staples in the pile: the pile mass over the mass of one."""
        return max(1, int(round(self.pile_mass * 1e-3 / self.item_mass)))

    def bulk_volume(self) -> float:
        """m^3 the loose pile occupies."""
        return self.item_count() * float(self.solid.volume) / self.bulk_packing

    @property
    def size(self) -> float:
        """m: the largest extent of one item (for spacing items as they are poured)."""
        return max(self.crown, self.protrusion_length) * MM

    # --- bodies -----------------------------------------------------------------------

    def create_items(self, client: BulletClient, positions: np.ndarray, orientations: np.ndarray) -> list[int]:
        """One rigid body per row of ``positions`` (m) and ``orientations`` (xyzw)."""
        shape = client.createCollisionShapeArray(
            [client.GEOM_BOX] * 3,
            halfExtents=[list(b.half_extents) for b in self.boxes],
            collisionFramePositions=[list(b.centre) for b in self.boxes],
        )
        visual = client.createVisualShapeArray(
            [client.GEOM_BOX] * 3,
            halfExtents=[list(b.half_extents) for b in self.boxes],
            visualFramePositions=[list(b.centre) for b in self.boxes],
            rgbaColors=[[0.75, 0.75, 0.8, 1.0]] * 3,
        )
        com = self.solid.center_mass
        inertia = np.diag(self.solid.moment_inertia)  # principal: the staple is symmetric in x and y
        bodies = client.createMultiBody(
            baseMass=self.item_mass,
            baseCollisionShapeIndex=shape,
            baseVisualShapeIndex=visual,
            baseInertialFramePosition=com.tolist(),
            batchPositions=np.asarray(positions).tolist(),
            useMaximalCoordinates=True,
        )
        bodies = list(bodies) if isinstance(bodies, (list, tuple)) else [bodies]
        for body, position, orientation in zip(bodies, positions, orientations):
            client.resetBasePositionAndOrientation(body, position.tolist(), orientation.tolist())
            client.changeDynamics(
                body,
                -1,
                mass=self.item_mass,
                localInertiaDiagonal=inertia.tolist(),
                lateralFriction=item_surface(self.friction),
                restitution=self.restitution,
            )
        return bodies

    def command_joints(self, client: BulletClient, bodies: list[int]) -> None:
        """Nothing to command again after a change of the time step: a staple is one rigid body."""

    def item_masses(self, count: int) -> np.ndarray:
        """kg of each of ``count`` items (all staples are identical)."""
        return np.full(count, self.item_mass)
