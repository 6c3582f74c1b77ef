"""The scenes: the staple box on the scale, and the open herb area with its re-forming box."""

from __future__ import annotations

import numpy as np
import pytest

from pbtangle.config import ConfigError, SceneConfig, SimConfig, resolve
from pbtangle.sim.client import physics_client
from pbtangle.sim.scene import build_scene, container_for

SIM = SimConfig()


def test_herb_area_composes_with_the_e1_box_and_takes_the_e4_box(compose_config):
    scene = resolve(compose_config(["scene=herb_area", "material=plastic_herb"])).scene
    assert (scene.kind, scene.area, scene.reform_box) == ("open_area", [300.0, 250.0], [180.0, 135.0, 70.0])  # SPEC 5, E1
    e4 = resolve(compose_config(["scene=herb_area", "scene.reform_box=[185,135,45]"])).scene
    assert e4.reform_box == [185.0, 135.0, 45.0]  # SPEC 5, E4-E5
    assert resolve(compose_config()).scene.reform_box is None  # staple_box unchanged


@pytest.mark.parametrize(
    ("override", "field"),
    [
        ("scene.reform_box=[180,0,70]", "reform_box"),
        ("scene.reform_box=[180,135]", "reform_box"),
        ("scene.reform_box=[320,135,70]", "reform_box"),  # wider than the area
        ("scene.reform_box=null", "reform_box"),
        ("scene.area=[300,-1]", "area"),
        ("scene.reform_tip_angle=80", "reform_tip_angle"),
        ("scene.kind=tray", "kind"),
    ],
)
def test_a_bad_herb_area_names_the_field(compose_config, override, field):
    with pytest.raises(ConfigError, match=rf"^scene\.{field}: "):
        resolve(compose_config(["scene=herb_area", override]))


def test_a_staple_box_with_a_reform_box_names_the_field():
    with pytest.raises(ConfigError, match=r"^scene\.reform_box: "):
        SceneConfig(name="staple_box", reform_box=[180.0, 135.0, 70.0])


def herb_area(**overrides) -> SceneConfig:
    return SceneConfig(**{"name": "herb_area", "kind": "open_area", "reform_box": [180.0, 135.0, 70.0], **overrides})


def test_the_open_area_is_the_picking_container():
    cfg = herb_area()
    container = container_for(cfg)
    assert container.inner[:2] == pytest.approx([0.30, 0.25])
    assert container.floor_z == pytest.approx(cfg.table_height + cfg.area_board * 1e-3)
    on_area = np.array([[0.65 + 0.14, 0.12, container.floor_z + 0.001], [0.65, 0.0, container.floor_z + 0.05]])
    off_area = np.array([[0.65 + 0.16, 0.0, container.floor_z + 0.001], [0.65, 0.0, cfg.table_height + 0.001]])
    assert container.contains(on_area).all() and not container.contains(off_area, margin=0.002).any()


def test_staple_box_scene_is_unchanged():
    with physics_client(SIM) as client:
        scene = build_scene(client, SceneConfig(name="staple_box"))
        assert scene.reform is None and len(scene.bodies) == 4
        assert scene.container.inner == pytest.approx([0.128, 0.106, 0.020])


@pytest.mark.parametrize("box", [[180.0, 135.0, 70.0], [185.0, 135.0, 45.0]])
def test_reform_box_parks_out_of_the_way_and_tips_clear_of_the_area(box):
    cfg = herb_area(reform_box=box)
    with physics_client(SIM) as client:
        scene = build_scene(client, cfg)
        reform = scene.reform
        assert reform is not None and len(scene.bodies) == 3
        area_z = scene.container.floor_z
        parked = client.getAABB(reform.body, reform.joint)
        assert parked[1][2] < -0.1  # under the floor: neither the camera nor the gripper meet it
        reform.place(client)
        upright = client.getAABB(reform.body, reform.joint)
        assert upright[0][2] > area_z and upright[1][2] - upright[0][2] == pytest.approx((box[2] + 3.0) * 1e-3, abs=1e-3)
        assert reform.inside(client, reform.container.centre[None] + [0.0, 0.0, 0.01]).all()
        assert not reform.inside(client, scene.container.centre[None] + [0.0, 0.0, 0.01]).any()
        for angle in np.linspace(0.0, reform.tip_angle, 10):
            client.resetJointState(reform.body, reform.joint, angle)
            lowest = client.getAABB(reform.body, reform.joint)[0][2]
            assert lowest >= area_z + cfg.reform_clearance * 1e-3 - 2e-3  # AABB margin
        reform.stow(client)
        assert client.getAABB(reform.body, reform.joint)[1][2] < -0.1 and reform.angle(client) == 0.0
