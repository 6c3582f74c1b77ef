"""Calibration against the rig (SPEC 6): score simulated trials against the rig's data, and report a calibration sweep.

A calibration job (``experiment=calibrate_staples`` or ``calibrate_herbs``) runs the
rig's conditions with one set of material and physics parameters, then
:func:`score` turns its trials into a loss that the Optuna sweeper minimises.
The rig's data live in ``pbtangle/data/rig_calibration.yaml`` and nowhere else.

``python -m pbtangle.calibration PATH`` writes the report of a calibration sweep
(best fit against the rig, all evaluations pooled by :mod:`pbtangle.pooled_search`,
objective over the evaluations, parameter traces); :class:`CalibrationCallback` does so
when the sweep ends.

The losses are sums of squared relative errors in units of the acceptance
tolerance, so a loss near the number of terms means "about at the tolerance".
Each evaluation also records its loss's bootstrap interval over its own trials:
with a few picks per condition, two evaluations' losses can differ by chance alone.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from hydra.experimental.callback import Callback
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from omegaconf import DictConfig
from scipy.stats import bootstrap

from pbtangle.pooled_search import pooled_conditions, pooled_lines
from pbtangle.report import ReportError, cell, command_line, load_results, mean_sd, written

RIG_DATA = Path(__file__).parent / "data" / "rig_calibration.yaml"
CALIBRATION_FILE = "calibration.json"
REPORT_DIR = "calibration_report"
# A statistic the trials could not estimate (fewer than two kept picks) costs as much as
# being five tolerances off: bad, but finite, so the optimiser can still rank it.
MISSING = 5.0
# A rig ordering the simulation gets wrong (peak at the wrong PL, bare herbs picking
# more) costs one tolerance, plus how far it is wrong.
ORDER = 1.0
# Resamples for the loss's bootstrap: its s.e. to about 3 %, for 3.5 s of scoring (12 staple picks, one idle core).
BOOTSTRAP_RESAMPLES = 500
BOOTSTRAP_CONFIDENCE = 0.9


def rig_data(path: Path = RIG_DATA) -> dict:
    """The rig's calibration data (a versioned file that states its source)."""
    return yaml.safe_load(path.read_text())


@dataclass
class Fit:
    """How one evaluation's trials compare with the rig."""

    target: str
    loss: float
    passed: bool  # every figure within its tolerance, every ordering as on the rig
    rows: list[dict]  # one per rig condition: simulated and rig figures, relative errors
    summary: dict  # figures over all conditions (peak, variance ratio)


def relative(simulated: float, rig: float) -> float:
    """simulated / rig - 1, NaN where the simulation gave no figure."""
    return simulated / rig - 1.0 if math.isfinite(simulated) else math.nan


def term(error: float, tolerance: float) -> float:
    """Squared error in tolerances; :data:`MISSING` squared for an error that could not be measured."""
    return (error / tolerance) ** 2 if math.isfinite(error) else MISSING**2


def staples_fit(trials: pd.DataFrame, target: dict) -> Fit:
    """E2 on the rig: FP at 40 mm from 60 g; each PL's mean and s.d., and the peak PL."""
    rows, loss, passed = [], 0.0, True
    kept = trials[trials["kept"]]
    for length, (rig_mean, rig_sd) in sorted(target["picked_mass_g"].items()):
        group = kept.loc[np.isclose(kept["protrusion_length_mm"], float(length)), "picked_mass_g"]
        ran = trials[np.isclose(trials["protrusion_length_mm"], float(length))]
        mean, sd = mean_sd(group)
        mean_error, sd_error = relative(mean, rig_mean), relative(sd, rig_sd)
        loss += term(mean_error, target["mean_tolerance"]) + term(sd_error, target["sd_tolerance"])
        passed &= abs(mean_error) <= target["mean_tolerance"] and abs(sd_error) <= target["sd_tolerance"]
        rows.append(
            {
                "protrusion_length_mm": float(length),
                "n": int(len(group)),
                "n_trials": int(len(ran)),
                "mean_g": mean,
                "sd_g": sd,
                "rig_mean_g": rig_mean,
                "rig_sd_g": rig_sd,
                "mean_error": mean_error,
                "sd_error": sd_error,
            }
        )
    means = {row["protrusion_length_mm"]: row["mean_g"] for row in rows if math.isfinite(row["mean_g"])}
    peak = max(means, key=means.get) if means else math.nan
    rig_peak = float(target["peak_protrusion_length_mm"])
    if peak != rig_peak:
        top = means.get(peak, 0.0)
        shortfall = (top - means.get(rig_peak, 0.0)) / top if top > 0 else 1.0
        loss += ORDER + shortfall / target["mean_tolerance"]
        passed = False
    return Fit("staples_e2", float(loss), bool(passed), rows, {"peak_protrusion_length_mm": peak, "rig_peak_protrusion_length_mm": rig_peak})


def herbs_fit(trials: pd.DataFrame, target: dict) -> Fit:
    """E1 on the rig: with protrusions, a higher mean at every aperture and about 76 % more variance.

    The variance of each material is the mean of its per-aperture variances, so the
    apertures' different means do not count as spread.
    """
    kept = trials[trials["kept"]]
    rows, loss, passed = [], 0.0, True
    variances = {"plastic_herb": [], "plastic_herb_bare": []}
    for aperture in sorted(trials["aperture_mm"].unique()):
        row = {"aperture_mm": float(aperture)}
        for material, key in (("plastic_herb", "with"), ("plastic_herb_bare", "without")):
            group = kept.loc[(kept["material"] == material) & np.isclose(kept["aperture_mm"], aperture), "picked_mass_g"]
            row[f"n_{key}"] = int(len(group))
            row[f"mean_{key}_g"], row[f"sd_{key}_g"] = mean_sd(group)
            if math.isfinite(row[f"sd_{key}_g"]):
                variances[material].append(row[f"sd_{key}_g"] ** 2)
        gap = relative(row["mean_with_g"], row["mean_without_g"]) if math.isfinite(row["mean_without_g"]) else math.nan
        row["mean_gain"] = gap
        if not math.isfinite(gap):
            loss += MISSING**2
            passed = False
        elif gap <= 0:  # how far bare strands out-pick leafy ones, in the same 20 % units as the ratio
            loss += ORDER + (-gap / target["variance_ratio_tolerance"]) ** 2
            passed = False
        rows.append(row)
    with_var, without_var = (float(np.mean(v)) if v else math.nan for v in variances.values())
    ratio = with_var / without_var if math.isfinite(with_var) and without_var > 0 else math.nan
    ratio_error = relative(ratio, target["variance_ratio"])
    loss += term(ratio_error, target["variance_ratio_tolerance"])
    passed &= abs(ratio_error) <= target["variance_ratio_tolerance"]
    return Fit(
        "plastic_herbs_e1",
        float(loss),
        bool(passed),
        rows,
        {"variance_ratio": ratio, "rig_variance_ratio": target["variance_ratio"], "variance_ratio_error": ratio_error},
    )


FITS = {"staples_e2": staples_fit, "plastic_herbs_e1": herbs_fit}
# The columns that name one rig condition: the bootstrap resamples trials within each.
CONDITIONS = {"staples_e2": ["protrusion_length_mm"], "plastic_herbs_e1": ["material", "aperture_mm"]}


def score(trials: pd.DataFrame, target: str, data: dict | None = None) -> Fit:
    """The fit of ``trials`` (as :func:`pbtangle.report.load_results` gives them) to the rig's ``target``."""
    if target not in FITS:
        raise ReportError(f"experiment.calibration.target: {target!r} is not one of {sorted(FITS)}")
    return FITS[target](trials, (data or rig_data())[target])


def loss_bootstrap(trials: pd.DataFrame, target: str, resamples: int = BOOTSTRAP_RESAMPLES) -> dict:
    """The loss's sampling spread: each rig condition's trials resampled with replacement, the loss scored again.

    Kept or not is part of what is resampled, since a pick's validity is as much
    chance as its mass. Evaluations whose intervals overlap are not told apart by
    their trials; more trials per condition narrow the interval. Seeded, so the same
    trials always give the same interval.
    """
    data = rig_data()
    strata = list(trials.groupby(CONDITIONS[target]).indices.values())
    # A condition with one trial resamples to itself; scipy wants two or more, so it stays fixed.
    varied = [positions for positions in strata if len(positions) > 1]
    fixed = [positions for positions in strata if len(positions) == 1]

    def loss(*samples: np.ndarray) -> float:
        return score(trials.iloc[np.concatenate([*samples, *fixed])].reset_index(drop=True), target, data).loss

    if varied:
        result = bootstrap(
            varied, loss, n_resamples=resamples, vectorized=False, confidence_level=BOOTSTRAP_CONFIDENCE,
            method="percentile", rng=np.random.default_rng(0),
        )
        se, low, high = result.standard_error, result.confidence_interval.low, result.confidence_interval.high
    else:
        resamples, se, low, high = 0, 0.0, loss(), loss()
    return {"resamples": resamples, "confidence": BOOTSTRAP_CONFIDENCE, "se": float(se), "low": float(low), "high": float(high)}


def write_evaluation(directory: Path, target: str, parameters: dict, resamples: int = BOOTSTRAP_RESAMPLES) -> Fit:
    """Score the trials under ``directory`` and write calibration.json there (the sweep report reads it)."""
    trials = load_results(directory).trials
    fit = score(trials, target)
    spread = loss_bootstrap(trials, target, resamples=resamples)
    record = {"parameters": parameters} | asdict(fit) | {"loss_bootstrap": spread}
    (directory / CALIBRATION_FILE).write_text(json.dumps(record, indent=2, default=float))
    return fit


# --- the sweep's report ---------------------------------------------------------------

# The loss's bootstrap standard error and interval, as columns of the evaluations table.
LOSS_SPREAD = ("loss_se", "loss_low", "loss_high")


def load_evaluations(sweeps: list[Path]) -> pd.DataFrame:
    """One row per evaluation under the ``sweeps`` (in order): job, parameters, loss and its spread, passed, its calibration.json.

    A search continued over several runs (one Optuna database, a sweep dir per run)
    has a job 0 in each dir, so with more than one dir a job is named ``dir/number``.
    """
    rows = []
    for sweep in sweeps:
        files = sorted(sweep.glob(f"*/{CALIBRATION_FILE}"), key=lambda f: (len(f.parent.name), f.parent.name))
        if not files:
            raise ReportError(f"no {CALIBRATION_FILE} under {sweep}/*/")
        for file in files:
            record = json.loads(file.read_text())
            job = file.parent.name if len(sweeps) == 1 else f"{sweep.name}/{file.parent.name}"
            spread = record.get("loss_bootstrap", {})  # absent from evaluations scored before it existed
            interval = {column: spread.get(key, math.nan) for column, key in zip(LOSS_SPREAD, ("se", "low", "high"))}
            rows.append(
                {"job": job, **record["parameters"], "loss": record["loss"], **interval, "passed": record["passed"], "_record": record}
            )
    return pd.DataFrame(rows)


def plot_objective(evaluations: pd.DataFrame, path: Path) -> None:
    """Loss per evaluation with its bootstrap interval where recorded, and the best so far."""
    figure = Figure(figsize=(6.0, 3.5), layout="constrained")
    axes = figure.add_subplot()
    x = np.arange(len(evaluations))
    below = (evaluations["loss"] - evaluations["loss_low"]).clip(lower=0.0).fillna(0.0)
    above = (evaluations["loss_high"] - evaluations["loss"]).clip(lower=0.0).fillna(0.0)
    axes.errorbar(x, evaluations["loss"], [below, above], fmt="o", capsize=3, label="evaluation (bootstrap interval)")
    axes.plot(x, evaluations["loss"].cummin(), "-", label="best so far")
    axes.xaxis.set_major_locator(MaxNLocator(integer=True))
    axes.set_xlabel("evaluation")
    axes.set_ylabel("loss (squared errors in tolerances)")
    axes.set_yscale("log")
    axes.legend()
    figure.savefig(path, dpi=110)


def plot_parameters(evaluations: pd.DataFrame, parameters: list[str], path: Path) -> None:
    """Each parameter's value per evaluation, coloured by the loss."""
    figure = Figure(figsize=(6.0, 1.8 * max(1, len(parameters)) + 0.6), layout="constrained")
    x = np.arange(len(evaluations))
    for i, name in enumerate(parameters):
        axes = figure.add_subplot(len(parameters), 1, i + 1)
        points = axes.scatter(x, evaluations[name], c=np.log10(evaluations["loss"].clip(lower=1e-6)), cmap="viridis_r")
        axes.set_ylabel(name, fontsize="small")
        axes.xaxis.set_major_locator(MaxNLocator(integer=True))
    if parameters:
        axes.set_xlabel("evaluation")
        figure.colorbar(points, ax=figure.axes, label="log10 loss")
    figure.savefig(path, dpi=110)


def percent(error: float) -> str:
    """'+12%', or a dash where the simulation gave no figure."""
    return f"{error:+.0%}" if math.isfinite(error) else "-"


def spread_text(evaluation: pd.Series) -> str:
    """' (90% interval 40–95)' to follow a loss, or nothing where no interval was recorded."""
    if not math.isfinite(evaluation["loss_low"]):
        return ""
    return f" ({BOOTSTRAP_CONFIDENCE:.0%} interval {evaluation['loss_low']:.3g}–{evaluation['loss_high']:.3g})"


def fit_table(fit: dict) -> pd.DataFrame:
    """The best evaluation against the rig, one row per rig condition."""
    rows = pd.DataFrame(fit["rows"])
    if fit["target"] == "staples_e2":
        return pd.DataFrame(
            {
                "l (mm)": rows["protrusion_length_mm"].map("{:g}".format),
                "simulated, g": [cell(*values) for values in zip(rows["mean_g"], rows["sd_g"], rows["n"])],
                "rig, g": [f"{m:.3f} ± {s:.3f}" for m, s in zip(rows["rig_mean_g"], rows["rig_sd_g"])],
                "mean error": rows["mean_error"].map(percent),
                "s.d. error": rows["sd_error"].map(percent),
            }
        )
    return pd.DataFrame(
        {
            "w (mm)": rows["aperture_mm"].map("{:g}".format),
            "with protrusions, g": [cell(*values) for values in zip(rows["mean_with_g"], rows["sd_with_g"], rows["n_with"])],
            "without, g": [cell(*values) for values in zip(rows["mean_without_g"], rows["sd_without_g"], rows["n_without"])],
            "mean gain with protrusions": rows["mean_gain"].map(percent),
        }
    )


def plot_fit(fit: dict, path: Path) -> None:
    """The best evaluation's means ± s.d. beside the rig's (staples), or per material and aperture (herbs)."""
    rows = pd.DataFrame(fit["rows"])
    figure = Figure(figsize=(5.5, 3.8), layout="constrained")
    axes = figure.add_subplot()
    if fit["target"] == "staples_e2":
        x = rows["protrusion_length_mm"]
        axes.errorbar(x - 0.15, rows["rig_mean_g"], rows["rig_sd_g"], fmt="s", capsize=3, label="rig (SPEC 6)")
        axes.errorbar(x + 0.15, rows["mean_g"], rows["sd_g"].fillna(0.0), fmt="o", capsize=3, label="pbtangle")
        axes.set_xlabel("protrusion length l (mm)")
    else:
        x = rows["aperture_mm"]
        axes.errorbar(x - 0.5, rows["mean_with_g"], rows["sd_with_g"].fillna(0.0), fmt="o", capsize=3, label="with protrusions")
        axes.errorbar(x + 0.5, rows["mean_without_g"], rows["sd_without_g"].fillna(0.0), fmt="s", capsize=3, label="without")
        axes.set_xlabel("aperture w (mm)")
    axes.set_ylabel("picked mass (g)")
    axes.legend()
    figure.savefig(path, dpi=110)


def write_calibration_report(sweeps: Path | str | list, out: Path | str | None = None) -> Path:
    """Write the report of the calibration sweep(s) into ``out`` (default: the first sweep's calibration_report)."""
    sweeps = [Path(p) for p in (sweeps if isinstance(sweeps, list) else [sweeps])]
    evaluations = load_evaluations(sweeps)
    out = Path(out) if out is not None else sweeps[0] / REPORT_DIR
    out.mkdir(parents=True, exist_ok=True)
    parameters = [c for c in evaluations.columns if c not in ("job", "loss", *LOSS_SPREAD, "passed", "_record")]
    best = evaluations.loc[evaluations["loss"].idxmin()]
    record = best["_record"]
    evaluations.drop(columns="_record").to_csv(out / "evaluations.csv", index=False)
    plot_objective(evaluations, out / "objective.png")
    plot_parameters(evaluations, parameters, out / "parameters.png")
    plot_fit(record, out / "fit.png")
    summary = ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}" for k, v in record["summary"].items())
    lines = [
        f"# Calibration: {record['target']}",
        "",
        f"Source: {', '.join(f'`{sweep}`' for sweep in sweeps)}; {len(evaluations)} evaluation(s); rig data: `{RIG_DATA.name}` ({rig_data()['source']}).",
        "",
        f"Best: evaluation `{best['job']}`, loss {best['loss']:.3g}{spread_text(best)}, "
        f"{'within every tolerance' if best['passed'] else 'outside the tolerances'}; {summary}.",
        "",
        "## Best parameters",
        "",
        "```yaml",
        *[f"{name}: {best[name]:.6g}" if isinstance(best[name], float) else f"{name}: {best[name]}" for name in parameters],
        "```",
        "",
        "## Best fit against the rig",
        "",
        fit_table(record).to_markdown(index=False),
        "",
        "![best fit](fit.png)",
        "",
        *pooled_lines(pooled_conditions(evaluations, parameters, best.name)),
        "## Objective",
        "",
        "![loss per evaluation](objective.png)",
        "",
        f"Intervals (`loss_low`, `loss_high`) are {BOOTSTRAP_CONFIDENCE:.0%} bootstrap intervals over each evaluation's own trials, "
        "resampled within each rig condition; `loss_se` is the bootstrap standard error. Evaluations whose intervals overlap "
        "are not told apart by their trials. A loss is a squared error, so resampling adds to it on average: near a good "
        "fit the interval lies above the loss itself. Evaluations scored before the bootstrap existed have none.",
        "",
        "## Parameter traces",
        "",
        "![parameters per evaluation](parameters.png)",
        "",
        "## Evaluations",
        "",
        evaluations.drop(columns="_record").to_markdown(index=False, floatfmt=".4g"),
    ]
    report = out / "calibration.md"
    report.write_text("\n".join(lines) + "\n")
    return report


class CalibrationCallback(Callback):
    """Writes the calibration report into the sweep directory when the sweep ends."""

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        written(lambda: write_calibration_report(Path(config.hydra.sweep.dir)), "calibration report")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pbtangle.calibration", description=__doc__.splitlines()[0])
    parser.add_argument("paths", type=Path, nargs="+", help="calibration sweep directories: one search, continued run after run")
    parser.add_argument("--out", type=Path, help=f"where to write the report (default: the first PATH/{REPORT_DIR})")
    return command_line(parser, lambda args: write_calibration_report(args.paths, args.out), argv)


if __name__ == "__main__":
    sys.exit(main())
