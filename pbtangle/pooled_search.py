"""What all evaluations of a calibration search say together: a pooled surrogate of the condition means.

With a few picks per condition, one evaluation knows each condition's mean to about a
gram, and its loss too roughly to rank it against the next. Pooled, the whole search
knows each condition's mean to a fraction of that, each parameter's effect on it, and
whether any parameter changes the pattern across conditions at all -- which is what
decides whether the rig's pattern (SPEC 6) lies in the searched region.
:func:`pooled_conditions` fits it; :func:`pooled_lines` is its section of the
calibration report (:mod:`pbtangle.calibration`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.stats import f as f_distribution


def condition_means(record: dict) -> list[dict]:
    """One evaluation's kept-pick mean and count per rig condition, with the rig's mean where SPEC 6 gives one."""
    if record["target"] == "staples_e2":
        return [
            {"condition": f"l = {row['protrusion_length_mm']:g} mm", "mean_g": row["mean_g"], "n": row["n"], "rig_mean_g": row["rig_mean_g"]}
            for row in record["rows"]
        ]
    return [
        {"condition": f"{label}, w = {row['aperture_mm']:g} mm", "mean_g": row[f"mean_{key}_g"], "n": row[f"n_{key}"], "rig_mean_g": math.nan}
        for row in record["rows"]
        for label, key in (("with protrusions", "with"), ("bare", "without"))
    ]


@dataclass
class WeightedFit:
    """Least squares on condition means, each weighted by its kept picks."""

    coefficients: np.ndarray
    covariance: np.ndarray
    rss: float  # weighted residual sum of squares: one pick's variance times the residual degrees of freedom
    dof: int

    @property
    def pick_variance(self) -> float:
        """g^2: one pick's scatter about the fit (a mean of n picks scatters by this over n)."""
        return self.rss / self.dof

    def estimate(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each row's linear combination of the coefficients, with its standard error."""
        return rows @ self.coefficients, np.sqrt(np.diag(rows @ self.covariance @ rows.T))


def weighted_fit(design: np.ndarray, means: np.ndarray, picks: np.ndarray) -> WeightedFit | None:
    """The fit, or None where the means cannot determine it (too few of them, or a rank-deficient design)."""
    weighted = design * np.sqrt(picks)[:, None]
    dof = len(means) - design.shape[1]
    if dof < 2 or np.linalg.matrix_rank(weighted) < design.shape[1]:
        return None
    coefficients, *_ = np.linalg.lstsq(weighted, means * np.sqrt(picks), rcond=None)
    rss = float(picks @ (means - design @ coefficients) ** 2)
    return WeightedFit(coefficients, rss / dof * np.linalg.inv(weighted.T @ weighted), rss, dof)


def f_test(restricted: WeightedFit, full: WeightedFit) -> float:
    """p-value that the terms ``full`` adds to ``restricted`` explain nothing beyond chance."""
    added = restricted.dof - full.dof
    statistic = (restricted.rss - full.rss) / added / full.pick_variance
    return float(f_distribution.sf(statistic, added, full.dof))


@dataclass
class PooledConditions:
    """What all evaluations together say about each condition's mean and each parameter's effect."""

    conditions: pd.DataFrame  # per condition: the pooled mean at the search's centre and at the best evaluation, s.e.s, the rig's;
    # and its difference from the reference condition, pooled and on the rig
    effects: pd.DataFrame  # per parameter: the span searched and the change of every condition's mean across it, with its s.e.
    reference: str  # the condition the pattern is measured from: the rig's highest mean (the first without rig means)
    interactions: pd.DataFrame | None  # per parameter and other condition: how its difference from the reference changes across the span
    interactions_p: float | None  # F test of all parameter-by-condition interactions at once
    residual_sd_g: float  # one pick's scatter about the surrogate
    evaluations: int
    picks: int


def pooled_conditions(evaluations: pd.DataFrame, parameters: list[str], best: int) -> PooledConditions | None:
    """A first-order surrogate fitted to every evaluation's condition means, or None where they cannot determine it.

    Each condition's mean is its own intercept plus one linear term per parameter, the
    same for every condition, fitted by least squares weighted by the kept picks. One
    evaluation knows a mean from a few picks; the surrogate pools the whole search's,
    so it tells whether the rig's pattern across conditions lies within the searched
    region at all. A parameter that changes the pattern shows as an interaction: a
    slope of its own for each condition's difference from the reference, which
    :func:`pattern_interactions` fits and F-tests. There are no terms for curvature.
    """
    rows = [
        {**mean, **{name: evaluations.at[index, name] for name in parameters}}
        for index, record in evaluations["_record"].items()
        for mean in condition_means(record)
        if mean["n"] > 0 and math.isfinite(mean["mean_g"])
    ]
    data = pd.DataFrame(rows)
    if data.empty:
        return None
    low, high = evaluations[parameters].min(), evaluations[parameters].max()
    varied = [name for name in parameters if high[name] > low[name]]
    spans, centre = (high - low)[varied], evaluations[varied].mean()
    by_condition = data.groupby("condition", sort=False)
    names = list(dict.fromkeys(data["condition"]))
    rig = by_condition["rig_mean_g"].first().loc[names]
    reference = rig.idxmax() if rig.notna().any() else names[0]
    z = ((data[varied] - centre) / spans).to_numpy(float)
    indicators = np.column_stack([(data["condition"] == name).to_numpy(float) for name in names])
    design = np.hstack([indicators, z])
    fit = weighted_fit(design, data["mean_g"].to_numpy(float), data["n"].to_numpy(float))
    if fit is None:
        return None
    # rows that read each condition's mean off the coefficients: at the centre, at the best evaluation's
    # parameters, and minus the reference's
    at_centre = np.hstack([np.eye(len(names)), np.zeros((len(names), len(varied)))])
    at_best = at_centre.copy()
    at_best[:, len(names):] = ((evaluations.loc[best, varied] - centre) / spans).to_numpy(float)
    from_reference = at_centre.copy()
    from_reference[:, names.index(reference)] -= 1.0
    centre_g, centre_se = fit.estimate(at_centre)
    best_g, best_se = fit.estimate(at_best)
    difference_g, difference_se = fit.estimate(from_reference)
    table = pd.DataFrame(
        {
            "condition": names,
            "picks": by_condition["n"].sum().loc[names].to_numpy(int),
            "centre_g": centre_g,
            "centre_se_g": centre_se,
            "best_g": best_g,
            "best_se_g": best_se,
            "rig_mean_g": rig.to_numpy(float),
            "minus_reference_g": difference_g,
            "minus_reference_se_g": difference_se,
            "rig_minus_reference_g": (rig - rig.get(reference)).to_numpy(float),
        }
    )
    effects = pd.DataFrame(
        {
            "parameter": varied,
            "low": low[varied].to_numpy(float),
            "high": high[varied].to_numpy(float),
            "effect_g": fit.coefficients[len(names):],
            "effect_se_g": np.sqrt(np.diag(fit.covariance))[len(names):],
        }
    )
    interactions, interactions_p = pattern_interactions(fit, design, data, z, reference, varied)
    return PooledConditions(
        table, effects, reference, interactions, interactions_p, math.sqrt(fit.pick_variance), int(evaluations.shape[0]), int(data["n"].sum())
    )


def pattern_interactions(
    surrogate: WeightedFit, design: np.ndarray, data: pd.DataFrame, z: np.ndarray, reference: str, parameters: list[str]
) -> tuple[pd.DataFrame | None, float | None]:
    """Whether any parameter changes the pattern across conditions, not just their common level.

    For each parameter alone, the surrogate gains one slope per non-reference condition
    for that condition's difference from the reference (the columns ``z * indicator``),
    F-tested against the surrogate; then every parameter's at once. None where the
    condition means cannot determine them.
    """
    means, picks = data["mean_g"].to_numpy(float), data["n"].to_numpy(float)
    others = [name for name in dict.fromkeys(data["condition"]) if name != reference]
    indicators = np.column_stack([(data["condition"] == name).to_numpy(float) for name in others])
    terms = [z[:, [j]] * indicators for j in range(len(parameters))]
    rows, width = [], design.shape[1]
    for parameter, columns in zip(parameters, terms):
        alone = weighted_fit(np.hstack([design, columns]), means, picks)
        if alone is None:
            return None, None
        p = f_test(surrogate, alone)
        changes, changes_se = alone.coefficients[width:], np.sqrt(np.diag(alone.covariance))[width:]
        rows += [
            {"parameter": parameter, "condition": name, "change_g": change, "change_se_g": se, "p": p}
            for name, change, se in zip(others, changes, changes_se)
        ]
    together = weighted_fit(np.hstack([design, *terms]), means, picks)
    return pd.DataFrame(rows), (None if together is None else f_test(surrogate, together))


def plus_minus(values: pd.Series, errors: pd.Series, signed: bool = False) -> list[str]:
    """``value ± s.e.`` cells to three decimals."""
    return [f"{v:{'+' if signed else ''}.3f} ± {e:.3f}" for v, e in zip(values, errors)]


def pooled_lines(pooled: PooledConditions | None) -> list[str]:
    """The report's section on the surrogate (or why there is none)."""
    lines = ["## All evaluations pooled", ""]
    if pooled is None:
        return lines + ["Too few evaluations for the pooled surrogate: it needs more condition means than conditions plus parameters.", ""]
    conditions, reference = pooled.conditions, pooled.reference
    shown = pd.DataFrame(
        {
            "condition": conditions["condition"],
            "kept picks": conditions["picks"],
            "pooled, search centre (g)": plus_minus(conditions["centre_g"], conditions["centre_se_g"]),
            "pooled, best evaluation (g)": plus_minus(conditions["best_g"], conditions["best_se_g"]),
            "rig (g)": conditions["rig_mean_g"].map(lambda v: f"{v:.3f}" if math.isfinite(v) else "-"),
            f"pooled − {reference} (g)": [
                "reference" if name == reference else cell
                for name, cell in zip(conditions["condition"], plus_minus(conditions["minus_reference_g"], conditions["minus_reference_se_g"], signed=True))
            ],
            f"rig − {reference} (g)": conditions["rig_minus_reference_g"].map(lambda v: f"{v:+.3f}" if math.isfinite(v) else "-"),
        }
    )
    effects = pd.DataFrame(
        {
            "parameter": pooled.effects["parameter"],
            "searched": [f"{low:.4g}–{high:.4g}" for low, high in zip(pooled.effects["low"], pooled.effects["high"])],
            "change of each mean across it (g)": plus_minus(pooled.effects["effect_g"], pooled.effects["effect_se_g"], signed=True),
        }
    )
    lines += [
        f"A first-order surrogate over all {pooled.evaluations} evaluations ({pooled.picks} kept picks): each condition's mean is "
        "its own intercept plus one linear term per parameter, the same for every condition, fitted to the evaluations' "
        "condition means weighted by their kept picks (one pick scatters by "
        f"{pooled.residual_sd_g:.2f} g about it). Means ± standard errors, at the mean of the searched parameters and at the "
        f"best evaluation's; the pattern across conditions as each one's difference from {reference}. Where the rig's pattern "
        "lies outside these, the searched region does not hold it to first order; the surrogate has no terms for curvature.",
        "",
        shown.to_markdown(index=False),
        "",
        effects.to_markdown(index=False),
        "",
        "### Does any parameter change the pattern?",
        "",
    ]
    if pooled.interactions is None:
        return lines + ["Too few evaluations to fit a parameter's own slope for each condition's difference.", ""]
    interactions = pooled.interactions.assign(cell=plus_minus(pooled.interactions["change_g"], pooled.interactions["change_se_g"], signed=True))
    table = interactions.pivot(index="parameter", columns="condition", values="cell")
    table = table.loc[list(dict.fromkeys(interactions["parameter"])), list(dict.fromkeys(interactions["condition"]))]
    table.columns = [f"{name} − {reference} (g)" for name in table.columns]
    table.insert(0, "p (F test)", interactions.groupby("parameter", sort=False)["p"].first().map(lambda v: f"{v:.3f}"))
    together = "cannot be fitted: too few condition means" if pooled.interactions_p is None else f"p = {pooled.interactions_p:.3f}"
    return lines + [
        "Each parameter in turn gets a slope of its own for each condition's difference from "
        f"{reference}: the change of that difference across the searched span, ± s.e., and the F test of those slopes "
        f"against the surrogate. All parameters' slopes at once: {together}. A change smaller than about twice its s.e. "
        "is not seen, which does not mean it is absent.",
        "",
        table.reset_index().to_markdown(index=False, disable_numparse=True),
        "",
    ]
