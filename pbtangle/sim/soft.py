"""Soft bodies attached to an item: cloth patches (soft leaves) and the item they belong to.

PyBullet simulates cloth only in a deformable world (``resetSimulation(RESET_USE_DEFORMABLE_WORLD)``,
see :func:`pbtangle.sim.client.physics_client`); a cloth is a body of its own, with its own
id, pinned by anchors to the link it grows from.  An item with cloth parts is still one
item: its multibody id is the item, and it lists its cloth ids in its body user data, so
that whoever reads an item's contacts, bounds or points (:mod:`pbtangle.trial`,
:mod:`pbtangle.materials.pile`) reaches the cloth through :func:`attached` and maps a cloth
back to its item with :func:`owners` -- a leaf lifted with its strand is that strand, and
its mass is the strand's (the item mass already includes it).

PHYSICS-NOTES.md: soft bodies are experimental; rigid bodies can pass through them, tiny
masses are unstable and meshes should stay small.  A patch here has a few nodes.
PyBullet 3.2.7 reports no node velocities, so an item's speed is its multibody's.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import trimesh
from pybullet_utils.bullet_client import BulletClient

ATTACHED_KEY = "pbtangle.soft_parts"  # body user data: the ids of the soft bodies that belong to this item
PATCH_DIR = Path(tempfile.gettempdir()) / "pbtangle-patches"


def patch_mesh(length: float, width: float, along: int, across: int) -> Path:
    """An .obj of a flat ``length`` x ``width`` m grid, ``along`` x ``across`` nodes, in the x = 0 plane.

    z runs along the length from 0 (the first ``across`` nodes: the root row) to
    ``length``; y across the width, centred.  Written once per size (atomically, so
    concurrent jobs never read half a file) and reused.
    """
    path = PATCH_DIR / f"patch-{along}x{across}-{round(length * 1e6)}x{round(width * 1e6)}um.obj"
    if path.exists():
        return path
    zs, ys = np.linspace(0.0, length, along), np.linspace(-width / 2, width / 2, across)
    vertices = np.array([[0.0, y, z] for z in zs for y in ys])
    faces = []
    for i in range(along - 1):
        for j in range(across - 1):
            k = i * across + j
            faces += [[k, k + 1, k + across + 1], [k, k + across + 1, k + across]]
    PATCH_DIR.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.name}.{os.getpid()}")
    trimesh.Trimesh(vertices, np.array(faces), process=False).export(partial, file_type="obj")
    os.replace(partial, path)
    return path


def attach(client: BulletClient, item: int, parts: list[int]) -> None:
    """Record ``parts`` (soft body ids) as belonging to ``item``."""
    if parts:
        client.addUserData(item, ATTACHED_KEY, " ".join(map(str, parts)))


def attached(client: BulletClient, item: int) -> list[int]:
    """The soft bodies that belong to ``item`` (none for an item without soft parts)."""
    data = client.getUserDataId(item, ATTACHED_KEY)
    return [] if data < 0 else [int(part) for part in client.getUserData(data).decode().split()]


def owners(client: BulletClient, items) -> dict[int, int]:
    """Every body id of ``items`` -- the items and their soft parts -- mapped to its item."""
    owner = {}
    for item in items:
        owner[item] = item
        owner.update((part, item) for part in attached(client, item))
    return owner


def nodes(client: BulletClient, soft: int) -> np.ndarray:
    """World positions of a soft body's simulated nodes, (n, 3)."""
    _, positions = client.getMeshData(soft, -1, flags=client.MESH_DATA_SIMULATION_MESH)
    return np.array(positions, dtype=float).reshape(-1, 3)


def attached_points(client: BulletClient, item: int) -> np.ndarray:
    """Every node of every soft part of ``item``, (n, 3) (empty for an item without soft parts)."""
    parts = attached(client, item)
    return np.concatenate([nodes(client, p) for p in parts]) if parts else np.empty((0, 3))
