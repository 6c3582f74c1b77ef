"""Results -> tables like the study's, plots and statistics, for one job or a whole sweep.

``python -m pbtangle.report PATH [--out DIR] [--model FILE]`` reads every trials.csv
under PATH (one job directory or a Hydra multirun directory).  When run.json names a
known experiment (E1-E7) the picked masses are laid out as SPEC 5's tables; otherwise
there is one row per condition.  Markdown, CSV, PNG plots and the statistics behind
every comparison of two conditions go to DIR (default PATH/report).
:class:`ReportCallback` does the same when a multirun ends.  Only valid trials that
were kept (not discarded for lifting nothing, SPEC 3) enter the statistics.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import re
import sys
import warnings
from dataclasses import asdict, dataclass, replace
from functools import cache
from itertools import combinations
from pathlib import Path

import numpy as np
import pandas as pd
from hydra.experimental.callback import Callback
from matplotlib.figure import Figure
from omegaconf import DictConfig, OmegaConf
from scipy import stats

from pbtangle.sim.assets import resource_dir
from pbtangle.skill import MODEL_FILE, LinearMassModel, MassModel, SkillError, load_model, percentage_error, picking_error

log = logging.getLogger("pbtangle.report")

TRIALS_FILE = "trials.csv"  # as pbtangle.experiment writes them (not imported: it needs pybullet)
RUN_FILE = "run.json"
REPORT_DIR = "report"
REPORT_FILE = "report.md"
CONDITIONS = ("strategy", "material", "protrusion_length_mm", "aperture_mm", "pile_mass_g", "target_mass_g")
SYMBOLS = {"protrusion_length_mm": ("l", "mm"), "aperture_mm": ("w", "mm"), "pile_mass_g": ("p", "g"), "target_mass_g": ("m_t", "g")}
FACTOR_NAMES = {"strategy": "strategy", "material": "material"} | {f: f"{s} ({unit})" for f, (s, unit) in SYMBOLS.items()}
MATERIAL_LABELS = {"plastic_herb": "with protrusions", "plastic_herb_bare": "without protrusions"}  # SPEC 3, E1
MEASURES = {"picked_mass_g": "picked mass (g)", "picking_error_g": "PE (g)", "percentage_error": "PE (%)"}
CONFIDENCE = 0.95
# Levene's statistic compares the scatter of |x - centre| within conditions; with two
# trials both deviations are equal, the scatter is zero and p is always 0.
MIN_SPREAD_N = 3
BOOTSTRAP_RESAMPLES = 9999


class ReportError(ValueError):
    """Nothing to report from the given path; the message says what was missing."""


@dataclass(frozen=True)
class Layout:
    """How one table is laid out: the study's rows, its columns, and the measure compared."""

    title: str
    rows: tuple[str, ...]
    columns: str | None = None
    measure: str = "picked_mass_g"

    @property
    def factors(self) -> list[str]:
        return [*self.rows, *([self.columns] if self.columns else [])]

    def covering(self, trials: pd.DataFrame) -> Layout:
        """This layout with rows added for conditions the sweep varied but the study's table did not.

        A condition that follows from the table's own (E1's mean PL, set by the material)
        adds no row: it would put each material on rows of its own, with nothing to compare.
        """
        extra = tuple(f for f in varying(trials) if f not in self.factors and varies_within(trials, self.factors, f))
        return replace(self, rows=self.rows + extra)


def varies_within(frame: pd.DataFrame, by: list[str], column: str) -> bool:
    """Whether ``column`` takes more than one value among rows alike in ``by`` (else it follows from them)."""
    return bool(frame.groupby(by, dropna=False)[column].nunique(dropna=False).max() > 1)


# SPEC 5: the question each experiment answers, and the shape of its table.
LAYOUTS = {
    "e1": Layout("E1: do protrusions cause entanglement?", ("aperture_mm",), "material"),
    "e2": Layout("E2: is PL an informative indicator?", ("protrusion_length_mm",)),
    "e3": Layout("E3: does SnP make picking more consistent than FP?", ("protrusion_length_mm",), "strategy"),
    "e4": Layout("E4: is a collision-free point better than a random one?", ("strategy",)),
    "e5": Layout("E5: is spreading along the line of entanglement better than spreading at random?", ("strategy",)),
    "e6": Layout("E6: does SnP lower the error of mass-constrained picking?", ("material", "target_mass_g"), "strategy", "picking_error_g"),
    "e7": Layout("E7: does the picking model transfer to an unseen plant?", ("material", "target_mass_g"), "strategy", "picking_error_g"),
}
TRAINING_LAYOUT = Layout("Training picks of the mass model (SPEC 4.6)", ("aperture_mm",), "material")


@dataclass
class Results:
    """Every trial under one directory, with each job's run.json and any saved picking models."""

    root: Path
    trials: pd.DataFrame  # trials.csv rows + job, paired, kept and (with a target) the picking errors
    runs: dict[str, dict]
    models: list[MassModel]

    @property
    def experiment(self) -> str | None:
        """'e1'...'e7' when every job ran the same known experiment."""
        ids = {known_experiment(name) for name in self.experiment_names}
        return ids.pop() if len(ids) == 1 and None not in ids else None

    @property
    def experiment_names(self) -> set[str]:
        """The experiment each job declared in run.json, else the one its trials.csv names."""
        names = set()
        for job, meta in self.runs.items():
            declared = meta.get("config", {}).get("experiment")
            if isinstance(declared, dict):
                declared = declared.get("name")
            names |= {str(declared)} if declared else set(self.trials.loc[self.trials["job"] == job, "experiment"].astype(str))
        return names


def known_experiment(name: str) -> str | None:
    """'e1'...'e7' for a name such as 'e3' or 'E6_train', else None."""
    match = re.match(r"e([1-7])(?!\d)", name.strip().lower())
    return f"e{match[1]}" if match else None


def is_paired(config: dict) -> bool:
    """Whether a run declared its trials paired (same trial index and seed meet the same pile)."""
    experiment = config.get("experiment")
    nested = experiment.get("paired") if isinstance(experiment, dict) else None
    return bool(config.get("paired") or nested)


def load_results(path: Path | str, model_files=()) -> Results:
    """All trials.csv files under ``path`` as one frame; the job column is each file's directory relative to ``path``."""
    root = Path(path)
    files = sorted(root.rglob(TRIALS_FILE))
    if not files:
        raise ReportError(f"no {TRIALS_FILE} under {root}")
    frames, runs = [], {}
    for file in files:
        job = file.parent.relative_to(root).as_posix()
        run_file = file.parent / RUN_FILE
        runs[job] = json.loads(run_file.read_text()) if run_file.exists() else {}
        frame = pd.read_csv(file)
        frame.insert(0, "job", job)
        frame["paired"] = is_paired(runs[job].get("config", {}))
        frames.append(frame)
    trials = pd.concat(frames, ignore_index=True)
    if trials.empty:
        raise ReportError(f"the {TRIALS_FILE} files under {root} hold no trials")
    trials = with_swept_settings(trials, runs)
    trials["valid"] = trials["valid"].astype(bool)
    trials["discarded"] = trials["discarded"].astype(bool)
    trials["kept"] = trials["valid"] & ~trials["discarded"]
    targeted = trials["target_mass_g"].notna()
    if targeted.any():
        trials["picking_error_g"] = picking_error(trials["picked_mass_g"], trials["target_mass_g"])
        trials.loc[targeted, "percentage_error"] = percentage_error(
            trials.loc[targeted, "picked_mass_g"], trials.loc[targeted, "target_mass_g"]
        )
    paths = {p.resolve() for p in [*root.rglob(MODEL_FILE), *map(Path, model_files)]}
    return Results(root, trials, runs, [load_model(p) for p in sorted(paths)])


def settings(config: dict, prefix: str = "") -> dict[str, object]:
    """A resolved config as dotted keys and hashable values (lists as their JSON text)."""
    flat = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat |= settings(value, f"{name}.")
        else:
            flat[name] = json.dumps(value) if isinstance(value, list) else value
    return flat


@cache
def run_only_settings() -> tuple[str, ...]:
    """Settings that say how many trials ran, from which seed or where, not what was picked.

    The keys Hydra's job directory names leave out (``conf/config.yaml``): jobs that differ
    only in them are one condition.
    """
    config = OmegaConf.load(resource_dir("conf") / "config.yaml")
    return tuple(config.hydra.job.config.override_dirname.exclude_keys)


def with_swept_settings(trials: pd.DataFrame, runs: dict[str, dict]) -> pd.DataFrame:
    """``trials`` plus a column (named by its dotted key) for each setting the jobs differ in beyond the conditions.

    A sweep over any setting (``robot.press_limit=3,10,20``) is then as many conditions,
    not one pooled sample.  Settings that follow from the condition columns (a material's
    stem length, a strategy's yaw sweep) and :func:`run_only_settings` add nothing.
    """
    per_job = pd.DataFrame.from_dict({job: settings(meta.get("config", {})) for job, meta in runs.items()}, orient="index")
    candidates = [
        key for key in per_job
        if per_job[key].nunique(dropna=False) > 1 and not any(key == k or key.startswith(f"{k}.") for k in run_only_settings())
    ]
    if not candidates:
        return trials
    conditions = trials.groupby("job")[list(CONDITIONS)].first().join(per_job[candidates])
    swept = [key for key in candidates if varies_within(conditions, list(CONDITIONS), key)]
    return trials.join(per_job[swept], on="job") if swept else trials


def varying(trials: pd.DataFrame) -> list[str]:
    """The condition columns that take more than one value, then the swept settings (dotted keys)."""
    factors = [*CONDITIONS, *(c for c in trials.columns if "." in c)]
    return [f for f in factors if trials[f].nunique(dropna=False) > 1]


def label(factor: str, value) -> str:
    """How a condition value is shown: '40' not '40.0', a dash for none, E1's material names."""
    if pd.isna(value):
        return "-"
    if isinstance(value, float):
        return f"{value:g}"
    if factor == "material" and value in MATERIAL_LABELS:
        return f"{value} ({MATERIAL_LABELS[value]})"
    return str(value)


def named(factor: str, value) -> str:
    """A condition value that says what it is: 'l = 10 mm', 'snp', 'robot.press_limit = 10'."""
    if factor in SYMBOLS:
        symbol, unit = SYMBOLS[factor]
        return f"{symbol} = -" if pd.isna(value) else f"{symbol} = {label(factor, value)} {unit}"
    return label(factor, value) if factor in FACTOR_NAMES else f"{factor} = {label(factor, value)}"


def factor_name(factor: str) -> str:
    """A column heading: 'l (mm)' for a condition, the dotted key for a swept setting."""
    return FACTOR_NAMES.get(factor, factor)


def ordered_labels(frame: pd.DataFrame, factor: str) -> pd.Categorical:
    """Labels of ``factor`` that sort as the values do (6, 8, 10, 12 mm, not 10, 12, 6, 8)."""
    order = frame[factor].drop_duplicates().sort_values(na_position="last")
    categories = list(dict.fromkeys(label(factor, v) for v in order))
    return pd.Categorical([label(factor, v) for v in frame[factor]], categories=categories, ordered=True)


def equals(series: pd.Series, value) -> pd.Series:
    """Element-wise equality in which a missing value equals a missing value (no target mass)."""
    return series.isna() if pd.isna(value) else series == value


def mean_sd(values) -> tuple[float, float]:
    """Mean and sample s.d. (ddof 1); NaN where undefined, without warnings."""
    values = np.asarray(values, dtype=float)
    mean = float(np.mean(values)) if len(values) else math.nan
    sd = float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
    return mean, sd


def condition_summary(trials: pd.DataFrame, layout: Layout) -> pd.DataFrame:
    """One row per condition: kept, invalid and discarded counts; mean and s.d. of each measure."""
    measures = [m for m in MEASURES if m in trials and trials[m].notna().any()]
    rows = []
    for key, group in trials.groupby(layout.factors, dropna=False, sort=True):
        kept = group[group["kept"]]
        row = dict(zip(layout.factors, key)) | {
            "n": len(kept),
            "n_invalid": int((~group["valid"]).sum()),
            "n_discarded": int((group["valid"] & group["discarded"]).sum()),
        }
        for measure in measures:
            row[f"{measure}_mean"], row[f"{measure}_sd"] = mean_sd(kept[measure])
        rows.append(row)
    return pd.DataFrame(rows)


def cell(mean: float, sd: float, n: int) -> str:
    """'mean ± s.d. (n)', as the study reports a condition."""
    if n == 0:
        return "no valid trials"
    spread = f" ± {sd:.3f}" if math.isfinite(sd) else ""
    return f"{mean:.3f}{spread} ({n})"


def study_table(summary: pd.DataFrame, layout: Layout) -> pd.DataFrame:
    """The layout's rows and columns with 'mean ± s.d. (n)' cells, in the conditions' order."""
    measures = ["picked_mass_g"] + (["picking_error_g", "percentage_error"] if layout.measure == "picking_error_g" else [])
    cells = pd.DataFrame({factor_name(f): ordered_labels(summary, f) for f in layout.factors})
    for measure in measures:
        cells[MEASURES[measure]] = [cell(*row) for row in zip(summary[f"{measure}_mean"], summary[f"{measure}_sd"], summary["n"])]
    if layout.columns is None:
        return cells
    column = factor_name(layout.columns)
    names = [MEASURES[m] for m in measures]
    wide = cells.pivot(index=[factor_name(f) for f in layout.rows], columns=column, values=names)
    levels = [c for c in cells[column].cat.categories if c in set(cells[column])]
    wide = wide[[(name, level) for level in levels for name in names]].fillna("-")
    wide.columns = [level if len(names) == 1 else f"{level}: {name}" for name, level in wide.columns]
    return wide.reset_index()


@dataclass
class Comparison:
    """Two conditions' samples of one measure, compared for spread and for location."""

    n_a: int
    n_b: int
    mean_a: float
    mean_b: float
    sd_a: float
    sd_b: float
    difference: float  # mean_b - mean_a
    ci_low: float  # bootstrap 95 % confidence interval of the difference
    ci_high: float
    levene_p: float  # equal spread? centred on the mean
    brown_forsythe_p: float  # equal spread? centred on the median: robust to skewed masses
    welch_t: float
    welch_p: float  # equal means, spreads allowed to differ
    mannwhitney_u: float
    mannwhitney_p: float  # same distribution, no normality assumed
    n_pairs: int
    wilcoxon_p: float  # matched trials (same trial index and seed) of paired runs
    note: str


def compare_samples(a, b, matched: tuple[np.ndarray, np.ndarray] | None = None, seed: int = 0) -> Comparison:
    """The statistics behind one comparison; NaN, with a note, where the samples cannot support a test.

    ``matched`` holds the two conditions' values on the same piles (paired runs), for
    the Wilcoxon signed-rank test.  The bootstrap is seeded, so a report is reproducible.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    nan = math.nan
    levene_p = brown_forsythe_p = welch_t = welch_p = u = u_p = wilcoxon_p = ci_low = ci_high = nan
    notes = []
    smaller = min(len(a), len(b))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # degenerate samples make scipy warn; they are reported in the note instead
        if smaller == 0:
            notes.append("no valid trials")
        else:
            u, u_p = stats.mannwhitneyu(a, b, alternative="two-sided")
        if smaller == 1:
            notes.append("n too small")
        elif smaller >= 2:
            if smaller < MIN_SPREAD_N:
                notes.append(f"n too small for spread tests (< {MIN_SPREAD_N})")
            else:
                levene_p = finite_p(stats.levene(a, b, center="mean"))
                brown_forsythe_p = finite_p(stats.levene(a, b, center="median"))
            welch_t, welch_p = stats.ttest_ind(a, b, equal_var=False)
            ci = stats.bootstrap(
                (a, b),
                mean_difference,
                n_resamples=BOOTSTRAP_RESAMPLES,
                confidence_level=CONFIDENCE,
                vectorized=True,
                rng=np.random.default_rng(seed),
            ).confidence_interval
            ci_low, ci_high = ci.low, ci.high
            if np.ptp(np.concatenate([a, b])) == 0.0:
                notes.append("all values equal")
            elif np.ptp(a) == 0.0 or np.ptp(b) == 0.0:
                notes.append("no spread in one condition")
        n_pairs = 0 if matched is None else len(matched[0])
        if matched is not None:
            if n_pairs < 2:
                notes.append("too few matched pairs")
            elif np.all(matched[0] == matched[1]):
                notes.append("matched trials all equal")
            else:
                wilcoxon_p = stats.wilcoxon(matched[1], matched[0]).pvalue
    (mean_a, sd_a), (mean_b, sd_b) = mean_sd(a), mean_sd(b)
    return Comparison(
        n_a=len(a),
        n_b=len(b),
        mean_a=mean_a,
        mean_b=mean_b,
        sd_a=sd_a,
        sd_b=sd_b,
        difference=mean_b - mean_a,
        ci_low=float(ci_low),
        ci_high=float(ci_high),
        levene_p=float(levene_p),
        brown_forsythe_p=float(brown_forsythe_p),
        welch_t=float(welch_t),
        welch_p=float(welch_p),
        mannwhitney_u=float(u),
        mannwhitney_p=float(u_p),
        n_pairs=n_pairs,
        wilcoxon_p=float(wilcoxon_p),
        note="; ".join(notes),
    )


def finite_p(result) -> float:
    """A test's p-value, NaN when its statistic is undefined (zero scatter within every condition)."""
    return float(result.pvalue) if math.isfinite(result.statistic) else math.nan


def mean_difference(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    """The bootstrapped statistic: mean of b minus mean of a."""
    return np.mean(b, axis=axis) - np.mean(a, axis=axis)


PILE_COLUMNS = ("material", "protrusion_length_mm", "pile_mass_g")  # what shapes a pile, as trials.csv records it
# Swept settings in these groups may shape the pile too (pbtangle.experiment.pile_key; a few
# only shape the pick, but a paired test must be sure that the piles were the same).
PILE_SETTINGS = ("material.", "scene.", "sim.")


def matched_values(a: pd.DataFrame, b: pd.DataFrame, measure: str) -> tuple[np.ndarray, np.ndarray] | None:
    """The measure on the trials both conditions ran on the same pile (trial index and seed), or None if ambiguous."""
    keys = ["trial", "seed"]
    if a.duplicated(keys).any() or b.duplicated(keys).any():
        return None
    pairs = a[[*keys, measure]].merge(b[[*keys, measure]], on=keys, suffixes=("_a", "_b"))
    return pairs[f"{measure}_a"].to_numpy(), pairs[f"{measure}_b"].to_numpy()


def same_piles(a: pd.DataFrame, b: pd.DataFrame) -> bool:
    """Whether two conditions picked from the same piles: one material, protrusion length, pile mass and pile setting between them."""
    shaping = [*PILE_COLUMNS, *(c for c in a.columns if c.startswith(PILE_SETTINGS))]
    return all(pd.concat([a[c], b[c]]).nunique(dropna=False) == 1 for c in shaping)


def comparisons(trials: pd.DataFrame, layout: Layout) -> pd.DataFrame:
    """Every pair of levels of the compared factor (the table's columns, else each row factor), all else equal."""
    compared = [layout.columns] if layout.columns else list(layout.rows)
    rows = []
    for factor in compared:
        others = [f for f in layout.factors if f != factor]
        groups = trials.groupby(others, dropna=False, sort=True) if others else [((), trials)]
        for key, group in groups:
            levels = group[factor].drop_duplicates().sort_values(na_position="last")
            for first, second in combinations(levels, 2):
                a = group[equals(group[factor], first) & group["kept"]]
                b = group[equals(group[factor], second) & group["kept"]]
                paired = len(a) > 0 and len(b) > 0 and a["paired"].all() and b["paired"].all() and same_piles(a, b)
                matched = matched_values(a, b, layout.measure) if paired else None
                result = compare_samples(a[layout.measure], b[layout.measure], matched)
                context = ", ".join(named(f, v) for f, v in zip(others, key))
                rows.append(
                    {
                        "measure": MEASURES[layout.measure],
                        "within": context,
                        "compared": factor_name(factor),
                        "a": label(factor, first),
                        "b": label(factor, second),
                    }
                    | asdict(result)
                )
    return pd.DataFrame(rows)


def comparison_display(table: pd.DataFrame) -> pd.DataFrame:
    """The comparisons as a reader scans them: p-values to 3 figures, the CI in brackets."""

    def figures(value: float) -> str:
        return "-" if math.isnan(value) else f"{value:.3g}"

    return pd.DataFrame(
        {
            "within": table["within"],
            "a": table["a"],
            "b": table["b"],
            "n a/b": [f"{x}/{y}" for x, y in zip(table["n_a"], table["n_b"])],
            "b - a": table["difference"].map(figures),
            f"{CONFIDENCE:.0%} CI": [f"[{figures(lo)}, {figures(hi)}]" for lo, hi in zip(table["ci_low"], table["ci_high"])],
            "Levene p": table["levene_p"].map(figures),
            "Brown-Forsythe p": table["brown_forsythe_p"].map(figures),
            "Welch p": table["welch_p"].map(figures),
            "Mann-Whitney p": table["mannwhitney_p"].map(figures),
            "Wilcoxon p (pairs)": [f"{figures(p)} ({n})" if n else "-" for p, n in zip(table["wilcoxon_p"], table["n_pairs"])],
            "note": table["note"],
        }
    )


def summary_display(summary: pd.DataFrame, layout: Layout) -> pd.DataFrame:
    """The per-condition numbers for Markdown: conditions as labels, counts as integers, the rest to 3 decimals."""
    shown = summary.astype(object)  # a numeric-only frame would reach tabulate as one float array: counts as 1.000
    for factor in layout.factors:
        shown[factor] = [label(factor, v) for v in summary[factor]]
    return shown.rename(columns=factor_name)


def model_table(models: list[MassModel]) -> pd.DataFrame:
    """What each saved picking model was trained on, its curve and its standard error."""
    rows = []
    for model in models:
        if isinstance(model, LinearMassModel):
            curve = f"m = {model.slope:.4g} (± {model.slope_se:.2g}) w + {model.intercept:.4g} (± {model.intercept_se:.2g})"
        else:
            curve = "through " + ", ".join(f"({w:.4g} mm, {m:.4g} g)" for w, m in zip(model.knots_mm, model.levels_g))
        rows.append(
            {
                "trained on": model.material,
                "kind": model.kind,
                "picks": model.training.n,
                "apertures (mm)": ", ".join(f"{a.aperture_mm:g}" for a in model.training.per_aperture),
                "model (m in g, w in mm)": curve,
                "standard error (g)": f"{model.standard_error_g:.3f}",
            }
        )
    return pd.DataFrame(rows)


def plot_picked_mass(trials: pd.DataFrame, layout: Layout, path: Path) -> None:
    """Box plots of the picked mass of every condition (valid, kept trials), in the table's order."""
    groups = list(trials.groupby(layout.factors, dropna=False, sort=True))
    labels = ["\n".join(named(f, v) for f, v in zip(layout.factors, key)) for key, _ in groups]
    data = [group.loc[group["kept"], "picked_mass_g"].to_numpy() for _, group in groups]
    figure = Figure(figsize=(max(4.0, 1.1 * len(groups) + 1.5), 4.5), layout="constrained")
    axes = figure.add_subplot()
    axes.boxplot(data, tick_labels=labels)
    axes.set_ylabel(MEASURES["picked_mass_g"])
    axes.set_title(layout.title, fontsize="medium")
    figure.savefig(path, dpi=120)


def plot_picking_error(summary: pd.DataFrame, layout: Layout, path: Path) -> None:
    """PE mean ± s.d. per target mass, one bar per strategy (E6, E7)."""
    groups = ["\n".join(named(f, v) for f, v in zip(layout.rows, key)) for key in summary[list(layout.rows)].itertuples(index=False)]
    bars = summary.assign(_row=pd.Categorical(groups, categories=list(dict.fromkeys(groups))))
    bars["_column"] = ordered_labels(summary, layout.columns)
    means = bars.pivot(index="_row", columns="_column", values="picking_error_g_mean")
    sds = bars.pivot(index="_row", columns="_column", values="picking_error_g_sd")
    figure = Figure(figsize=(max(5.0, 2.2 * len(means) + 1.5), 4.5), layout="constrained")
    axes = figure.add_subplot()
    width = 0.8 / max(1, len(means.columns))
    for i, column in enumerate(means.columns):
        x = np.arange(len(means)) + (i - 0.5 * (len(means.columns) - 1)) * width
        axes.bar(x, means[column], width, yerr=sds[column].fillna(0.0), capsize=3, label=str(column))
    axes.set_xticks(np.arange(len(means)), [str(i) for i in means.index])
    axes.set_ylabel("PE = |m_t - m_n| (g)")
    axes.set_title(layout.title, fontsize="medium")
    axes.legend()
    figure.savefig(path, dpi=120)


def sections(results: Results) -> list[tuple[str, pd.DataFrame, Layout]]:
    """The tables to write: (file prefix, trials, layout); E6's training picks get a table of their own."""
    trials, experiment = results.trials, results.experiment
    if experiment is None:
        names = varying(trials) or ["strategy", "material"]
        return [("", trials, Layout("Picked mass per condition", tuple(names)))]
    layout = LAYOUTS[experiment]
    if layout.measure != "picking_error_g":
        return [("", trials, layout.covering(trials))]
    training, targeted = trials[trials["target_mass_g"].isna()], trials[trials["target_mass_g"].notna()]
    chosen = []
    if not training.empty:
        chosen.append(("training_", training, TRAINING_LAYOUT.covering(training)))
    if not targeted.empty:
        chosen.append(("", targeted, layout.covering(targeted)))
    return chosen


def write_section(out: Path, prefix: str, trials: pd.DataFrame, layout: Layout) -> list[str]:
    """One table's CSV files and plots under ``out`` (names start with ``prefix``); returns its Markdown lines."""
    summary = condition_summary(trials, layout)
    table = study_table(summary, layout)
    compared = comparisons(trials, layout)
    summary.to_csv(out / f"{prefix}summary.csv", index=False)
    table.to_csv(out / f"{prefix}table.csv", index=False)
    compared.to_csv(out / f"{prefix}comparisons.csv", index=False)
    plot_picked_mass(trials, layout, out / f"{prefix}picked_mass.png")
    lines = ["", f"## {layout.title}", "", "Mean ± s.d. (n valid trials).", ""]
    lines += [table.to_markdown(index=False), "", f"![picked mass per condition]({prefix}picked_mass.png)"]
    if layout.measure == "picking_error_g":
        plot_picking_error(summary, layout, out / f"{prefix}picking_error.png")
        lines += ["", f"![picking error per target mass]({prefix}picking_error.png)"]
    lines += ["", "### Conditions", "", summary_display(summary, layout).to_markdown(index=False, floatfmt=".3f")]
    lines += ["", f"### Comparisons ({MEASURES[layout.measure]})", ""]
    lines += [comparison_display(compared).to_markdown(index=False) if not compared.empty else "No two conditions to compare."]
    return lines


def write_report(path: Path | str, out: Path | str | None = None, models=()) -> Path:
    """Write the report of everything under ``path`` into ``out`` (default ``path``/report); returns report.md.

    ``models`` are picking-model JSON files to list besides the mass_model.json files found under ``path``.
    """
    results = load_results(path, models)
    out = Path(out) if out is not None else results.root / REPORT_DIR
    out.mkdir(parents=True, exist_ok=True)
    trials = results.trials
    experiment = results.experiment
    title = f"pbtangle report: {experiment.upper()}" if experiment else "pbtangle report"
    versions = sorted(  # every row carries the version it ran with; a resumed job may mix several
        set(trials["code_version"].dropna().astype(str)) if "code_version" in trials
        else {str(meta.get("code_version", "?")) for meta in results.runs.values()}
    )
    lines = [
        f"# {title}",
        "",
        f"Source: `{results.root}`, {len(results.runs)} job(s); experiment {', '.join(sorted(results.experiment_names))}; "
        f"code {', '.join(versions)}; seeds {', '.join(map(str, sorted(trials['seed'].unique())))}.",
        "",
        f"Trials: {len(trials)}; valid and kept: {int(trials['kept'].sum())}; invalid: {int((~trials['valid']).sum())}; "
        f"discarded (valid, lifted nothing): {int((trials['valid'] & trials['discarded']).sum())}. "
        "Statistics use the valid, kept trials only.",
    ]
    trials.to_csv(out / "all_trials.csv", index=False)
    for prefix, frame, layout in sections(results):
        lines += write_section(out, prefix, frame, layout)
    if results.models:
        models_table = model_table(results.models)
        models_table.to_csv(out / "models.csv", index=False)
        lines += ["", "## Picking models", "", models_table.to_markdown(index=False)]
    report = out / REPORT_FILE
    report.write_text("\n".join(lines) + "\n")
    return report


class ReportCallback(Callback):
    """Writes the report into the sweep directory when a multirun ends (``hydra.callbacks``)."""

    def __init__(self, out: str | None = None) -> None:
        self.out = out

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        written(lambda: write_report(Path(config.hydra.sweep.dir), self.out), "report")


def written(write, what: str) -> Path | None:
    """Run ``write()`` at the end of a sweep; a sweep with nothing to report logs why instead of failing."""
    try:
        path = write()
    except (ReportError, SkillError) as error:
        log.warning("no %s written: %s", what, error)
        return None
    log.info("%s -> %s", what, path)
    return path


def command_line(parser: argparse.ArgumentParser, write, argv: list[str] | None) -> int:
    """The CLI of a report writer: parse, write, print the path (or the reason and exit code 2)."""
    args = parser.parse_args(argv)
    try:
        report = write(args)
    except (ReportError, SkillError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(report)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pbtangle.report", description=__doc__.splitlines()[0])
    parser.add_argument("path", type=Path, help="a job directory (trials.csv, run.json) or a multirun directory")
    parser.add_argument("--out", type=Path, help=f"where to write the report (default: PATH/{REPORT_DIR})")
    parser.add_argument(
        "--model", type=Path, action="append", default=[], help=f"a saved picking model to list (besides {MODEL_FILE} files under PATH)"
    )
    return command_line(parser, lambda args: write_report(args.path, args.out, args.model), argv)


if __name__ == "__main__":
    sys.exit(main())
