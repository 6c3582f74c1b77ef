"""Calibration against the rig: the losses, the presets, the sweep report, and a real two-evaluation search."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import asdict

import numpy as np
import optuna
import pandas as pd
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from pbtangle.calibration import (
    CALIBRATION_FILE,
    herbs_fit,
    loss_bootstrap,
    rig_data,
    score,
    staples_fit,
    write_calibration_report,
    write_evaluation,
)
from pbtangle.pooled_search import condition_means

RIG = rig_data()
STAPLES = RIG["staples_e2"]
HERBS = RIG["plastic_herbs_e1"]


def exact_sample(mean: float, sd: float, n: int = 12) -> np.ndarray:
    """``n`` values whose mean and sample s.d. are exactly ``mean`` and ``sd``."""
    z = np.random.default_rng(0).normal(size=n)
    z = (z - z.mean()) / z.std(ddof=1)
    return mean + sd * z


def trials(rows: list[tuple[dict, np.ndarray]]) -> pd.DataFrame:
    """A trials frame like load_results gives: one block of kept picks per condition."""
    frames = [pd.DataFrame({"picked_mass_g": values, **condition}) for condition, values in rows]
    frame = pd.concat(frames, ignore_index=True)
    frame["valid"], frame["discarded"], frame["kept"] = True, False, True
    return frame


def staple_trials(scale_mean=1.0, scale_sd=1.0) -> pd.DataFrame:
    return trials(
        [({"protrusion_length_mm": float(l)}, exact_sample(m * scale_mean, s * scale_sd)) for l, (m, s) in STAPLES["picked_mass_g"].items()]
    )


def test_the_rig_data_file_states_its_source_and_holds_spec_6():
    assert "SPEC.md section 6" in RIG["source"] and RIG["version"] >= 1
    assert STAPLES["picked_mass_g"][10] == [3.184, 1.729]
    assert HERBS["variance_ratio"] == 1.76


def test_the_rig_itself_scores_zero_and_passes():
    fit = staples_fit(staple_trials(), STAPLES)
    assert fit.loss == pytest.approx(0.0, abs=1e-9)
    assert fit.passed
    assert fit.summary["peak_protrusion_length_mm"] == 10


def test_means_beyond_the_tolerance_fail_and_cost_more_than_within():
    within, beyond = staples_fit(staple_trials(1.10), STAPLES), staples_fit(staple_trials(1.30), STAPLES)
    assert within.passed and not beyond.passed
    assert beyond.loss > within.loss > 0
    assert beyond.rows[0]["mean_error"] == pytest.approx(0.30)


def test_a_peak_at_the_wrong_length_fails_even_with_every_figure_close():
    frame = staple_trials()
    frame.loc[frame["protrusion_length_mm"] == 12, "picked_mass_g"] += 0.4  # 12 mm now beats 10 mm by ~0.2 g
    fit = staples_fit(frame, STAPLES)
    assert fit.summary["peak_protrusion_length_mm"] == 12
    assert not fit.passed and fit.loss > 1.0


def test_conditions_without_picks_give_a_finite_loss_that_fails():
    frame = staple_trials()
    frame = frame[frame["protrusion_length_mm"] != 6]
    fit = staples_fit(frame, STAPLES)
    assert math.isfinite(fit.loss) and not fit.passed
    assert fit.rows[0]["n"] == 0


def test_the_loss_interval_narrows_with_more_picks_and_repeats_exactly():
    many = staple_trials(0.8)
    few = many.groupby("protrusion_length_mm").head(3).reset_index(drop=True)
    wide, narrow = loss_bootstrap(few, "staples_e2", resamples=200), loss_bootstrap(many, "staples_e2", resamples=200)
    assert loss_bootstrap(few, "staples_e2", resamples=200) == wide
    assert wide["se"] > 2 * narrow["se"] > 0
    assert wide["low"] < score(few, "staples_e2").loss < wide["high"]


def test_the_loss_interval_resamples_within_each_condition_only():
    """Identical picks within each PL: every resample is the same pile of figures, so no spread.

    Pooled across conditions, resampling would mix PLs and spread the loss.
    """
    same = trials([({"protrusion_length_mm": float(l)}, np.full(3, m)) for l, (m, _) in STAPLES["picked_mass_g"].items()])
    spread = loss_bootstrap(same, "staples_e2", resamples=50)
    assert spread["se"] == pytest.approx(0.0, abs=1e-9)
    assert spread["low"] == pytest.approx(score(same, "staples_e2").loss) == pytest.approx(spread["high"])


def test_one_trial_per_condition_gives_no_spread_rather_than_an_error():
    one = staple_trials().groupby("protrusion_length_mm").head(1).reset_index(drop=True)
    spread = loss_bootstrap(one, "staples_e2")
    assert spread["se"] == 0.0 and spread["low"] == spread["high"] == score(one, "staples_e2").loss


def herb_trials(ratio: float, with_higher: bool = True) -> pd.DataFrame:
    rows = []
    for w in (20.0, 40.0, 60.0):
        base = 2.0 + w / 20
        rows.append(({"material": "plastic_herb_bare", "aperture_mm": w}, exact_sample(base, 1.0)))
        rows.append(({"material": "plastic_herb", "aperture_mm": w}, exact_sample(base + (0.5 if with_higher else -0.5), math.sqrt(ratio))))
    return trials(rows)


def test_herbs_pass_with_higher_means_and_the_rig_variance_ratio():
    fit = herbs_fit(herb_trials(1.76), HERBS)
    assert fit.passed and fit.loss == pytest.approx(0.0, abs=1e-9)
    assert fit.summary["variance_ratio"] == pytest.approx(1.76)


def test_herb_conditions_pool_as_material_and_aperture_without_a_rig_mean():
    means = condition_means(asdict(herbs_fit(herb_trials(1.76), HERBS)))
    assert [m["condition"] for m in means[:2]] == ["with protrusions, w = 20 mm", "bare, w = 20 mm"]
    assert [m["mean_g"] for m in means[:2]] == pytest.approx([3.5, 3.0]) and means[0]["n"] == 12
    assert len(means) == 6 and all(math.isnan(m["rig_mean_g"]) for m in means)


def test_herbs_fail_when_bare_strands_pick_more_or_the_spread_is_off():
    assert not herbs_fit(herb_trials(1.76, with_higher=False), HERBS).passed
    off = herbs_fit(herb_trials(1.0), HERBS)
    assert not off.passed and off.summary["variance_ratio_error"] == pytest.approx(1 / 1.76 - 1)


def test_an_unknown_target_is_named():
    with pytest.raises(ValueError, match="experiment.calibration.target"):
        score(staple_trials(), "nonsense")


def write_job(directory, frame: pd.DataFrame) -> None:
    for length, group in frame.groupby("protrusion_length_mm"):
        job = directory / f"l{length:g}"
        job.mkdir(parents=True)
        group.assign(target_mass_g=np.nan, code_version="test").drop(columns="kept").to_csv(job / "trials.csv", index=False)


def test_the_sweep_report_shows_the_objective_traces_and_best_fit(tmp_path):
    for number, (scale, friction) in enumerate([(1.5, 0.4), (1.05, 0.5), (0.7, 0.6)]):
        job = tmp_path / str(number)
        write_job(job, staple_trials(scale))
        write_evaluation(job, "staples_e2", {"material.friction": friction}, resamples=50)
    record = json.loads((tmp_path / "1" / CALIBRATION_FILE).read_text())
    assert record["parameters"] == {"material.friction": 0.5} and record["passed"]
    report = write_calibration_report(tmp_path)
    text = report.read_text()
    assert "Best: evaluation `1`" in text and "material.friction: 0.5" in text
    assert "3.184 ± 1.729" in text  # the rig column
    assert 0 < record["loss_bootstrap"]["low"] < record["loss_bootstrap"]["high"]
    assert f"interval {record['loss_bootstrap']['low']:.3g}" in text
    for name in ("objective.png", "parameters.png", "fit.png", "evaluations.csv"):
        assert (report.parent / name).stat().st_size > 0


@pytest.mark.parametrize("name, target, count", [("calibrate_staples", "staples_e2", 4), ("calibrate_herbs", "plastic_herbs_e1", 10)])
def test_presets_search_real_fields_over_the_rig_conditions(compose_config, name, target, count):
    cfg = compose_config([f"experiment={name}"], with_hydra=True)
    assert cfg.experiment.calibration.target == target and target in RIG
    assert len(cfg.experiment.calibration.conditions) == count
    assert cfg.hydra.sweeper._target_.endswith("OptunaSweeper") and cfg.hydra.sweeper.direction == "minimize"
    for key in cfg.hydra.sweeper.params:
        assert OmegaConf.select(cfg, key) is not None, key
    sampler = instantiate(cfg.hydra.sweeper.sampler)
    assert isinstance(sampler, optuna.samplers.TPESampler) and sampler._constant_liar  # parallel draws spread out
    for overrides in cfg.experiment.calibration.conditions.values():
        condition = compose_config([f"experiment={name}", *overrides])
        for override in overrides:
            key, value = override.split("=")
            if key == "material":
                assert condition.material.name == value
            else:
                assert float(OmegaConf.select(condition, key)) == float(value)


def test_the_staple_search_shakes_each_pile_for_the_rig_s_full_10_s(compose_config):
    """The duration is the rig's, not searched: compressed, no parameter set put the peak at 10 mm."""
    cfg = compose_config(["experiment=calibrate_staples"], with_hydra=True)
    assert cfg.scene.vibration_sim_time == cfg.scene.vibration_time == 10.0
    assert "scene.vibration_sim_time" not in cfg.hydra.sweeper.params


def test_a_search_continued_in_a_second_sweep_dir_reports_as_one(tmp_path):
    for sweep, scales in (("first", [1.5, 0.7]), ("second", [1.05])):
        for number, scale in enumerate(scales):
            job = tmp_path / sweep / str(number)
            write_job(job, staple_trials(scale))
            write_evaluation(job, "staples_e2", {"material.friction": scale / 2}, resamples=50)
    older = tmp_path / "first" / "0" / CALIBRATION_FILE  # scored before evaluations recorded their interval
    older.write_text(json.dumps({k: v for k, v in json.loads(older.read_text()).items() if k != "loss_bootstrap"}))
    report = write_calibration_report([tmp_path / "first", tmp_path / "second"], tmp_path / "report")
    evaluations = pd.read_csv(report.parent / "evaluations.csv")
    assert evaluations["job"].tolist() == ["first/0", "first/1", "second/0"]
    assert evaluations["loss_se"].isna().tolist() == [True, False, False]
    assert "Best: evaluation `second/0`" in report.read_text()


def test_a_two_evaluation_search_runs_and_reports(tmp_path):
    """Tiny 1.5 g piles shaken 0.05 s, one pick per PL: the machinery end to end, not a calibration.

    The study is kept in a database, as a search continued in a later run keeps it.
    """
    sweep, storage = tmp_path / "sweep", f"sqlite:///{tmp_path / 'study.db'}"
    command = [
        sys.executable, "-m", "pbtangle", "experiment=calibrate_staples", "trials_scale=0.05", "material.pile_mass=1.5",
        "scene.vibration_sim_time=0.05", "hydra.sweeper.n_trials=2", "hydra.sweeper.n_jobs=1", f"hydra.sweep.dir={sweep}", f"pile_cache={tmp_path / 'piles'}",
        f"hydra.sweeper.storage={storage}",
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    evaluations = pd.read_csv(sweep / "calibration_report" / "evaluations.csv")
    assert len(evaluations) == 2 and evaluations["loss"].notna().all()
    assert evaluations["material.friction"].between(0.4, 0.6).all()
    for job in ("0", "1"):
        assert sorted(p.name for p in (sweep / job).glob("l*")) == ["l10", "l12", "l6", "l8"]
    assert (sweep / "optimization_results.yaml").exists()
    study = optuna.load_study(study_name="calibrate_staples_10s", storage=storage)
    assert np.allclose(sorted(trial.value for trial in study.trials), sorted(evaluations["loss"]))
