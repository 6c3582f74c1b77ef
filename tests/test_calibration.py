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
    condition_means,
    herbs_fit,
    load_evaluations,
    loss_bootstrap,
    pooled_conditions,
    pooled_lines,
    rig_data,
    score,
    staples_fit,
    write_calibration_report,
    write_evaluation,
)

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


def write_staple_record(job, parameters: dict, means: dict, picks: int) -> None:
    """A calibration.json as staples_fit writes it, with the given mean per PL over ``picks`` kept picks."""
    rows = [
        {"protrusion_length_mm": float(l), "n": picks, "n_trials": picks, "mean_g": means[l], "sd_g": 1.0,
         "rig_mean_g": m, "rig_sd_g": s, "mean_error": 0.0, "sd_error": 0.0}
        for l, (m, s) in STAPLES["picked_mass_g"].items()
    ]
    job.mkdir(parents=True)
    record = {"parameters": parameters, "target": "staples_e2", "loss": 1.0, "passed": False, "rows": rows, "summary": {}}
    (job / CALIBRATION_FILE).write_text(json.dumps(record))


INTERCEPTS = {6: 1.0, 8: 1.5, 10: 1.2, 12: 1.4}
PARAMETERS = ["material.friction", "material.restitution"]


def synthetic_search(directory, l6_slope: float = 0.0) -> pd.DataFrame:
    """30 evaluations whose means are intercept + 2 g per unit friction (+ ``l6_slope`` at l = 6 mm only), 3 picks of s.d. 1 g."""
    rng = np.random.default_rng(1)
    for number in range(30):
        friction, restitution = rng.uniform(0.4, 0.6), rng.uniform(0.0, 0.3)
        means = {
            l: a + (2.0 + (l6_slope if l == 6 else 0.0)) * (friction - 0.5) + rng.normal(0.0, 1.0 / np.sqrt(3))
            for l, a in INTERCEPTS.items()
        }
        write_staple_record(directory / str(number), {"material.friction": friction, "material.restitution": restitution}, means, 3)
    return load_evaluations([directory])


def test_pooling_the_evaluations_recovers_each_condition_and_each_parameter_effect(tmp_path):
    evaluations = synthetic_search(tmp_path)
    pooled = pooled_conditions(evaluations, PARAMETERS, best=0)
    assert pooled.picks == 30 * 4 * 3 and abs(pooled.residual_sd_g - 1.0) < 0.2
    effects = pooled.effects.set_index("parameter")
    span = np.ptp(evaluations["material.friction"])
    for name, truth in (("material.friction", 2.0 * span), ("material.restitution", 0.0)):
        assert abs(effects.at[name, "effect_g"] - truth) < 3 * effects.at[name, "effect_se_g"], name
    assert 0.1 < effects.at["material.friction", "effect_se_g"] < 0.6
    centre = evaluations["material.friction"].mean()
    assert pooled.reference == "l = 10 mm"  # the rig's highest mean
    for (_, row), (l, truth) in zip(pooled.conditions.iterrows(), INTERCEPTS.items()):
        assert abs(row["centre_g"] - (truth + 2.0 * (centre - 0.5))) < 3 * row["centre_se_g"], row["condition"]
        assert row["picks"] == 90 and row["rig_mean_g"] == STAPLES["picked_mass_g"][l][0]
        assert row["rig_minus_reference_g"] == pytest.approx(STAPLES["picked_mass_g"][l][0] - STAPLES["picked_mass_g"][10][0])
        if l != 10:
            assert abs(row["minus_reference_g"] - (truth - INTERCEPTS[10])) < 3 * row["minus_reference_se_g"], l
    # the best evaluation's prediction moves from the centre by each effect times its own offset in spans
    best = pooled.conditions["best_g"] - pooled.conditions["centre_g"]
    offsets = (evaluations.loc[0, PARAMETERS] - evaluations[PARAMETERS].mean()) / np.ptp(evaluations[PARAMETERS], axis=0)
    assert np.allclose(best, (effects.loc[PARAMETERS, "effect_g"] * offsets).sum())
    # no parameter changes the pattern here, and the F tests do not claim one
    assert pooled.interactions_p > 0.05 and (pooled.interactions["p"] > 0.05).all()
    # too few evaluations to fit 4 conditions and 2 parameters: no surrogate, and the report says so
    assert pooled_conditions(evaluations.iloc[:1], PARAMETERS, best=0) is None
    few = tmp_path / "few"
    write_staple_record(few / "0", {"material.friction": 0.5, "material.restitution": 0.1}, INTERCEPTS, 3)
    assert "Too few evaluations for the pooled surrogate" in write_calibration_report(few).read_text()


def test_a_parameter_that_changes_the_pattern_across_conditions_shows_as_an_interaction(tmp_path):
    """Friction lifts l = 6 mm by 20 g more per unit than the rest: its difference from l = 10 mm moves across the span."""
    evaluations = synthetic_search(tmp_path, l6_slope=20.0)
    pooled = pooled_conditions(evaluations, PARAMETERS, best=0)
    changes = pooled.interactions.set_index(["parameter", "condition"])
    span = np.ptp(evaluations["material.friction"])
    for (parameter, condition), row in changes.iterrows():
        truth = 20.0 * span if (parameter, condition) == ("material.friction", "l = 6 mm") else 0.0
        assert abs(row["change_g"] - truth) < 3 * row["change_se_g"], (parameter, condition)
    assert changes.loc["material.friction", "p"].iloc[0] < 1e-3 and pooled.interactions_p < 1e-3
    assert changes.loc["material.restitution", "p"].iloc[0] > 0.05
    text = write_calibration_report(tmp_path).read_text()
    assert "### Does any parameter change the pattern?" in text and "| l = 6 mm − l = 10 mm (g)" in text
    # 3 evaluations (12 means) fit each parameter's 3 slopes alone (9 coefficients), not both at once (12)
    three = pooled_conditions(evaluations.iloc[:3], PARAMETERS, best=0)
    assert three.interactions is not None and three.interactions_p is None
    assert "All parameters' slopes at once: cannot be fitted" in "\n".join(pooled_lines(three))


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
    """Tiny 1.5 g piles, one pick per PL: the machinery end to end, not a calibration.

    The study is kept in a database, as a search continued in a later run keeps it.
    """
    sweep, storage = tmp_path / "sweep", f"sqlite:///{tmp_path / 'study.db'}"
    command = [
        sys.executable, "-m", "pbtangle", "experiment=calibrate_staples", "trials_scale=0.05", "material.pile_mass=1.5",
        "hydra.sweeper.n_trials=2", "hydra.sweeper.n_jobs=1", f"hydra.sweep.dir={sweep}", f"pile_cache={tmp_path / 'piles'}",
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
    study = optuna.load_study(study_name="calibrate_staples", storage=storage)
    assert np.allclose(sorted(trial.value for trial in study.trials), sorted(evaluations["loss"]))
