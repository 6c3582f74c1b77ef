"""Herbs and salads as link chains: a stem of capsules with protrusions (leaves) on it.

Each strand is one PyBullet multibody.  The base is the middle stem capsule (so the
base pose stands for the strand and the two half-chains stay short); the stem links
hang off it in both directions, one revolute joint per node with the axes alternating
between the two directions across the stem, and every protrusion hangs off the stem
link it grows from, on a revolute joint that folds it towards or away from the stem.

Joints are position motors towards the rest (straight) shape: below its force limit a
joint holds its shape and springs back, above it the joint gives -- a rigid-plastic
stand-in for an elastic beam.  The limit is the moment an elastic beam of flexural
rigidity EI reaches at the bend ``joint_give``: EI * give / (distance between joints
about the same axis).  PHYSICS-NOTES.md: joints without motors explode, spherical
joints are slow and unstable, and maximal coordinates do not work for herbs.
Alternating axes rather than two axes per node (through a shapeless intermediate
link): in a settled 7-strand pile 4.7 against 12.8 ms per step, with 27 instead of 38
links a strand, and neighbouring capsules stay parent and child, so the self-collision
flag alone keeps them apart (the two-axis chain needs a filter pair per node).
Velocity motors as joint friction cost the same but give no spring back.

Natural variation: strand ``i`` is drawn from ``numpy.random.default_rng([seed, i])``
(strand 0 for every strand when ``identical_strands``), so the same config gives the
same strands in any order and in any world.  A world records which strands it holds
(body user data), so the n-th strand created in a world is always strand n: a pile
poured in waves and the same pile rebuilt from a snapshot get the same strands, and
``item_masses(count)`` lists their real masses.

Soft leaves (``soft_leaves: true``, blades only): every protrusion is instead a cloth
patch of the blade's length, width and mass (:mod:`pbtangle.sim.soft`), pinned along
its root row to the stem link it grows from; the multibody holds the stem alone, and
the world must be a deformable one (``deformable``).  The stem's links weigh what they
weigh with rigid leaves, so a strand's mass is the same either way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
from pybullet_utils.bullet_client import BulletClient

from pbtangle.config import MM, require
from pbtangle.materials.friction import check_pair, item_surface
from pbtangle.materials.squash import check_squash
from pbtangle.sim import soft

MAX_LINKS = 127  # PyBullet multibody limit (MAX_DEGREE_OF_FREEDOM 128)
GOLDEN_ANGLE = math.pi * (3 - math.sqrt(5))  # azimuth step between successive protrusions
STRAND_KEY = "pbtangle.herb_strand"  # body user data: this body is a strand of a herb pile
TRUNCATE_SD = 2.0  # natural variation is a normal truncated at mean +- 2 sd (HARDWARE.md ranges read as +- 2 sd)
LEAF_SHAPES = ("capsule", "blade")
# Soft leaves (EST, not calibrated against protrusion_stiffness): a 4 x 3 node patch of mass springs.
SOFT_LEAF_NODES = (4, 3)  # nodes along the leaf, across it (PHYSICS-NOTES.md: keep soft meshes small)
SOFT_LEAF_SPRING = 10.0  # N/m, stretch springs between neighbouring nodes
SOFT_LEAF_BENDING = 1.0  # N/m, bending springs (nodes two apart)
SOFT_LEAF_DAMPING = 0.01  # spring damping


@dataclass(frozen=True)
class Strand:
    """One strand as drawn: stem length (m), protrusion lengths (m, root to tip) and mass (kg)."""

    stem_length: float
    protrusion_lengths: np.ndarray
    mass: float


@dataclass(frozen=True)
class Link:
    """One link of a strand's multibody, in the units and frames ``createMultiBody`` takes."""

    parent: int  # index of the parent in its link list (-1: the base); PyBullet's in body_links' order
    position: tuple[float, float, float]  # joint position in the parent's link frame
    orientation: tuple[float, float, float, float]  # of the link frame in the parent's (xyzw)
    axis: tuple[float, float, float]  # revolute axis in the link frame
    shape: str  # "stem", "capsule" or "blade"
    length: float  # m, overall, along the link's z
    centre: float  # m, z of the shape's (and mass's) centre in the link frame
    volume: float  # m^3, for the mass split
    stiffness: float  # N m, the motor's force limit
    beside: tuple[int, ...] = ()  # link indices it must not collide with (they touch at rest)


def depth_first(links: list[Link]) -> list[Link]:
    """``links`` (parents by list index, -1 the base) in the order PyBullet numbers them.

    ``createMultiBody`` numbers a body's links depth first from the base, children in the
    order given, whatever order they come in.  Joint motors and collision filters are set
    by link index, so a list in any other order sets them on the wrong links (in stem-first
    order, a wild rocket strand's lower stem joints held with a lobe's stiffness and three
    lobes with the stem's; docs/herb_physics.md).
    """
    children: dict[int, list[int]] = {index: [] for index in range(-1, len(links))}
    for index, link in enumerate(links):
        children[link.parent].append(index)
    order, stack = [], children[-1][::-1]
    while stack:
        index = stack.pop()
        order.append(index)
        stack.extend(children[index][::-1])
    number = {old: new for new, old in enumerate(order)} | {-1: -1}
    return [
        replace(links[old], parent=number[links[old].parent], beside=tuple(number[b] for b in links[old].beside))
        for old in order
    ]


def set_margin(client: BulletClient, shape: int, margin: float) -> None:
    """Give a collision shape the margin ``margin`` (m) for every body that uses it.

    Bullet shrinks a box by its margin (PyBullet's 1 mm) and pads it back out by the same
    amount in convex contacts.  A box thinner than 2 mm then turns inside out, and a
    capsule reports contacts with it where there is a gap: with 0.5 mm blades, 90 % of the
    stem contacts made across gaps of 0 to 0.5 mm were phantoms, up to 1.36 mm deep
    (measured; docs/herb_physics.md).  Box-box contacts are exact either way.  PyBullet
    sets a margin only on a body's base shape, so a placeholder body carries the shape
    for the moment it takes; the links that share the shape keep the margin.
    """
    holder = client.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=shape)
    client.changeDynamics(holder, -1, collisionMargin=margin)
    client.removeBody(holder)


def truncated_normal(rng: np.random.Generator, mean: float, sd: float, size: int | None = None, low: float = -math.inf):
    """Normal draws kept within mean +- TRUNCATE_SD sd and above ``low`` (redrawn until they are)."""
    lo, hi = max(low, mean - TRUNCATE_SD * sd), mean + TRUNCATE_SD * sd
    count = 1 if size is None else size
    if sd == 0:
        values = np.full(count, max(mean, lo))
    else:
        values = rng.normal(mean, sd, count)
        while np.any(bad := (values < lo) | (values > hi)):
            values[bad] = rng.normal(mean, sd, int(bad.sum()))
    return float(values[0]) if size is None else values


def capsule_volume(radius: float, length: float) -> float:
    """m^3 of a capsule of overall ``length`` (caps included)."""
    return math.pi * radius**2 * (length - 2 * radius) + 4 / 3 * math.pi * radius**3


def protrusion_orientation(azimuth: float, tilt: float) -> tuple[float, float, float, float]:
    """xyzw of Rz(azimuth) Ry(tilt): the link's z along the protrusion, its y along the stem's tangent."""
    sz, cz, sy, cy = math.sin(azimuth / 2), math.cos(azimuth / 2), math.sin(tilt / 2), math.cos(tilt / 2)
    return (-sz * sy, cz * sy, sz * cy, cz * cy)


@dataclass
class HerbMaterial:
    """A pile of herb strands (SPEC 3); lengths in mm, masses in g, stiffness in N mm^2."""

    name: str = "plastic_herb"
    pile_mass: float = 30.0  # g
    strand_mass: float = 1.08  # g, mean per strand
    strand_mass_sd: float = 0.0  # g
    stem_length: float = 120.0  # mm, mean
    stem_length_sd: float = 0.0  # mm
    stem_radius: float = 1.1  # mm
    stem_links: int = 12  # capsules per stem
    protrusions: float = 16.0  # mean count per strand
    protrusions_sd: float = 0.0
    protrusion_length: float = 15.0  # mm, mean PL l (root at the stem surface to tip)
    protrusion_length_sd: float = 0.0  # mm
    protrusion_length_min: float = 5.0  # mm
    protrusion_angle: float = 45.0  # deg between a protrusion and the stem, towards the stem's +z end
    leaf_shape: str = "capsule"  # capsule (a branchlet) or blade (a thin box)
    protrusion_width: float = 6.0  # mm: blade width along the stem (blades only)
    protrusion_thickness: float = 1.2  # mm: blade thickness, or a capsule's diameter
    blade_margin: float = 0.05  # mm: Bullet's collision margin on a blade (see :func:`set_margin`; blades only)
    stem_stiffness: float = 30.0  # N mm^2, flexural rigidity EI of the stem
    protrusion_stiffness: float = 5.0  # N mm^2, EI of a protrusion
    joint_give: float = 6.0  # deg: the bend at which a joint's motor reaches its force limit
    joint_spring_back: float = 0.05  # fraction of a joint's bend undone per step (motor position gain)
    joint_damping: float = 0.5  # fraction of a joint's velocity removed per step (motor velocity gain)
    friction: float = 0.4  # strand on strand
    plate_friction: float = 0.4  # strand on the aluminium plates
    squash_stiffness: float | None = None  # N/m: how hard a strand gives under a plate (materials/squash.py); None: rigid plates
    squash_damping: float | None = None  # N s/m, with it
    rolling_friction: float = 1e-5  # m: Bullet's rolling resistance (times the other surface's friction); 0: a round stem rolls for ever
    spin_inertia: float = 10.0  # a link's moment of inertia about its own axis, times its shape's (see :meth:`_weight_inertia`)
    bend_inertia: float = 10.0  # and about the two axes across it
    identical_strands: bool = True  # plastic herbs: every strand is strand 0
    seed: int = 0  # natural variation of the strands
    bulk_packing: float = 0.03  # solid fraction of a loose pile, for the fit-in-box check
    soft_leaves: bool = False  # blades as cloth patches anchored to the stem (needs a deformable world)

    def __post_init__(self) -> None:
        require(self.pile_mass > 0, "material.pile_mass", f"{self.pile_mass} g must be positive")
        require(self.strand_mass > 0, "material.strand_mass", f"{self.strand_mass} g must be positive")
        require(
            0 <= self.strand_mass_sd < self.strand_mass / TRUNCATE_SD,
            "material.strand_mass_sd",
            f"{self.strand_mass_sd} g must lie in [0, strand_mass / {TRUNCATE_SD:g}) so that every strand has mass",
        )
        require(self.stem_radius > 0, "material.stem_radius", "must be positive")
        require(self.stem_links >= 1, "material.stem_links", f"{self.stem_links} must be at least 1")
        require(0 <= self.stem_length_sd, "material.stem_length_sd", "must not be negative")
        shortest = self.stem_length - TRUNCATE_SD * self.stem_length_sd
        require(
            shortest / self.stem_links > 2 * self.stem_radius,
            "material.stem_links",
            f"{self.stem_links} capsules on a {shortest:g} mm stem are shorter than their diameter "
            f"{2 * self.stem_radius:g} mm",
        )
        require(self.protrusions >= 0 and self.protrusions_sd >= 0, "material.protrusions", "counts must not be negative")
        require(self.leaf_shape in LEAF_SHAPES, "material.leaf_shape", f"{self.leaf_shape!r} is not one of {LEAF_SHAPES}")
        require(isinstance(self.soft_leaves, bool), "material.soft_leaves", f"{self.soft_leaves!r} must be true or false")
        require(
            not self.soft_leaves or self.leaf_shape == "blade",
            "material.soft_leaves",
            f"soft leaves are cloth patches of a blade's length and width; leaf_shape is {self.leaf_shape!r}, not 'blade'",
        )
        require(
            self.protrusion_width > 0 and self.protrusion_thickness > 0,
            "material.protrusion_thickness",
            "protrusion width and thickness must be positive",
        )
        require(
            0 < self.blade_margin <= self.protrusion_thickness / 2,
            "material.blade_margin",
            f"{self.blade_margin} mm must be positive and at most half the blade's {self.protrusion_thickness} mm thickness",
        )
        require(
            self.protrusion_length_min > self.protrusion_thickness,
            "material.protrusion_length_min",
            f"{self.protrusion_length_min} mm must exceed the protrusion thickness {self.protrusion_thickness} mm",
        )
        require(self.protrusion_length >= self.protrusion_length_min, "material.protrusion_length", "is below its minimum")
        require(self.protrusion_length_sd >= 0, "material.protrusion_length_sd", "must not be negative")
        require(0 < self.protrusion_angle < 90, "material.protrusion_angle", f"{self.protrusion_angle} deg must be in (0, 90)")
        links = self.stem_links - 1 + self.max_protrusions
        require(
            self.stem_links - 1 <= MAX_LINKS,
            "material.stem_links",
            f"{self.stem_links} stem links need {self.stem_links - 1} joints; a PyBullet multibody holds at most {MAX_LINKS} links",
        )
        require(
            links <= MAX_LINKS,
            "material.protrusions",
            f"up to {self.max_protrusions} protrusions on {self.stem_links} stem links make {links} links; "
            f"a PyBullet multibody holds at most {MAX_LINKS}",
        )
        require(
            self.max_protrusions == 0 or shortest / self.max_protrusions >= self._protrusion_across / 2,
            "material.protrusions",
            f"{self.max_protrusions} protrusions {self._protrusion_across} mm across do not fit along a {shortest:g} mm stem",
        )
        require(self.stem_stiffness > 0 and self.protrusion_stiffness > 0, "material.stem_stiffness", "stiffness must be positive")
        require(self.joint_give > 0, "material.joint_give", "must be positive")
        require(0 < self.joint_spring_back <= 1, "material.joint_spring_back", "must be in (0, 1]")
        require(0 <= self.joint_damping <= 1, "material.joint_damping", "must be in [0, 1]")
        check_pair(self.friction, self.plate_friction)
        check_squash(self.squash_stiffness, self.squash_damping)
        require(self.rolling_friction >= 0, "material.rolling_friction", "must be >= 0 m")
        require(self.spin_inertia >= 1, "material.spin_inertia", f"{self.spin_inertia} must be at least 1 (1: the shape's own inertia)")
        require(self.bend_inertia >= 1, "material.bend_inertia", f"{self.bend_inertia} must be at least 1 (1: the shape's own inertia)")
        require(0 < self.bulk_packing <= 1, "material.bulk_packing", "must be in (0, 1]")

    # --- the strands ------------------------------------------------------------------

    @property
    def max_protrusions(self) -> int:
        """The most protrusions any strand can draw."""
        return int(round(self.protrusions + TRUNCATE_SD * self.protrusions_sd))

    def strand(self, index: int) -> Strand:
        """Strand ``index`` of this material: the same for the same config, whatever else was drawn."""
        rng = np.random.default_rng([self.seed, 0 if self.identical_strands else index])
        stem = truncated_normal(rng, self.stem_length, self.stem_length_sd)
        count = int(round(truncated_normal(rng, self.protrusions, self.protrusions_sd, low=0.0)))
        mass = truncated_normal(rng, self.strand_mass, self.strand_mass_sd)
        lengths = truncated_normal(rng, self.protrusion_length, self.protrusion_length_sd, count, low=self.protrusion_length_min)
        return Strand(stem * MM, lengths * MM, mass * 1e-3)

    @cached_property
    def _pile_strands(self) -> list[Strand]:
        """The pile's strands: the first ones whose total mass comes closest to the pile mass."""
        target, strands, total = self.pile_mass * 1e-3, [], 0.0
        while total < target:
            strands.append(self.strand(len(strands)))
            total += strands[-1].mass
        if len(strands) > 1 and total - target > target - (total - strands[-1].mass):
            strands.pop()
        return strands

    def item_count(self) -> int:
        return len(self._pile_strands)

    def item_masses(self, count: int) -> np.ndarray:
        """kg of strands 0 .. count - 1, the strands ``create_items`` builds in a fresh world."""
        return np.array([self.strand(i).mass for i in range(count)])

    def bulk_volume(self) -> float:
        """m^3 the loose pile occupies."""
        solid = sum(part.volume for strand in self._pile_strands for part in self.parts(strand))
        return solid / self.bulk_packing

    @property
    def size(self) -> float:
        """m: diameter of the sphere about the strand's origin that holds any strand of the pile."""
        return 2 * max(self._reach(s) for s in self._pile_strands)

    @property
    def footprint(self) -> tuple[float, float]:
        """m (length, width): a box centred on the base that holds any straight strand of the pile lying
        with its stem horizontal, whatever its turn about the stem (the width is also its height).

        A pour lays strands side by side by this (:func:`pbtangle.materials.pile.lying_slots`).
        """
        return tuple(2 * max(extent) for extent in zip(*(self._extents(s) for s in self._pile_strands)))

    @property
    def thinnest_feature(self) -> float:
        """m: the thinner of stem and protrusions, the scale of an acceptable overlap."""
        stem = 2 * self.stem_radius
        return (min(stem, self.protrusion_thickness) if self.protrusions > 0 else stem) * MM

    @property
    def protrusion_length_mm(self) -> float:
        """The material's mean PL (SPEC 1); 0 for a bare stem."""
        return self.protrusion_length if self.protrusions > 0 else 0.0

    @property
    def discard_empty(self) -> bool:
        """SPEC 3 discards empty picks for staples only."""
        return False

    @property
    def deformable(self) -> bool:
        """Whether the world must be a deformable one (:func:`pbtangle.sim.client.physics_client`): soft leaves."""
        return self.soft_leaves and self.max_protrusions > 0

    # --- geometry ---------------------------------------------------------------------

    def _joint_stiffness(self, rigidity: float, spacing: float) -> float:
        """N m force limit of a joint standing for ``spacing`` m of beam with EI ``rigidity`` N mm^2."""
        return rigidity * 1e-6 * math.radians(self.joint_give) / spacing

    def _roots(self, strand: Strand, low: float) -> list[tuple[float, float, float]]:
        """(z in the base frame, azimuth, length) of each protrusion: evenly along the stem, a golden angle apart."""
        count = len(strand.protrusion_lengths)
        return [
            (low + (j + 0.5) * strand.stem_length / count, j * GOLDEN_ANGLE, float(length))
            for j, length in enumerate(strand.protrusion_lengths)
        ]

    def _stem_layout(self, strand: Strand) -> tuple[float, int, float]:
        """Capsule length (m), index of the base capsule (the middle one) and the stem's lower end z (m, base frame)."""
        s = strand.stem_length / self.stem_links
        middle = (self.stem_links - 1) // 2
        return s, middle, -(middle + 0.5) * s

    def parts(self, strand: Strand) -> list[Link]:
        """The base (the middle stem capsule) and then every link: upper stem, lower stem, protrusions."""
        n, r = self.stem_links, self.stem_radius * MM
        s, middle, low = self._stem_layout(strand)
        stem_volume = capsule_volume(r, s)
        # Every other node bends about the same axis, so a joint stands for 2 s of stem.
        stem_force = self._joint_stiffness(self.stem_stiffness, 2 * s if n > 2 else s)
        axes = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
        base = Link(-1, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0), "stem", s, 0.0, stem_volume, 0.0)  # no joint
        parts = [base]
        link_of = {middle: -1}  # stem capsule -> its PyBullet link index (-1: the base)
        frame_z = {middle: 0.0}  # stem capsule -> its link frame's z in the base frame
        for k in [*range(middle + 1, n), *range(middle - 1, -1, -1)]:
            up = k > middle
            parent = k - 1 if up else k + 1
            node = low + (k if up else k + 1) * s
            parts.append(
                Link(
                    parent=link_of[parent],
                    position=(0.0, 0.0, node - frame_z[parent]),
                    orientation=(0.0, 0.0, 0.0, 1.0),
                    axis=axes[(k - up) % 2],
                    shape="stem",
                    length=s,
                    centre=s / 2 if up else -s / 2,
                    volume=stem_volume,
                    stiffness=stem_force,
                )
            )
            link_of[k], frame_z[k] = len(parts) - 2, node
        tilt = math.radians(self.protrusion_angle)
        previous = None
        for z, azimuth, length in self._roots(strand, low):
            k = min(n - 1, int((z - low) / s))
            # The root touches the stem links either side of its own and the protrusion before it.
            beside = tuple(link_of[i] for i in (k - 1, k + 1) if 0 <= i < n) + (() if previous is None else (previous,))
            parts.append(
                Link(
                    parent=link_of[k],
                    position=(r * math.cos(azimuth), r * math.sin(azimuth), z - frame_z[k]),  # the root, on the stem surface
                    orientation=protrusion_orientation(azimuth, tilt),
                    axis=(0.0, 1.0, 0.0),  # the stem's tangent: folds the protrusion towards or away from the stem
                    shape=self.leaf_shape,
                    length=length,
                    centre=length / 2,
                    volume=self._protrusion_volume(length),
                    stiffness=self._joint_stiffness(self.protrusion_stiffness, length),
                    beside=beside,
                )
            )
            previous = len(parts) - 2
        return parts

    @property
    def _protrusion_across(self) -> float:
        """mm a protrusion spans across its length along the stem: blade width, capsule diameter."""
        return self.protrusion_width if self.leaf_shape == "blade" else self.protrusion_thickness

    def _protrusion_volume(self, length: float) -> float:
        if self.leaf_shape == "blade":
            return length * self.protrusion_width * self.protrusion_thickness * MM**2
        return capsule_volume(self.protrusion_thickness * MM / 2, length)

    def _reach(self, strand: Strand) -> float:
        """m from the base centre to the farthest point of the straight strand."""
        _, _, low = self._stem_layout(strand)
        reach = max(-low, low + strand.stem_length)
        tilt = math.radians(self.protrusion_angle)
        for z, _, length in self._roots(strand, low):
            radial = self.stem_radius * MM + length * math.sin(tilt) + self._protrusion_across * MM / 2
            reach = max(reach, math.hypot(radial, z + length * math.cos(tilt)))
        return reach

    def _extents(self, strand: Strand) -> tuple[float, float]:
        """m from the base centre to the farthest point of the straight strand along the stem and away from it."""
        _, _, low = self._stem_layout(strand)
        along, radial = max(-low, low + strand.stem_length), self.stem_radius * MM
        tilt, across = math.radians(self.protrusion_angle), self._protrusion_across * MM / 2
        for z, _, length in self._roots(strand, low):
            along = max(along, abs(z + length * math.cos(tilt)) + across)
            radial = max(radial, self.stem_radius * MM + length * math.sin(tilt) + across)
        return along, radial

    # --- bodies -----------------------------------------------------------------------

    def create_items(self, client: BulletClient, positions: np.ndarray, orientations: np.ndarray) -> list[int]:
        """One strand multibody per row of ``positions`` (m, the base centre) and ``orientations`` (xyzw).

        With soft leaves, each strand's cloth leaves are separate bodies, listed by
        :func:`pbtangle.sim.soft.attached`; the returned ids are the strands.
        """
        first = sum(
            client.getUserDataId(client.getBodyUniqueId(i), STRAND_KEY) >= 0 for i in range(client.getNumBodies())
        )
        shapes: dict[tuple, tuple[int, int]] = {}
        bodies = []
        for offset, (position, orientation) in enumerate(zip(positions, orientations)):
            body = self._create_strand(client, self.strand(first + offset), position, orientation, shapes)
            client.addUserData(body, STRAND_KEY, str(first + offset))
            bodies.append(body)
        return bodies

    def _shape(self, client: BulletClient, part: Link, shapes: dict) -> tuple[int, int]:
        """Collision and visual shape of a part, shared between parts of the same geometry."""
        key = (part.shape, round(part.length, 9), round(part.centre, 9))
        if key not in shapes:
            centre = [0.0, 0.0, part.centre]
            if part.shape == "blade":
                half = [self.protrusion_thickness * MM / 2, self.protrusion_width * MM / 2, part.length / 2]
                geometry = {"shapeType": client.GEOM_BOX, "halfExtents": half}
                visual = {"shapeType": client.GEOM_BOX, "halfExtents": half}
                margin = self.blade_margin * MM
            else:
                radius = self.stem_radius * MM if part.shape == "stem" else self.protrusion_thickness * MM / 2
                geometry = {"shapeType": client.GEOM_CAPSULE, "radius": radius, "height": part.length - 2 * radius}
                visual = {"shapeType": client.GEOM_CAPSULE, "radius": radius, "length": part.length - 2 * radius}
                margin = None  # a capsule's margin is its radius: it is exact
            collision = client.createCollisionShape(**geometry, collisionFramePosition=centre)
            if margin is not None:
                set_margin(client, collision, margin)
            shapes[key] = (
                collision,
                client.createVisualShape(**visual, visualFramePosition=centre, rgbaColor=[0.25, 0.6, 0.2, 1.0]),
            )
        return shapes[key]

    def _create_strand(self, client: BulletClient, strand: Strand, position, orientation, shapes: dict) -> int:
        parts = self.parts(strand)
        density = strand.mass / sum(p.volume for p in parts)
        base, links = parts[0], self.body_links(strand)
        leaves = [p for p in parts[1:] if p.shape != "stem"] if self.soft_leaves else []
        base_shape, base_visual = self._shape(client, base, shapes)
        link_shapes = [self._shape(client, p, shapes) for p in links]
        body = client.createMultiBody(
            baseMass=density * base.volume,
            baseCollisionShapeIndex=base_shape,
            baseVisualShapeIndex=base_visual,
            basePosition=list(position),
            baseOrientation=list(orientation),
            linkMasses=[density * p.volume for p in links],
            linkCollisionShapeIndices=[c for c, _ in link_shapes],
            linkVisualShapeIndices=[v for _, v in link_shapes],
            linkPositions=[list(p.position) for p in links],
            linkOrientations=[list(p.orientation) for p in links],
            linkInertialFramePositions=[[0.0, 0.0, p.centre] for p in links],
            linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * len(links),
            linkParentIndices=[p.parent + 1 for p in links],
            linkJointTypes=[client.JOINT_REVOLUTE] * len(links),
            linkJointAxis=[list(p.axis) for p in links],
            flags=client.URDF_USE_SELF_COLLISION | client.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT,
        )
        for link, part in enumerate(links):
            for other in part.beside:
                client.setCollisionFilterPair(body, body, link, other, 0)
        for link in range(-1, len(links)):
            client.changeDynamics(body, link, lateralFriction=item_surface(self.friction), rollingFriction=self.rolling_friction)
            self._weight_inertia(client, body, link)
        # Every joint starts with a default velocity motor: replace it by the stiffness motor.
        self._command_stiffness(client, body, links)
        soft.attach(client, body, [self._create_leaf(client, body, leaf, density, len(links)) for leaf in leaves])
        return body

    def _weight_inertia(self, client: BulletClient, body: int, link: int) -> None:
        """Multiply the link's inertia about its own (z) axis by ``spin_inertia`` and across it by ``bend_inertia``.

        Both are numerical stabilisers, not material properties (docs/herb_physics.md).
        With its shape's own inertia about its axis, a stem that rolls fast, as one sliding
        down the tipped box does, sinks millimetres into what it lies on and is thrown off
        it: PyBullet's multibodies (not its maximal-coordinate bodies) fail so when that
        inertia is as small as a thin stem's ("Rolling stems").  The cost: a stem rolls down
        a slope at 1.67 / (1 + 0.67 spin_inertia) of its acceleration at 1 (0.22 at 10),
        since Bullet gives a capsule 0.67 m r^2 about its axis.
        Across it: a plate pressing near a link's end meets, through the link's small
        inertia, a quarter of its mass, some 500-1,600 times lighter than the 8 g plate.
        Bullet starts each step's solve of a multibody contact from nothing (no warm start),
        and 300 Gauss-Seidel iterations do not converge on that ratio: squeezed links passed
        1-2 mm into a plate ("Squeezed links").  Ten times the inertia across triples the
        link end's mass to the solver; a strand's swing about a held end hardly changes (own
        inertia is about 1 / (4 n^2) of it for n links).
        """
        ix, iy, iz = client.getDynamicsInfo(body, link)[2]
        client.changeDynamics(body, link, localInertiaDiagonal=[ix * self.bend_inertia, iy * self.bend_inertia, iz * self.spin_inertia])

    def body_links(self, strand: Strand) -> list[Link]:
        """The links of the strand's multibody in PyBullet's order: every part but the base,
        and but the leaves too when they are soft.

        The stem links come first in :meth:`parts`, so without the leaves they keep their
        indices (a soft leaf names its stem link by it).
        """
        links = self.parts(strand)[1:]
        return depth_first([p for p in links if p.shape == "stem"] if self.soft_leaves else links)

    def _command_stiffness(self, client: BulletClient, body: int, links: list[Link]) -> None:
        client.setJointMotorControlArray(
            body,
            list(range(len(links))),
            client.POSITION_CONTROL,
            targetPositions=[0.0] * len(links),
            forces=[p.stiffness for p in links],
            positionGains=[self.joint_spring_back] * len(links),
            velocityGains=[self.joint_damping] * len(links),
        )

    def command_joints(self, client: BulletClient, bodies: list[int]) -> None:
        """Command every strand's stiffness motors again, after a change of the time step.

        PyBullet keeps a motor's force limit as an impulse at the step in force when it
        is commanded: a strand made at 1 ms and gripped at 1/8 ms steps bent only under
        8 times its moment limit (measured on one joint: 0.24 N m held for 0.03).
        """
        for body in bodies:
            index = int(client.getUserData(client.getUserDataId(body, STRAND_KEY)))
            self._command_stiffness(client, body, self.body_links(self.strand(index)))

    def _create_leaf(self, client: BulletClient, body: int, leaf: Link, density: float, stem_links: int) -> int:
        """A cloth patch where the blade ``leaf`` would be, its root row anchored to the stem link it grows from."""
        along, across = SOFT_LEAF_NODES
        if leaf.parent < 0:
            frame = client.getBasePositionAndOrientation(body)
        else:
            frame = client.getLinkState(body, leaf.parent, computeForwardKinematics=1)[4:6]
        position, orientation = client.multiplyTransforms(*frame, leaf.position, leaf.orientation)
        cloth = client.loadSoftBody(
            str(soft.patch_mesh(leaf.length, self.protrusion_width * MM, along, across)),
            basePosition=position,
            baseOrientation=orientation,
            mass=density * leaf.volume,
            collisionMargin=self.protrusion_thickness * MM / 2,
            useMassSpring=1,
            useBendingSprings=1,
            useNeoHookean=0,
            springElasticStiffness=SOFT_LEAF_SPRING,
            springBendingStiffness=SOFT_LEAF_BENDING,
            springDampingStiffness=SOFT_LEAF_DAMPING,
            useSelfCollision=0,
            useFaceContact=1,
            frictionCoeff=item_surface(self.friction),
        )
        for node in range(across):  # the root row, across the blade where it meets the stem (as the rigid blade)
            client.createSoftBodyAnchor(cloth, node, body, leaf.parent)
        # The root lies on these links: a contact there pushes the cloth but not the stem back
        # (measured: the strand then drifts in free fall), so they do not collide.
        for link in {leaf.parent, *(i for i in leaf.beside if i < stem_links)}:
            client.setCollisionFilterPair(cloth, body, -1, link, 0)
        return cloth
