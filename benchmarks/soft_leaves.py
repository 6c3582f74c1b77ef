"""Soft leaves against rigid ones: the cost and the stability of a small herb pile settling.

    python benchmarks/soft_leaves.py --material parsley --mass 5 --settle 1.0

Pours the same small pile three ways, in one process one after another: rigid leaves in
a plain world (the default), rigid leaves in a deformable world (what the world alone
costs), soft leaves (cloth patches, ``material.soft_leaves=true``).  It then steps the
pile ``--settle`` more simulated seconds and prints, for each: ms of physics per step
(pour and settle), whether the pour settled, the fastest stem point, the fastest leaf node
(finite differences every 10 steps: PyBullet reports no node speed), items out of the box,
how far the deepest leaf node lies below the floor and how many leaves sank into it
(a leaf passing into the 3 mm plate), the deepest contact of a leaf with a stem, and how far a
leaf root slipped from its anchor.  Measured figures: README.md, "Soft leaves".
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from pbtangle.config import SceneConfig, SimConfig
from pbtangle.materials.herbs import HerbMaterial
from pbtangle.materials.pile import body_speed, pour
from pbtangle.sim import soft
from pbtangle.sim.client import physics_client
from pbtangle.sim.scene import build_scene
from pbtangle.sim.world import World

BOX = SceneConfig(name="herb_box", box_inner=[180.0, 135.0, 70.0])  # SPEC 5, E1
HERBS = {  # the confs' means, natural variation kept (seed 0)
    "parsley": dict(
        name="parsley", strand_mass=2.0, strand_mass_sd=0.5, stem_length=175.0, stem_length_sd=37.5, stem_radius=1.25,
        stem_links=14, protrusions=9, protrusions_sd=2.0, protrusion_length=35.0, protrusion_length_sd=7.5,
        protrusion_length_min=20.0, leaf_shape="blade", protrusion_width=15.0, protrusion_thickness=0.5,
        stem_stiffness=38.0, protrusion_stiffness=1.6, friction=0.6, plate_friction=0.5, identical_strands=False,
    ),
    "wild_rocket": dict(
        name="wild_rocket", strand_mass=0.5, strand_mass_sd=0.15, stem_length=85.0, stem_length_sd=17.5, stem_radius=1.25,
        stem_links=8, protrusions=7, protrusions_sd=1.5, protrusion_length=10.0, protrusion_length_sd=2.5,
        protrusion_length_min=5.0, protrusion_angle=60.0, leaf_shape="blade", protrusion_width=6.0,
        protrusion_thickness=0.5, stem_stiffness=38.0, protrusion_stiffness=0.6, friction=0.6, plate_friction=0.5,
        identical_strands=False,
    ),
}


def anchored_roots(client, material: HerbMaterial, bodies: list[int]):
    """(cloth, parent link, body, root nodes in the parent link's frame) for every soft leaf."""
    roots = []
    across = 3
    for index, body in enumerate(bodies):
        leaves = [p for p in material.parts(material.strand(index))[1:] if p.shape != "stem"]
        for cloth, leaf in zip(soft.attached(client, body), leaves):
            roots.append((cloth, leaf.parent, body, local(client, body, leaf.parent, soft.nodes(client, cloth)[:across])))
    return roots


def local(client, body: int, link: int, points: np.ndarray) -> np.ndarray:
    frame = client.getBasePositionAndOrientation(body) if link < 0 else client.getLinkState(body, link, computeForwardKinematics=1)[4:6]
    rotation = np.array(client.getMatrixFromQuaternion(frame[1])).reshape(3, 3)
    return (points - np.array(frame[0])) @ rotation


def run(material: HerbMaterial, deformable: bool, settle: float, sim: SimConfig) -> dict:
    with physics_client(sim, deformable) as client:
        world = World(client, sim)
        container = build_scene(client, BOX).container
        pile = pour(world, container, material, sim, np.random.default_rng(0))
        pour_ms = 1e3 * world.physics_wall / world.steps_for(world.sim_time)
        poured_settled = float(pile.speeds().max()) < sim.settle_speed
        roots = anchored_roots(client, material, pile.bodies)
        leaves = [r[0] for r in roots]
        owner = soft.owners(client, pile.bodies)
        previous = {c: soft.nodes(client, c) for c in leaves}
        stem_speed = leaf_speed = slip = sink = stem_contact = 0.0
        sunk = set()  # leaves with a node below the floor's surface by more than their half thickness
        wall, steps = world.physics_wall, world.steps_for(settle)
        for done in range(0, steps, 10):
            world.step(10)
            stem_speed = max(stem_speed, max(body_speed(client, b) for b in pile.bodies))
            for cloth, link, body, rest in roots:
                now = soft.nodes(client, cloth)
                leaf_speed = max(leaf_speed, float(np.linalg.norm(now - previous[cloth], axis=1).max()) / (10 * sim.time_step))
                previous[cloth] = now
                slip = max(slip, float(np.linalg.norm(local(client, body, link, now[: len(rest)]) - rest, axis=1).max()))
                sink = max(sink, container.floor_z - float(now[:, 2].min()))
                if now[:, 2].min() < container.floor_z - material.protrusion_thickness * 1e-3 / 2:
                    sunk.add(cloth)
            for cloth in leaves:
                for cp in client.getContactPoints(bodyA=cloth):
                    if owner.get(cp[2]) in pile.bodies and cp[2] not in leaves:
                        stem_contact = max(stem_contact, -cp[8])
        settle_ms = 1e3 * (world.physics_wall - wall) / steps
        finite = all(np.isfinite(soft.nodes(client, c)).all() for c in leaves)
        return dict(
            strands=len(pile.bodies), leaves=len(leaves), pour_sim_s=world.sim_time - settle, pour_ms=pour_ms,
            settle_ms=settle_ms, poured_settled=poured_settled, escaped=pile.escaped(), stem_speed=stem_speed,
            leaf_speed=leaf_speed, finite=finite, sink_mm=sink * 1e3, sunk=len(sunk), stem_contact_mm=stem_contact * 1e3, slip_mm=slip * 1e3,
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--material", choices=sorted(HERBS), default="parsley")
    parser.add_argument("--mass", type=float, default=5.0, help="g of herbs")
    parser.add_argument("--settle", type=float, default=1.0, help="s simulated after the pour")
    parser.add_argument("--settle-max", type=float, default=2.0, help="s a pour may take to settle (sim.settle_max_time)")
    args = parser.parse_args()
    sim = SimConfig(settle_max_time=args.settle_max)
    rigid = HerbMaterial(**HERBS[args.material], pile_mass=args.mass)
    cases = [("rigid leaves", rigid, False), ("rigid, deformable world", rigid, True),
             ("soft leaves", dataclasses.replace(rigid, soft_leaves=True), True)]
    results = {}
    for label, material, deformable in cases:
        results[label] = r = run(material, deformable, args.settle, sim)
        print(
            f"{label:24s} {r['strands']} strands, {r['leaves']} soft leaves; pour {r['pour_sim_s']:.2f} s sim at {r['pour_ms']:.2f} ms/step "
            f"(settled: {r['poured_settled']}); settle {r['settle_ms']:.2f} ms/step; fastest stem {r['stem_speed']:.3f} m/s, "
            f"leaf node {r['leaf_speed']:.3f} m/s; finite {r['finite']}; escaped {r['escaped']}; leaf below floor {r['sink_mm']:.2f} mm ({r['sunk']} leaves); "
            f"leaf-stem overlap {r['stem_contact_mm']:.2f} mm; root slip {r['slip_mm']:.3f} mm",
            flush=True,
        )
    base = results["rigid leaves"]
    for label in list(results)[1:]:
        print(f"{label}: {results[label]['pour_ms'] / base['pour_ms']:.1f}x (pour), "
              f"{results[label]['settle_ms'] / base['settle_ms']:.1f}x (settled) the ms/step of rigid leaves")


if __name__ == "__main__":
    main()
