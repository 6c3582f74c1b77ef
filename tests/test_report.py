"""Reports on synthetic job and multirun directories: tables, CSV, plots, statistics, CLI, callback."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import fields
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf
from scipy import stats

from pbtangle.report import (
    Layout,
    LAYOUTS,
    ReportCallback,
    ReportError,
    compare_samples,
    comparisons,
    load_results,
    main,
    write_report,
)
from pbtangle.skill import MODEL_FILE, make_model
from pbtangle.trial import TrialRecord

COLUMNS = [f.name for f in fields(TrialRecord)] + ["code_version"]  # as pbtangle.experiment appends them
PNG = b"\x89PNG\r\n\x1a\n"

# E3-like: kept masses per (strategy, l); each job also has one invalid and one discarded trial.
E3_MASSES = {
    ("fp", 6): [1.0, 2.0, 3.0, 4.0, 5.0],
    ("snp", 6): [2.0, 2.1, 2.2, 2.3, 2.4],
    ("fp", 10): [2.0, 4.0, 6.0, 8.0, 10.0],
    ("snp", 10): [3.0, 3.2, 3.4, 3.6, 3.8],
}


def write_job(directory: Path, masses, config: dict, *, invalid=(), discarded=(), **conditions) -> None:
    """A job directory as pbtangle.experiment leaves it: trials.csv with TrialRecord's columns, and run.json."""
    directory.mkdir(parents=True)
    base = {
        "experiment": "default",
        "seed": 0,
        "strategy": "fp",
        "material": "staples",
        "protrusion_length_mm": 10.0,
        "pile_mass_g": 60.0,
        "aperture_mm": 40.0,
        "target_mass_g": None,
        "discarded": False,
        "invalid_reason": "",
        "code_version": "test",
    } | conditions
    rows = []
    for trial, mass in enumerate([*masses, *invalid, *discarded]):
        is_invalid = len(masses) <= trial < len(masses) + len(invalid)
        row = dict.fromkeys(COLUMNS) | base | {"trial": trial, "picked_mass_g": mass, "true_mass_g": mass}
        row |= {"valid": not is_invalid, "discarded": trial >= len(masses) + len(invalid)}
        row["invalid_reason"] = "plate penetration" if is_invalid else ""
        rows.append(row)
    pd.DataFrame(rows, columns=COLUMNS).to_csv(directory / "trials.csv", index=False)
    (directory / "run.json").write_text(json.dumps({"config": config, "seed": 0, "code_version": "test"}))


def e3_sweep(root: Path, paired: bool = True) -> Path:
    config = {"experiment": {"name": "e3"}, "paired": paired}
    for number, ((strategy, length), masses) in enumerate(E3_MASSES.items()):
        write_job(
            root / f"{number}_strategy={strategy},material.protrusion_length={length}",
            masses,
            config,
            invalid=[100.0],
            discarded=[0.0],
            experiment="e3",
            strategy=strategy,
            protrusion_length_mm=float(length),
        )
    return root


@pytest.fixture(scope="module")
def e3_report(tmp_path_factory):
    root = e3_sweep(tmp_path_factory.mktemp("multirun"))
    return root, write_report(root)


def test_all_trials_load_into_one_frame_with_job_and_conditions(tmp_path):
    results = load_results(e3_sweep(tmp_path))
    trials = results.trials
    assert len(trials) == 4 * 7 and results.experiment == "e3"
    assert trials["job"].nunique() == 4 and trials["job"].str.startswith("0_strategy=fp").any()
    assert trials["paired"].all()
    assert trials["kept"].sum() == 4 * 5  # neither the invalid nor the discarded trials
    assert {"strategy", "material", "protrusion_length_mm", "aperture_mm", "pile_mass_g", "target_mass_g"} <= set(trials)


def test_a_single_job_directory_is_a_report_too(tmp_path):
    write_job(tmp_path / "job", [1.0, 3.0], {"experiment": None})
    report = write_report(tmp_path / "job")
    assert report == tmp_path / "job" / "report" / "report.md"
    summary = pd.read_csv(report.parent / "summary.csv")
    assert summary["picked_mass_g_mean"].tolist() == [2.0]


def test_report_writes_markdown_csv_and_pngs(e3_report):
    root, report = e3_report
    assert report == root / "report" / "report.md"
    for name in ["summary.csv", "table.csv", "comparisons.csv", "all_trials.csv"]:
        assert (report.parent / name).stat().st_size > 0
    assert (report.parent / "picked_mass.png").read_bytes().startswith(PNG)
    text = report.read_text()
    assert "# pbtangle report: E3" in text and "does SnP make picking more consistent than FP?" in text
    assert "![picked mass per condition](picked_mass.png)" in text


def test_summary_has_the_means_sds_and_invalid_counts_of_each_condition(e3_report):
    root, report = e3_report
    summary = pd.read_csv(report.parent / "summary.csv")
    assert len(summary) == 4
    for (strategy, length), masses in E3_MASSES.items():
        row = summary[(summary["strategy"] == strategy) & (summary["protrusion_length_mm"] == length)].iloc[0]
        assert row["picked_mass_g_mean"] == pytest.approx(np.mean(masses))
        assert row["picked_mass_g_sd"] == pytest.approx(np.std(masses, ddof=1))
        assert (row["n"], row["n_invalid"], row["n_discarded"]) == (5, 1, 1)


def test_e3_table_has_pl_rows_and_strategy_columns_in_numeric_order(e3_report):
    root, report = e3_report
    table = pd.read_csv(report.parent / "table.csv")
    assert list(table.columns) == ["l (mm)", "fp", "snp"]
    assert table["l (mm)"].tolist() == [6, 10]  # numeric order, not text order
    assert table.loc[0, "fp"] == f"3.000 ± {np.std([1, 2, 3, 4, 5], ddof=1):.3f} (5)"
    assert "| 3.000 ± 1.581 (5) |" in report.read_text()


def test_comparisons_pair_fp_with_snp_at_each_pl_and_use_matched_trials(e3_report):
    root, report = e3_report
    compared = pd.read_csv(report.parent / "comparisons.csv")
    assert list(zip(compared["within"], compared["a"], compared["b"])) == [("l = 6 mm", "fp", "snp"), ("l = 10 mm", "fp", "snp")]
    first = compared.iloc[0]
    assert first["difference"] == pytest.approx(2.2 - 3.0)
    assert first["n_pairs"] == 5 and 0.0 < first["wilcoxon_p"] <= 1.0
    assert first["levene_p"] < 0.05  # s.d. 1.58 against 0.16


def test_conditions_on_different_piles_are_never_matched(tmp_path):
    # within one strategy, l = 6 and l = 10 mm are different staples, so different piles, even when paired
    layout = Layout(title="by PL", rows=("strategy",), columns="protrusion_length_mm")
    compared = comparisons(load_results(e3_sweep(tmp_path)).trials, layout)
    assert len(compared) == 2 and (compared["n_pairs"] == 0).all() and compared["wilcoxon_p"].isna().all()


def test_unpaired_runs_get_no_wilcoxon(tmp_path):
    compared = comparisons(load_results(e3_sweep(tmp_path, paired=False)).trials, LAYOUTS["e3"])
    assert len(compared) == 2 and (compared["n_pairs"] == 0).all() and compared["wilcoxon_p"].isna().all()


def test_e1_table_has_aperture_rows_and_protrusion_columns(tmp_path):
    config = {"experiment": {"name": "e1"}}
    for number, (material, w, masses) in enumerate(
        [("plastic_herb", 20.0, [4.0, 5.0]), ("plastic_herb", 40.0, [8.0, 9.0]), ("plastic_herb_bare", 20.0, [2.0, 2.0]), ("plastic_herb_bare", 40.0, [5.0, 6.0])]
    ):
        write_job(tmp_path / f"{number}", masses, config, experiment="e1", material=material, aperture_mm=w)
    table = pd.read_csv(write_report(tmp_path).parent / "table.csv")
    assert list(table.columns) == ["w (mm)", "plastic_herb (with protrusions)", "plastic_herb_bare (without protrusions)"]
    assert table.iloc[1].tolist() == [40, "8.500 ± 0.707 (2)", "5.500 ± 0.707 (2)"]


def test_e1_mean_pl_that_follows_from_the_material_adds_no_rows(tmp_path):
    config = {"experiment": {"name": "e1"}}
    for number, (material, length) in enumerate([("plastic_herb", 15.0), ("plastic_herb_bare", 0.0)]):
        write_job(tmp_path / f"{number}", [4.0, 5.0], config, experiment="e1", material=material, protrusion_length_mm=length)
    report = write_report(tmp_path)
    table = pd.read_csv(report.parent / "table.csv")
    assert list(table.columns) == ["w (mm)", "plastic_herb (with protrusions)", "plastic_herb_bare (without protrusions)"]
    assert len(pd.read_csv(report.parent / "comparisons.csv")) == 1  # with against without, at the one aperture


def test_e6_reports_picking_error_training_picks_and_the_model(tmp_path):
    config = {"experiment": {"name": "e6"}}
    w = [20.0, 20.0, 30.0, 30.0, 40.0, 40.0]
    m = [4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    for number, (aperture, masses) in enumerate([(20.0, m[:2]), (30.0, m[2:4]), (40.0, m[4:])]):
        write_job(tmp_path / f"train{number}", masses, config, experiment="e6", strategy="gi", material="plastic_herb", aperture_mm=aperture)
    write_job(tmp_path / "gi", [9.0, 11.0, 12.0], config, experiment="e6", strategy="gi", material="plastic_herb", target_mass_g=10.0)
    write_job(tmp_path / "snp", [10.0, 10.5, 9.5], config, experiment="e6", strategy="snp", material="plastic_herb", target_mass_g=10.0)
    model = make_model("linear").fit(w, m, "plastic_herb")
    model.save(tmp_path / MODEL_FILE)
    report = write_report(tmp_path)
    summary = pd.read_csv(report.parent / "summary.csv").set_index("strategy")
    assert summary.loc["gi", "picking_error_g_mean"] == pytest.approx(4.0 / 3.0)  # |10-9|, |10-11|, |10-12|
    assert summary.loc["gi", "percentage_error_mean"] == pytest.approx(40.0 / 3.0)
    assert summary.loc["snp", "picking_error_g_sd"] == pytest.approx(np.std([0.0, 0.5, 0.5], ddof=1))
    table = pd.read_csv(report.parent / "table.csv")
    assert {"gi: PE (g)", "snp: PE (g)", "gi: picked mass (g)", "snp: PE (%)"} <= set(table.columns)
    assert table.loc[0, "gi: PE (g)"].startswith("1.333 ± 0.577 (3)")
    training = pd.read_csv(report.parent / "training_table.csv")
    assert training["w (mm)"].tolist() == [20, 30, 40]
    assert (report.parent / "picking_error.png").read_bytes().startswith(PNG)
    models = pd.read_csv(report.parent / "models.csv")
    assert models.loc[0, "trained on"] == "plastic_herb"
    assert models.loc[0, "standard error (g)"] == pytest.approx(model.standard_error_g, abs=5e-4)
    compared = pd.read_csv(report.parent / "comparisons.csv")
    assert compared.loc[0, "measure"] == "PE (g)"


def test_unknown_experiment_falls_back_to_one_row_per_condition(tmp_path):
    for w, masses in [(30.0, [1.0, 2.0]), (8.0, [3.0, 5.0])]:
        write_job(tmp_path / f"w{w:g}", masses, {"experiment": None}, aperture_mm=w)
    report = write_report(tmp_path)
    table = pd.read_csv(report.parent / "table.csv")  # 8 before 30: numeric order, not text order
    assert table.to_dict("list") == {"w (mm)": [8, 30], "picked mass (g)": ["4.000 ± 1.414 (2)", "1.500 ± 0.707 (2)"]}
    assert "# pbtangle report\n" in report.read_text()


def test_a_sweep_over_any_setting_reports_one_condition_per_value(tmp_path):
    for press, masses in [(3.0, [1.0, 2.0, 1.5]), (10.0, [3.0, 4.0, 3.6])]:
        write_job(tmp_path / f"p{press:g}", masses, {"robot": {"press_limit": press}, "trials": 3, "paired": True})
    report = write_report(tmp_path)
    table = pd.read_csv(report.parent / "table.csv")
    assert table.to_dict("list") == {"robot.press_limit": [3, 10], "picked mass (g)": ["1.500 ± 0.500 (3)", "3.533 ± 0.503 (3)"]}
    compared = pd.read_csv(report.parent / "comparisons.csv")
    assert compared.loc[0, "n_pairs"] == 3  # the mount's press does not shape the pile: trial i met the same one


def test_settings_that_follow_from_a_condition_or_count_trials_are_not_conditions(tmp_path):
    for number, (material, stem, trials) in enumerate([("plastic_herb", 120.0, 3), ("plastic_herb_bare", 110.0, 5)]):
        config = {"material": {"name": material, "stem_length": stem}, "trials": trials, "paired": True}
        write_job(tmp_path / str(number), [1.0, 2.0], config, material=material)
    assert not [c for c in load_results(tmp_path).trials.columns if "." in c]


def test_a_swept_setting_that_shapes_the_pile_is_never_matched(tmp_path):
    for friction in (0.4, 0.6):
        write_job(tmp_path / f"f{friction}", [1.0, 2.0, 3.0], {"material": {"friction": friction}, "paired": True})
    compared = pd.read_csv(write_report(tmp_path).parent / "comparisons.csv")
    assert compared["compared"].tolist() == ["material.friction"] and compared.loc[0, "n_pairs"] == 0


def test_conditions_without_enough_valid_trials_do_not_break_the_report(tmp_path):
    write_job(tmp_path / "a", [], {}, invalid=[1.0, 2.0], strategy="fp")
    write_job(tmp_path / "b", [2.0], {}, strategy="snp")
    report = write_report(tmp_path)
    table = pd.read_csv(report.parent / "table.csv").set_index("strategy")
    assert table.loc["fp", "picked mass (g)"] == "no valid trials"
    assert table.loc["snp", "picked mass (g)"] == "2.000 (1)"
    compared = pd.read_csv(report.parent / "comparisons.csv")
    assert compared.loc[0, "note"] == "no valid trials" and math.isnan(compared.loc[0, "welch_p"])


def test_clearly_different_means_give_small_p_values_and_a_ci_around_the_difference():
    rng = np.random.default_rng(0)
    a, b = rng.normal(1.0, 0.3, 30), rng.normal(3.0, 0.3, 30)
    result = compare_samples(a, b)
    assert result.welch_p < 1e-10 and result.mannwhitney_p < 1e-8
    assert result.ci_low < b.mean() - a.mean() < result.ci_high and result.ci_low > 1.5
    assert result.levene_p > 0.05 and result.note == ""


def test_clearly_different_spreads_are_found_by_levene_and_brown_forsythe():
    rng = np.random.default_rng(1)
    result = compare_samples(rng.normal(2.0, 0.2, 40), rng.normal(2.0, 2.0, 40))
    assert result.levene_p < 1e-4 and result.brown_forsythe_p < 1e-4


def test_levene_centres_on_the_mean_and_brown_forsythe_on_the_median():
    rng = np.random.default_rng(4)
    a, b = rng.lognormal(0.0, 1.0, 25), rng.lognormal(0.0, 0.6, 25)  # skewed, as picked masses are
    result = compare_samples(a, b)
    assert result.levene_p == pytest.approx(stats.levene(a, b, center="mean").pvalue)
    assert result.brown_forsythe_p == pytest.approx(stats.levene(a, b, center="median").pvalue)
    assert result.levene_p != pytest.approx(result.brown_forsythe_p)


def test_same_distribution_gives_no_significant_difference():
    rng = np.random.default_rng(2)
    result = compare_samples(rng.normal(2.0, 1.0, 40), rng.normal(2.0, 1.0, 40))
    assert result.welch_p > 0.05 and result.levene_p > 0.05 and result.ci_low < 0.0 < result.ci_high


def test_matched_trials_reveal_a_small_shift_that_unpaired_tests_miss():
    rng = np.random.default_rng(3)
    piles = rng.normal(5.0, 2.0, 30)  # pile-to-pile variation swamps the effect of the method
    a, b = piles, piles + 0.3 + rng.normal(0.0, 0.05, 30)
    result = compare_samples(a, b, matched=(a, b))
    assert result.n_pairs == 30 and result.wilcoxon_p < 1e-5 and result.welch_p > 0.3


@pytest.mark.parametrize(
    ("a", "b", "note"),
    [
        ([], [1.0, 2.0], "no valid trials"),
        ([1.0], [1.0, 2.0], "n too small"),
        ([1.0, 2.0], [1.5, 3.0], "n too small for spread tests (< 3)"),
        ([2.0, 2.0, 2.0], [2.0, 2.0, 2.0], "all values equal"),
    ],
)
def test_small_or_degenerate_samples_give_nan_and_a_note(a, b, note):
    result = compare_samples(a, b)
    assert result.note == note
    assert math.isnan(result.levene_p) and math.isnan(result.brown_forsythe_p)


def test_cli_writes_the_report_and_fails_cleanly_without_trials(e3_report, tmp_path):
    root, report = e3_report
    out = tmp_path / "cli"
    done = subprocess.run([sys.executable, "-m", "pbtangle.report", str(root), "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(out / "report.md")
    pd.testing.assert_frame_equal(pd.read_csv(out / "summary.csv"), pd.read_csv(report.parent / "summary.csv"))
    assert main([str(tmp_path / "empty")]) == 2


def test_load_refuses_a_directory_without_trials(tmp_path):
    with pytest.raises(ReportError, match="no trials.csv"):
        load_results(tmp_path)


def test_callback_writes_the_report_into_the_sweep_dir_when_the_multirun_ends(tmp_path):
    root = e3_sweep(tmp_path / "sweep")
    ReportCallback().on_multirun_end(OmegaConf.create({"hydra": {"sweep": {"dir": str(root)}}}))
    assert (root / "report" / "report.md").exists()


def test_the_report_names_every_code_version_its_rows_ran_with(tmp_path):
    root = e3_sweep(tmp_path)
    resumed = next(root.glob("0_*")) / "trials.csv"
    rows = pd.read_csv(resumed)
    rows.loc[rows.index[-2:], "code_version"] = "abc1234"  # two trials finished after a resume on newer code
    rows.to_csv(resumed, index=False)
    assert "code abc1234, test;" in write_report(root).read_text()
