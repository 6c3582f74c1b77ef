"""One pick: execute a :class:`PickPlan` on the robot and measure what it lifted.

The sequence follows SPEC 4.1 / 4.4: above the pile -> yaw -> aperture -> lower until
the plate tips just clear the floor -> (spread outward) -> close -> lift to a fixed
height -> hold -> read.  The reading sums the items that hang from the gripper at that
height, reached through contacts from the plates and touching neither the container
nor anything left below -- exactly what a scale under the dropped portion would weigh.
"""

from __future__ import annotations

import time
from collections import deque
from dataclasses import asdict, dataclass

import numpy as np

from pbtangle.config import MM, RunConfig
from pbtangle.materials.friction import plate_surface
from pbtangle.materials.pile import Pile, body_bounds, item_points
from pbtangle.scale import ScaleModel
from pbtangle.sim import soft
from pbtangle.sim.resting import RestingItems
from pbtangle.sim.robot import PlateGeometry, Robot
from pbtangle.strategies import PickPlan

HOLD_PENETRATION_BOUND = 0.2  # of the thinnest feature: a lifted item held deeper is held by overlap, not contact
PASS_THROUGH_BOUND = 0.5  # of the thinnest feature: past half of it a wire can pass through a plate
HANG_CLEARANCE = 0.005  # m: a lifted item's lowest point is at least this far above the pile's top


@dataclass
class Lifted:
    """What hung from the gripper at the lift height."""

    bodies: list[int]
    between: list[int]  # gripped: touching a plate or lying between the plates
    entangled: list[int]  # hanging on gripped items only
    worst_item_overlap: float  # m, deepest item-item overlap among the lifted ones
    worst_plate_overlap: float  # m, deepest plate-item overlap of the lifted ones, at the reading


# The timing columns: the same config and seed give the same rows except in these (the
# wall and physics times depend on the machine; sim_s is listed with them as a timing).
TIMING_COLUMNS = ("wall_s", "sim_s", "physics_s", "lower_wall_s", "close_wall_s", "lift_wall_s", "trial_wall_s", "trial_physics_s")


@dataclass
class TrialRecord:
    """One row of trials.csv (ARCHITECTURE.md: the TrialRecord contract)."""

    experiment: str
    trial: int
    seed: int
    strategy: str
    material: str
    protrusion_length_mm: float
    pile_mass_g: float
    aperture_mm: float
    target_mass_g: float | None
    picked_mass_g: float
    true_mass_g: float
    n_lifted: int
    n_between: int
    n_entangled: int
    valid: bool
    discarded: bool
    invalid_reason: str
    pile_speed_ms: float  # fastest item of the pile when the pick began (m/s); at or above sim.settle_speed it had not settled
    max_penetration_mm: float  # deepest plate-item overlap at any step of the pick
    hold_penetration_mm: float  # deepest plate overlap of a lifted item, at the reading
    max_item_overlap_mm: float
    awake_items: int  # most items the physics stepped at once during the pick (the others rested)
    woken_items: int  # times a moving body woke a resting item
    final_aperture_mm: float
    tip_height_mm: float  # plate tips above the floor when closing (a tangle can stop the descent)
    wrist_give_mm: float  # how far the sprung mount had given back at the end of the close (the plates pressing robot.press_limit)
    n_engaged: int  # items with any part between the plates, above their tips, when the close starts
    plate_force_n: float
    x: float
    y: float
    yaw_deg: float
    spread_direction_deg: float | None
    spread_width_mm: float | None
    plan_note: str
    wall_s: float  # the pick, from above the pile to the reading
    sim_s: float
    physics_s: float
    lower_wall_s: float  # of wall_s: the descent into the pile (and the spread, if any)
    close_wall_s: float  # the close
    lift_wall_s: float  # the lift, the hold and the reading
    trial_wall_s: float = float("nan")  # the whole trial: rebuild, re-pack, look, plan, pick, measure
    trial_physics_s: float = float("nan")  # of it, inside physics steps

    def as_row(self) -> dict:
        return asdict(self)


class PenetrationMonitor:
    """Deepest plate-item overlap seen over every stepped moment of a trial (soft parts of items included)."""

    def __init__(self, robot: Robot, items: list[int]):
        self.robot = robot
        self.items = frozenset(soft.owners(robot.client, items))
        self.worst = 0.0

    def __call__(self) -> None:
        for cp in self.robot.plate_contacts():
            if cp[2] in self.items and -cp[8] > self.worst:
                self.worst = -cp[8]


def lifted_items(robot: Robot, pile: Pile, pile_top: float) -> Lifted:
    """Items held up by the gripper, found through the contact graph from the plates.

    An item's soft parts (cloth leaves) are the item: a contact on one is a contact on
    it, so a strand is found once, whichever of its bodies touches, and weighs once.
    """
    client = robot.client
    owner = soft.owners(client, pile.bodies)
    aabb_min = {b: body_bounds(client, b)[0][2] for b in pile.bodies}
    hanging = {b for b in pile.bodies if aabb_min[b] > pile_top + HANG_CLEARANCE}
    plate_points = [cp for cp in robot.plate_contacts() if owner.get(cp[2]) in hanging]
    touching = {owner[cp[2]] for cp in plate_points}
    plate_overlap = max([0.0, *(-cp[8] for cp in plate_points)])
    held, queue, worst = set(touching), deque(touching), 0.0
    while queue:
        body = queue.popleft()
        for cp in (cp for part in [body, *soft.attached(client, body)] for cp in client.getContactPoints(bodyA=part)):
            other = owner.get(cp[2])
            if other is not None:
                worst = max(worst, -cp[8])
                if other in hanging and other not in held:
                    held.add(other)
                    queue.append(other)
    between = sorted(touching | between_plates(robot, held - touching))
    entangled = sorted(held - set(between))
    return Lifted(sorted(held), between, entangled, worst, plate_overlap)


def between_plates(robot: Robot, bodies) -> set[int]:
    """The ``bodies`` with any part (the base, any link of a strand, any node of its soft leaves) between the plates.

    The volume runs from one plate's inner face to the other's, where the plates
    actually are (they need not sit symmetrically about the tool axis), across the
    plate width and up the plate length from the tips.
    """
    client = robot.client
    position, rotation = robot.tool_pose()
    faces = [(rotation.T @ (np.array(client.getLinkState(robot.body, j)[4]) - position))[0] for j in robot.plate_joints]
    low, high = min(faces), max(faces)
    inside = set()
    for body in bodies:
        local = (item_points(client, body) - position) @ rotation
        within = (
            (low <= local[:, 0]) & (local[:, 0] <= high)
            & (np.abs(local[:, 1]) <= 0.5 * robot.plates.width)
            & (-robot.plates.length <= local[:, 2]) & (local[:, 2] <= 0.0)
        )
        if within.any():
            inside.add(body)
    return inside


def out_of_reach(pile: Pile, plan: PickPlan, plates: PlateGeometry, margin: float) -> list[int]:
    """Items lying wholly more than ``margin`` outside every place the plates sweep in ``plan``.

    A rigid item counts by its centre (what the staple results were measured with); a
    jointed one, a strand up to 12 cm long that may cross under the plates with both ends
    far outside, by the bounds of each of its links.
    """
    half_opening = 0.5 * max(plan.aperture, plan.spread_width or 0.0) + plates.thickness + margin
    half_side = 0.5 * plates.width + margin
    along, across = np.array([np.cos(plan.yaw), np.sin(plan.yaw)]), np.array([-np.sin(plan.yaw), np.cos(plan.yaw)])
    sweep_half_xy = half_opening * np.abs(along) + half_side * np.abs(across)  # the swept rectangle's bounds
    client, beyond = pile.client, []
    for body, centre in zip(pile.bodies, pile.positions()):
        if links := client.getNumJoints(body):
            boxes = np.array([client.getAABB(body, link) for link in range(-1, links)])[:, :, :2]
        else:
            boxes = np.array([[centre[:2], centre[:2]]])
        middle, half = boxes.mean(axis=1) - (plan.x, plan.y), 0.5 * (boxes[:, 1] - boxes[:, 0])
        apart = (  # separated from the swept rectangle along the world's axes or the rectangle's own
            (np.abs(middle) > sweep_half_xy + half).any(axis=1)
            | (np.abs(middle @ along) > half_opening + half @ np.abs(along))
            | (np.abs(middle @ across) > half_side + half @ np.abs(across))
        )
        if apart.all():
            beyond.append(body)
    return beyond


APPROACH_SEARCH = 0.1  # m: how far around the gripper :func:`gripper_gap` looks
APPROACH_MOVES = 200  # at most, in :func:`approach` (a body beside the gripper, not under it, shortens each move)
APPROACH_SETTLED = 0.1 * MM  # m: a move shorter than this ends the approach


def gripper_gap(robot: Robot) -> float:
    """Distance from the gripper to the nearest other body (m; negative where they overlap).

    Exact between collision shapes (Bullet's closest points); a soft part (cloth leaf),
    for which Bullet reports none, counts by the height of its bounds below the gripper's.
    """
    client = robot.client
    gap = APPROACH_SEARCH
    bottom = min(client.getAABB(robot.body, link)[0][2] for link in robot.gripper_links)
    for body in (client.getBodyUniqueId(i) for i in range(client.getNumBodies())):
        if body == robot.body:
            continue
        for link in robot.gripper_links:
            points = client.getClosestPoints(robot.body, body, APPROACH_SEARCH, linkIndexA=link)
            gap = min([gap, *(cp[8] for cp in points)])
        for part in soft.attached(client, body):
            gap = min(gap, bottom - client.getAABB(part)[1][2])
    return gap


def approach(robot: Robot, cfg: RunConfig, plan: PickPlan, pile_top: float, bottom: float) -> None:
    """The free-space move to where the stepped descent starts: ``approach_clearance`` above the pile's top,
    or with ``robot.approach_above_material`` on down to that clearance from whatever lies under (or
    beside) the gripper, but no lower than ``bottom``.

    Each move down is the gripper's distance to the nearest body less the clearance, so no
    move can reach into anything.  Above the material the descent meets nothing, and a herb
    pile's grip steps cost the whole pile's; it gains only where the material under the plates
    lies well below the pile's top (a 30 g plastic pick at the area's centre: 1.7 mm, the pile's
    top strand lay 3 mm under a plate; docs/herb_physics.md).
    """
    clearance = cfg.robot.approach_clearance * MM
    z = pile_top + clearance
    robot.move_above(plan.x, plan.y, z, plan.yaw, plan.aperture)
    if not cfg.robot.approach_above_material:
        return
    for _ in range(APPROACH_MOVES):
        drop = min(gripper_gap(robot) - clearance, z - bottom)
        if drop < APPROACH_SETTLED:
            break
        z -= drop
        robot.move_above(plan.x, plan.y, z, plan.yaw, plan.aperture)


def run_pick(
    cfg: RunConfig,
    robot: Robot,
    pile: Pile,
    plan: PickPlan,
    scale: ScaleModel,
    rng: np.random.Generator,
    *,
    experiment: str,
    trial: int,
    seed: int,
    material,
    strategy_name: str,
    discard_empty: bool,
    target_mass_g: float | None = None,
) -> TrialRecord:
    """Execute ``plan`` on a settled ``pile`` and measure it; the pile is left as the pick left it."""
    world = robot.world
    wall_start, sim_start, physics_start = time.perf_counter(), world.sim_time, world.physics_wall
    floor = pile.container.floor_z
    pile_top = pile.top_z()
    pile_speed = float(pile.speeds().max())
    escaped_before = pile.escaped()  # an item the forming pile lost (a strand rolled off the open area) is not the pick's doing
    robot.set_plate_surface(plate_surface(material.friction, material.plate_friction), material.squash_stiffness, material.squash_damping)
    monitor = PenetrationMonitor(robot, pile.bodies)
    grip_step = cfg.sim.time_step / cfg.sim.grip_substeps
    every = max(1, round(cfg.sim.wake_check_time / grip_step))
    keep_awake = cfg.sim.rest_margin is None or cfg.sim.rest_after is None
    rest_after = None if keep_awake else max(1, round(cfg.sim.rest_after / cfg.sim.wake_check_time))
    resting = RestingItems(
        robot.client, pile.bodies, [robot.body], cfg.sim.wake_travel * MM, every,
        rest_after=rest_after, rest_below=pile_top, wake_force=cfg.sim.wake_force,
        hold_shape=lambda bodies: material.command_joints(robot.client, bodies),
    )
    world.retimed.append(resting.release_resting_joints)  # after the pile's own callback has commanded every motor
    if cfg.sim.rest_margin is not None:
        resting.rest(out_of_reach(pile, plan, robot.plates, cfg.sim.rest_margin * MM))

    def after() -> None:
        monitor()
        resting()

    bottom = floor + cfg.robot.tip_clearance * MM

    def descend() -> None:
        robot.move_vertical(bottom, cfg.robot.lower_speed, after=after)

    approach(robot, cfg, plan, pile_top, bottom)
    phases = [time.perf_counter()]
    if not cfg.sim.grip_refine_descent:
        descend()  # at the pile's step; the grip's settings come in at the bottom
    with world.refined(cfg.sim.grip_refinement):
        if cfg.sim.grip_refine_descent:
            descend()
        else:
            robot.step(world.steps_for(cfg.sim.grip_erp_ramp), after=after)  # the plates still while the ERP rises
        insertion_depth = robot.tool_pose()[0][2] - floor
        if plan.spread_width is not None:
            robot.open_to(plan.spread_width, after=after)
        engaged = len(between_plates(robot, pile.bodies))
        phases.append(time.perf_counter())
        robot.close(after=after)
        wrist_give = robot.wrist_give()
        final_aperture = robot.aperture()
        phases.append(time.perf_counter())
        robot.move_vertical(pile_top + cfg.robot.lift_height * MM, cfg.robot.lift_speed, after=after)
        robot.step(world.steps_for(cfg.robot.hold_time), after=after)
        lifted = lifted_items(robot, pile, pile_top)
        force = float(np.mean(robot.plate_normal_force()))  # inside: the engine reports impulse / current step
    phases.append(time.perf_counter())
    index = {b: i for i, b in enumerate(pile.bodies)}
    true_mass = float(sum(pile.masses[index[b]] for b in lifted.bodies))
    speeds = pile.speeds()
    reasons = []
    if pile_speed >= cfg.sim.settle_speed:
        reasons.append(f"the pile had not settled: an item moved at {pile_speed:.3f} m/s when the pick began")
    if not np.all(np.isfinite(speeds)) or speeds.max() > cfg.sim.blowup_speed:
        reasons.append(f"physics blow-up: an item moved at {np.nanmax(speeds):.1f} m/s")
    if escaped_before:
        reasons.append(f"{escaped_before} item(s) had left the container before the pick, as its pile formed")
    escaped = pile.escaped(ignore=lifted.bodies) - escaped_before
    if escaped > 0:
        reasons.append(f"{escaped} item(s) left the container during the pick")
    hold_bound = HOLD_PENETRATION_BOUND * material.thinnest_feature
    if lifted.worst_plate_overlap > hold_bound:
        reasons.append(f"a lifted item overlaps a plate by {lifted.worst_plate_overlap / MM:.3f} mm (> {hold_bound / MM:.3f} mm)")
    pass_bound = PASS_THROUGH_BOUND * material.thinnest_feature
    if monitor.worst > pass_bound:
        reasons.append(f"plate penetration {monitor.worst / MM:.3f} mm during the pick (> {pass_bound / MM:.3f} mm)")
    reading = scale.read(true_mass * 1e3, rng)
    plan_row = plan.as_row()
    return TrialRecord(
        experiment=experiment,
        trial=trial,
        seed=seed,
        strategy=strategy_name,
        material=material.name,
        protrusion_length_mm=material.protrusion_length_mm,
        pile_mass_g=material.pile_mass,
        aperture_mm=plan.aperture / MM,
        target_mass_g=target_mass_g,
        picked_mass_g=reading,
        true_mass_g=true_mass * 1e3,
        n_lifted=len(lifted.bodies),
        n_between=len(lifted.between),
        n_entangled=len(lifted.entangled),
        valid=not reasons,
        discarded=discard_empty and not lifted.bodies,
        invalid_reason="; ".join(reasons),
        pile_speed_ms=pile_speed,
        max_penetration_mm=monitor.worst / MM,
        hold_penetration_mm=lifted.worst_plate_overlap / MM,
        max_item_overlap_mm=lifted.worst_item_overlap / MM,
        awake_items=resting.most_awake,
        woken_items=resting.woken,
        final_aperture_mm=final_aperture / MM,
        tip_height_mm=insertion_depth / MM,
        wrist_give_mm=wrist_give / MM,
        n_engaged=engaged,
        plate_force_n=force,
        wall_s=time.perf_counter() - wall_start,
        sim_s=world.sim_time - sim_start,
        physics_s=world.physics_wall - physics_start,
        lower_wall_s=phases[1] - phases[0],
        close_wall_s=phases[2] - phases[1],
        lift_wall_s=phases[3] - phases[2],
        **plan_row,
    )

