"""The pooled surrogate: known condition means, effects and interactions are recovered; too few evaluations give none."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from pbtangle.calibration import CALIBRATION_FILE, load_evaluations, rig_data, write_calibration_report
from pbtangle.pooled_search import pooled_conditions, pooled_lines

STAPLES = rig_data()["staples_e2"]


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
