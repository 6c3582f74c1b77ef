"""Soft parts of an item: the cloth patch's mesh, and an item's cloth found and mapped back to it."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from pbtangle.config import SimConfig
from pbtangle.sim import soft
from pbtangle.sim.client import physics_client


@pytest.fixture
def patches(tmp_path, monkeypatch):
    monkeypatch.setattr(soft, "PATCH_DIR", tmp_path / "patches")
    return tmp_path / "patches"


def test_a_patch_is_a_flat_grid_whose_first_row_is_its_root(patches):
    path = soft.patch_mesh(0.012, 0.004, along=4, across=3)
    mesh = trimesh.load(path, process=False)
    assert path.parent == patches and mesh.vertices.shape == (12, 3) and len(mesh.faces) == 2 * 3 * 2
    assert np.allclose(mesh.vertices[:, 0], 0.0)  # in the x = 0 plane
    assert np.allclose(mesh.bounds, [[0.0, -0.002, 0.0], [0.0, 0.002, 0.012]])
    assert np.allclose(mesh.vertices[:3, 2], 0.0) and np.allclose(mesh.vertices[:3, 1], [-0.002, 0.0, 0.002])
    assert np.isclose(mesh.area, 0.012 * 0.004)  # no fold, no gap, no overlap


def test_a_patch_is_written_once_per_size(patches):
    first = soft.patch_mesh(0.01, 0.003, 3, 2)
    written = first.stat().st_mtime_ns
    assert soft.patch_mesh(0.01, 0.003, 3, 2) == first and first.stat().st_mtime_ns == written
    longer = soft.patch_mesh(0.011, 0.003, 3, 2)
    assert longer != first
    assert {p.name for p in patches.iterdir()} == {first.name, longer.name}  # no partial files left behind


def test_an_item_s_cloth_is_found_and_mapped_back_to_it(patches):
    with physics_client(SimConfig(), deformable=True) as client:
        box = client.createCollisionShape(client.GEOM_BOX, halfExtents=[0.01, 0.01, 0.01])
        bare, leafy = (client.createMultiBody(0.01, box, basePosition=[x, 0, 0.1]) for x in (0.0, 0.1))
        cloth = client.loadSoftBody(str(soft.patch_mesh(0.02, 0.01, 3, 3)), basePosition=[0.1, 0, 0.12], mass=0.001)
        soft.attach(client, leafy, [cloth])
        soft.attach(client, bare, [])  # nothing to record
        assert soft.attached(client, bare) == [] and soft.attached(client, leafy) == [cloth]
        assert soft.owners(client, [bare, leafy]) == {bare: bare, leafy: leafy, cloth: leafy}
        assert soft.attached_points(client, bare).shape == (0, 3)
        points = soft.attached_points(client, leafy)
        assert points.shape == (9, 3) and np.allclose(points, soft.nodes(client, cloth))
        assert np.allclose(points[:, 0], 0.1) and np.allclose([points[:, 2].min(), points[:, 2].max()], [0.12, 0.14])
