"""The trial loop's choices that need no physics: pairing seeds, the job's aperture, the results file."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pbtangle.config import ConfigError, resolve
from pbtangle.experiment import (
    CODE_VERSION_VARIABLE,
    append_row,
    code_version,
    finished_trials,
    job_aperture,
    pile_key,
    run_trials,
    summary,
    trial_seed,
)
from pbtangle.skill import make_model


def test_paired_trials_share_their_seed_across_conditions(compose_config):
    fp = resolve(compose_config(["strategy=fp"]))
    snp = resolve(compose_config(["strategy=snp", "gripper.aperture=30"]))
    assert trial_seed(fp, 3) == trial_seed(snp, 3)
    assert trial_seed(fp, 3) != trial_seed(fp, 4)


def test_unpaired_trials_draw_their_own_seed_per_condition(compose_config):
    fp = resolve(compose_config(["strategy=fp", "paired=false"]))
    snp = resolve(compose_config(["strategy=snp", "paired=false"]))
    again = resolve(compose_config(["strategy=fp", "paired=false"]))
    assert trial_seed(fp, 3) != trial_seed(snp, 3)
    assert trial_seed(fp, 3) == trial_seed(again, 3)  # still reproducible


def test_a_pile_is_named_by_what_shapes_it_and_numbers_by_value(compose_config):
    base = pile_key(resolve(compose_config(["material.pile_mass=60"])))
    assert pile_key(resolve(compose_config(["material.pile_mass=60.0"]))) == base
    assert pile_key(resolve(compose_config(["material.pile_mass=60", "strategy=snp", "sim.grip_substeps=4"]))) == base
    resting = ["sim.rest_margin=10", "sim.wake_travel=1", "sim.wake_check_time=0.001", "sim.rest_after=0.05", "sim.wake_force=0.05"]
    assert pile_key(resolve(compose_config(["material.pile_mass=60", *resting]))) == base  # rules of the pick only
    plates = ["material.plate_friction=0.3", "+material.squash_stiffness=1e6", "+material.squash_damping=10"]
    assert pile_key(resolve(compose_config(["material.pile_mass=60", *plates]))) == base  # how items meet the plates
    assert pile_key(resolve(compose_config(["material.pile_mass=61"]))) != base
    assert pile_key(resolve(compose_config(["material.pile_mass=60", "seed=1"]))) != base


def test_a_target_mass_takes_its_aperture_from_the_saved_model(compose_config, tmp_path):
    model = make_model("linear").fit([20, 20, 40, 40, 60, 60], [1.0, 1.2, 2.0, 2.2, 3.0, 3.2], material="plastic_herb")
    path = model.save(tmp_path / "m.json")
    run = resolve(compose_config(["target_mass=2.1", f"skill.model={path}"]))
    assert job_aperture(run) == pytest.approx(40.0, abs=0.5)
    assert job_aperture(resolve(compose_config(["gripper.aperture=25"]))) == 25.0


def test_a_target_mass_without_a_model_stops_naming_the_field(compose_config, tmp_path):
    with pytest.raises(ConfigError, match="skill.model"):
        resolve(compose_config(["target_mass=10"]))
    run = resolve(compose_config(["target_mass=10", f"skill.model={tmp_path / 'missing.json'}"]))
    with pytest.raises(ConfigError, match="skill.model: cannot read"):
        job_aperture(run)


def test_a_missing_model_stops_the_job_before_any_pile_forms(compose_config, tmp_path):
    cfg = compose_config(["target_mass=10", f"skill.model={tmp_path / 'missing.json'}", f"pile_cache={tmp_path / 'piles'}"])
    with pytest.raises(ConfigError, match="skill.model: cannot read"):
        run_trials(cfg, tmp_path / "job", progress=False)
    assert not (tmp_path / "piles").exists() and not (tmp_path / "job" / "trials.csv").exists()


def test_the_job_summary_says_what_became_of_trials_not_kept():
    empty = pd.DataFrame({"valid": [True], "discarded": [True], "picked_mass_g": [0.0], "max_penetration_mm": [0.07]})
    assert summary(empty).startswith("no kept trials: 0 invalid, 1 discarded (lifted nothing")
    mixed = pd.DataFrame(
        {"valid": [True, True, False], "discarded": [False, False, False], "picked_mass_g": [1.0, 2.0, 0.0], "max_penetration_mm": [0.07, 0.1, 0.5]}
    )
    assert summary(mixed).startswith("picked mass 1.500 +- 0.707 g over 2 kept trials (1 invalid, 0 discarded")


def test_a_resumed_results_file_keeps_its_rows_when_the_columns_change(tmp_path):
    results = tmp_path / "trials.csv"
    append_row(results, {"trial": 0, "picked_mass_g": 1.5})  # an older version's columns
    append_row(results, {"trial": 1, "picked_mass_g": 2.0, "pile_speed_ms": 0.001})
    append_row(results, {"trial": 2, "picked_mass_g": 0.5, "pile_speed_ms": 0.002})
    table = pd.read_csv(results)
    assert table["trial"].tolist() == [0, 1, 2] and table["picked_mass_g"].tolist() == [1.5, 2.0, 0.5]
    assert np.isnan(table["pile_speed_ms"][0]) and table["pile_speed_ms"][1:].tolist() == [0.001, 0.002]
    assert finished_trials(results) == {0, 1, 2}


def test_a_results_file_left_empty_by_a_killed_job_holds_no_trial(tmp_path):
    results = tmp_path / "trials.csv"
    results.touch()
    assert finished_trials(results) == set()
    append_row(results, {"trial": 0, "picked_mass_g": 1.5})
    assert finished_trials(results) == {0}


def test_the_code_version_is_the_checkout_s_commit_unless_the_environment_names_it(monkeypatch):
    """A run from a copy without git (git archive, a cluster's staged code) records the commit it is given."""
    monkeypatch.delenv(CODE_VERSION_VARIABLE, raising=False)
    checkout = code_version()
    assert checkout and checkout != "abc1234"
    monkeypatch.setenv(CODE_VERSION_VARIABLE, "abc1234")
    assert code_version() == "abc1234"
