"""Experiments made of steps: child runs, model fits between them, and skips with reasons."""

from __future__ import annotations

import json
import threading
import time

import pandas as pd
import pytest
from omegaconf import OmegaConf

from pbtangle import suite
from pbtangle.config import ConfigError, resolve
from pbtangle.skill import load_model
from pbtangle.suite import SUITE_FILE, dependencies, fit_part, run_suite
from pbtangle.trial import TrialRecord

COLUMNS = list(TrialRecord.__dataclass_fields__)


def write_picks(directory, strategy, apertures, masses):
    directory.mkdir(parents=True)
    rows = [dict.fromkeys(COLUMNS) | {"trial": i, "strategy": strategy, "aperture_mm": w, "picked_mass_g": m,
                                      "true_mass_g": m, "valid": True, "discarded": False, "seed": 0, "experiment": "e6_mass_skill",
                                      "material": "plastic_herb", "protrusion_length_mm": 0.0, "pile_mass_g": 30.0}
            for i, (w, m) in enumerate(zip(apertures, masses))]
    pd.DataFrame(rows).to_csv(directory / "trials.csv", index=False)


def test_a_fit_step_saves_the_model_of_the_picks_it_selects(tmp_path):
    write_picks(tmp_path / "train" / "0_gi", "gi", [20, 20, 40, 40], [1.0, 1.2, 3.0, 3.2])
    write_picks(tmp_path / "train" / "1_snp", "snp", [20, 20, 40, 40], [0.5, 0.7, 1.5, 1.7])
    step = {"results": "train", "where": {"strategy": "snp"}, "model": "m_snp", "material": "plastic_herb"}
    path = fit_part(step, tmp_path, tmp_path / "models", "linear")
    model = load_model(path)
    assert model.slope == pytest.approx(0.05) and model.material == "plastic_herb"


def test_a_refused_fit_is_recorded_and_the_parts_needing_it_skip(compose_config, tmp_path):
    write_picks(tmp_path / "train" / "0_gi", "gi", [20, 20, 40, 40], [3.0, 3.2, 1.0, 1.2])  # mass falls with w
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "m_gi.json").write_text("{}")  # a stale model from an earlier run must not be used
    run = resolve(compose_config([f"models_dir={tmp_path / 'models'}"]))
    parts = [
        {"fit": {"results": "train", "where": {"strategy": "gi"}, "model": "m_gi", "material": "plastic_herb"}},
        {"run": "e6_target_plastic_herb", "needs": ["m_gi"]},
    ]
    run_suite(run, parts, [], [], tmp_path)
    outcomes = json.loads((tmp_path / SUITE_FILE).read_text())
    assert [o["status"] for o in outcomes] == ["refused", "skipped"]
    assert "increase" in outcomes[0]["reason"] and "m_gi" in outcomes[1]["reason"]
    assert not (tmp_path / "e6_target_plastic_herb").exists()


def test_a_run_step_is_the_preset_run_as_a_child_sweep(compose_config, tmp_path):
    run = resolve(compose_config(["trials_scale=0.01", f"pile_cache={tmp_path / 'piles'}", f"models_dir={tmp_path / 'models'}"]))
    tiny = ["material.pile_mass=1.5", "scene.vibration_sim_time=0.02", "hydra.sweeper.params={material.protrusion_length:'8,10'}"]
    report = run_suite(run, [{"run": "e2_protrusion_length"}], [], tiny, tmp_path / "out")
    files = sorted((tmp_path / "out" / "e2_protrusion_length").rglob("trials.csv"))
    assert len(files) == 2
    assert sorted(pd.concat(map(pd.read_csv, files))["protrusion_length_mm"]) == [8.0, 10.0]
    assert report.exists() and "E2" in report.read_text()


def test_each_part_waits_only_for_what_it_depends_on(compose_config):
    parts = OmegaConf.to_container(compose_config(["experiment=e6_mass_skill"]).experiment.parts)
    parts.append({"run": "e7_transfer", "needs": ["made_elsewhere"]})  # e.g. inside another suite: waits for all
    assert dependencies(parts) == [set(), {0}, {0}, {1, 2}, set(), {4}, {4}, {5, 6}, set(range(8))]
    with pytest.raises(ConfigError, match="neither a 'run' nor a 'fit'"):  # refused before any part runs
        dependencies([{"run": "e1_protrusions"}, {"plot": "e1_protrusions"}])


def test_independent_parts_run_at_once_and_a_failure_stops_new_ones(compose_config, tmp_path, monkeypatch):
    spans, lock = {}, threading.Lock()

    def fake_run_part(name, directory, overrides):
        with lock:
            spans[name] = [time.monotonic(), None]
        failing = name == "e3_snp_consistency"
        time.sleep(0.05 if failing else 0.3)  # it fails while its neighbour still runs, whatever the scheduling
        spans[name][1] = time.monotonic()
        if failing:
            raise ConfigError(f"experiment.parts: {name} failed")

    monkeypatch.setattr(suite, "run_part", fake_run_part)
    monkeypatch.setattr(suite, "write_report", lambda output: output / "report.md")  # no picks to report
    run = resolve(compose_config([f"models_dir={tmp_path / 'models'}"]))
    parts = [{"run": "e1_protrusions"}, {"run": "e2_protrusion_length"}]
    run_suite(run, parts, [], [], tmp_path / "both", workers=2)
    assert spans["e2_protrusion_length"][0] < spans["e1_protrusions"][1]  # overlapped
    spans.clear()
    parts = [{"run": "e3_snp_consistency"}, {"run": "e4_collision_free"}, {"run": "e5_spread_direction"}]
    with pytest.raises(ConfigError, match="e3_snp_consistency failed"):
        run_suite(run, parts, [], [], tmp_path / "failing", workers=2)
    assert spans["e4_collision_free"][1] is not None  # the part running beside it finished
    assert "e5_spread_direction" not in spans  # and nothing started after the failure


def test_a_suite_needs_at_least_one_worker(compose_config, tmp_path):
    run = resolve(compose_config([f"models_dir={tmp_path / 'models'}"]))
    with pytest.raises(ConfigError, match="experiment.workers"):
        run_suite(run, [{"run": "e1_protrusions"}], [], [], tmp_path, workers=0)


def test_a_part_s_own_sweep_limit_replaces_the_suite_s(compose_config, tmp_path, monkeypatch):
    """Smoke keeps 2 values of each axis, but E6 needs 3 apertures for a fit's 3 training picks."""
    started = {}
    monkeypatch.setattr("pbtangle.suite.run_part", lambda name, directory, overrides: started.setdefault(name, overrides))
    monkeypatch.setattr("pbtangle.suite.write_report", lambda output: output)  # nothing ran, so nothing to report
    run = resolve(compose_config(["sweep_limit=2", f"models_dir={tmp_path / 'models'}"]))
    run_suite(run, [{"run": "e2_protrusion_length"}, {"run": "e6_train_wild_rocket", "sweep_limit": 3}], ["sweep_limit=2"], [], tmp_path)
    assert "sweep_limit=2" in started["e2_protrusion_length"]
    assert "material.protrusion_length:'6,8'" in started["e2_protrusion_length"][-1]
    assert "sweep_limit=3" in started["e6_train_wild_rocket"] and "sweep_limit=2" not in started["e6_train_wild_rocket"]
    assert "gripper.aperture:'20,30,40'" in started["e6_train_wild_rocket"][-1]


def test_a_training_part_keeps_the_apertures_a_fit_needs_under_a_smaller_limit(compose_config, tmp_path, monkeypatch):
    """E6's smoke picks at one target mass (sweep_limit 1), but its training keeps 3 apertures (``min_sweep``)."""
    started = {}
    monkeypatch.setattr("pbtangle.suite.run_part", lambda name, directory, overrides: started.setdefault(name, overrides))
    monkeypatch.setattr("pbtangle.suite.write_report", lambda output: output)
    run = resolve(compose_config(["sweep_limit=1", f"models_dir={tmp_path / 'models'}"]))
    parts = [{"run": "e6_train_plastic_herb", "min_sweep": 3}, {"run": "e2_protrusion_length", "min_sweep": 3}, {"run": "e1_protrusions"}]
    run_suite(run, parts, ["sweep_limit=1"], [], tmp_path)
    assert "gripper.aperture:'20,30,40'" in started["e6_train_plastic_herb"][-1] and "sweep_limit=3" in started["e6_train_plastic_herb"]
    assert "material.protrusion_length:'6,8,10'" in started["e2_protrusion_length"][-1]
    assert "gripper.aperture:'20'" in started["e1_protrusions"][-1] and "sweep_limit=1" in started["e1_protrusions"]


def test_a_part_s_own_overrides_follow_the_suite_s_and_yield_to_the_command_line(compose_config, tmp_path, monkeypatch):
    """Smoke grips its herb parts more cheaply than its staple parts; what the user typed still wins."""
    started = {}
    monkeypatch.setattr("pbtangle.suite.run_part", lambda name, directory, overrides: started.setdefault(name, overrides))
    monkeypatch.setattr("pbtangle.suite.write_report", lambda output: output)
    run = resolve(compose_config([f"models_dir={tmp_path / 'models'}"]))
    parts = [{"run": "e1_protrusions", "overrides": ["sim.grip_substeps=4", "robot.lift_height=40"]}, {"run": "e2_protrusion_length"}]
    run_suite(run, parts, ["robot.lift_height=60"], ["robot.lift_height=20"], tmp_path)
    herbs, staples = started["e1_protrusions"], started["e2_protrusion_length"]
    assert herbs.index("robot.lift_height=20") < herbs.index("robot.lift_height=40") < herbs.index("robot.lift_height=60")
    assert "sim.grip_substeps=4" in herbs and "sim.grip_substeps=4" not in staples
