"""Mass-constrained picking models (SPEC 4.6): fit, refuse, invert, clip, save and load."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from pbtangle.config import MAX_APERTURE_MM
from pbtangle.skill import (
    MIN_APERTURE_MM,
    ApertureClipped,
    LinearMassModel,
    MonotoneMassModel,
    SkillError,
    load_model,
    make_model,
    percentage_error,
    picking_error,
)

APERTURES = np.repeat([20.0, 30.0, 40.0, 50.0, 60.0], 20)  # E6's plastic-herb training design


def noisy_line(slope=0.2, intercept=1.0, noise=0.5, seed=0):
    rng = np.random.default_rng(seed)
    return APERTURES, slope * APERTURES + intercept + rng.normal(0.0, noise, APERTURES.size)


def test_linear_fit_recovers_a_known_line_exactly():
    w = np.array([20.0, 30.0, 40.0, 50.0])
    model = make_model("linear").fit(w, 0.25 * w + 0.5, "plastic_herb")
    assert isinstance(model, LinearMassModel)
    assert model.slope == pytest.approx(0.25) and model.intercept == pytest.approx(0.5)
    assert model.standard_error_g == pytest.approx(0.0, abs=1e-12)
    assert model.r_squared == pytest.approx(1.0)


def test_linear_fit_on_noisy_picks_matches_least_squares_and_its_errors():
    w, m = noisy_line()
    model = make_model("linear").fit(w, m, "plastic_herb")
    (slope, intercept), residuals, *_ = np.linalg.lstsq(np.column_stack([w, np.ones_like(w)]), m, rcond=None)
    assert model.slope == pytest.approx(slope) and model.intercept == pytest.approx(intercept)
    s = np.sqrt(residuals[0] / (len(w) - 2))
    assert model.standard_error_g == pytest.approx(s)
    assert model.slope_se == pytest.approx(s / np.sqrt(np.sum((w - w.mean()) ** 2)))
    assert abs(model.slope - 0.2) < 3 * model.slope_se
    assert model.standard_error_g == pytest.approx(0.5, rel=0.2)  # the noise put in


@pytest.mark.parametrize("masses", [[3.0, 2.0, 1.0], [2.0, 2.0, 2.0]], ids=["decreasing", "flat"])
def test_linear_fit_that_does_not_increase_is_refused(masses):
    with pytest.raises(SkillError, match="does not increase with aperture"):
        make_model("linear").fit([20.0, 30.0, 40.0], masses, "staples")


def test_skill_error_is_a_value_error():
    assert issubclass(SkillError, ValueError)


@pytest.mark.parametrize("kind", ["linear", "monotone"])
def test_inversion_round_trips_inside_the_range(kind):
    w, m = noisy_line()
    model = make_model(kind).fit(w, m, "plastic_herb")
    for target in (6.0, 8.0, 10.0, 12.0):
        aperture, clipped = model.aperture_for(target)
        assert not clipped
        assert model.predict(aperture) == pytest.approx(target)
    assert model.aperture_for(9.0).aperture_mm == pytest.approx(40.0, abs=2.0)  # 0.2 * 40 + 1 = 9


def test_linear_inversion_is_clipped_to_the_gripper_range_with_a_warning():
    model = make_model("linear").fit([20.0, 40.0, 60.0], [5.0, 9.0, 13.0], "plastic_herb")  # m = 0.2 w + 1
    with pytest.warns(ApertureClipped, match="outside what the linear model"):
        assert model.aperture_for(50.0) == (MAX_APERTURE_MM, True)
    with pytest.warns(ApertureClipped):
        assert model.aperture_for(0.5) == (MIN_APERTURE_MM, True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert model.aperture_for(15.0) == pytest.approx((70.0, False))


def test_monotone_model_pools_violators_and_inverts_between_block_centres():
    model = make_model("monotone").fit([20.0, 30.0, 40.0, 50.0], [1.0, 3.0, 2.0, 5.0], "wild_rocket")
    assert isinstance(model, MonotoneMassModel)
    np.testing.assert_allclose(model.knots_mm, [20.0, 35.0, 50.0])  # 30 and 40 mm pooled at their mean
    np.testing.assert_allclose(model.levels_g, [1.0, 2.5, 5.0])
    assert model.aperture_for(2.5).aperture_mm == pytest.approx(35.0)
    assert model.aperture_for(1.75).aperture_mm == pytest.approx(27.5)
    assert model.predict(45.0) == pytest.approx(2.5 + 2.5 * 10.0 / 15.0)


def test_monotone_model_follows_a_curve_a_line_misses():
    w = np.repeat([10.0, 20.0, 30.0, 40.0, 50.0, 60.0], 5)
    m = 20.0 * (1.0 - np.exp(-w / 15.0))  # saturating: the pile runs out of entangled strands
    monotone = make_model("monotone").fit(w, m, "parsley")
    linear = make_model("linear").fit(w, m, "parsley")
    assert monotone.standard_error_g < 1e-9 < linear.standard_error_g
    assert monotone.aperture_for(20.0 * (1.0 - np.exp(-2.0))).aperture_mm == pytest.approx(30.0)


def test_monotone_inversion_is_clipped_to_the_trained_apertures():
    model = make_model("monotone").fit([20.0, 30.0, 40.0], [4.0, 6.0, 8.0], "plastic_herb")
    with pytest.warns(ApertureClipped):
        assert model.aperture_for(20.0) == (40.0, True)
    with pytest.warns(ApertureClipped):
        assert model.aperture_for(1.0) == (20.0, True)


def test_monotone_fit_that_is_flat_is_refused():
    with pytest.raises(SkillError, match="flat"):
        make_model("monotone").fit([20.0, 30.0, 40.0, 50.0], [5.0, 4.0, 3.0, 2.0], "staples")


@pytest.mark.parametrize("kind", ["linear", "monotone"])
def test_save_and_load_round_trip(tmp_path, kind):
    w, m = noisy_line(seed=3)
    model = make_model(kind).fit(w, m, "wild_rocket")
    path = model.save(tmp_path / "mass_model.json")
    loaded = load_model(path)
    assert type(loaded) is type(model) and loaded.material == "wild_rocket"
    assert loaded.standard_error_g == pytest.approx(model.standard_error_g)
    assert loaded.training == model.training
    probe = np.linspace(15.0, 65.0, 11)
    np.testing.assert_allclose(loaded.predict(probe), model.predict(probe))
    assert loaded.aperture_for(10.0) == pytest.approx(model.aperture_for(10.0))


def test_saved_model_records_its_training_data(tmp_path):
    model = make_model("linear").fit([20.0, 20.0, 30.0, 40.0], [4.0, 6.0, 7.0, 9.0], "wild_rocket")
    document = json.loads(model.save(tmp_path / "m.json").read_text())
    assert document["kind"] == "linear" and document["training"]["material"] == "wild_rocket"
    assert document["training"]["n"] == 4
    first, *_, last = document["training"]["per_aperture"]
    assert first == {"aperture_mm": 20.0, "n": 2, "mean_g": 5.0, "sd_g": pytest.approx(np.sqrt(2.0))}
    assert last["sd_g"] is None  # one pick has no s.d.; JSON has no NaN


def test_load_refuses_other_formats_and_kinds(tmp_path):
    path = make_model("linear").fit([20.0, 30.0, 40.0], [4.0, 6.0, 8.0], "staples").save(tmp_path / "m.json")
    document = json.loads(path.read_text())
    path.write_text(json.dumps(document | {"format": 99}))
    with pytest.raises(SkillError, match="format 99"):
        load_model(path)
    path.write_text(json.dumps(document | {"kind": "cubic"}))
    with pytest.raises(SkillError, match="unknown model kind 'cubic'"):
        load_model(path)
    path.write_text("not json")
    with pytest.raises(SkillError, match="cannot read"):
        load_model(path)


def test_unknown_kind_names_the_choices():
    with pytest.raises(SkillError, match="skill: unknown model kind 'spline'; choose one of linear, monotone"):
        make_model("spline")


@pytest.mark.parametrize(
    ("apertures", "masses", "message"),
    [
        ([20.0, 30.0], [1.0, 2.0], "at least 3"),
        ([20.0, 30.0, 40.0], [1.0, 2.0], "one of each"),
        ([40.0, 40.0, 40.0], [1.0, 2.0, 3.0], "at least two apertures"),
        ([20.0, 30.0, 80.0], [1.0, 2.0, 3.0], "71.12"),
        ([20.0, 30.0, 40.0], [1.0, np.nan, 3.0], "NaN"),
    ],
)
def test_training_picks_no_model_can_use_are_refused(apertures, masses, message):
    with pytest.raises(SkillError, match=message):
        make_model("linear").fit(apertures, masses, "staples")


@pytest.mark.parametrize("kind", ["linear", "monotone"])
def test_an_empty_pick_read_below_zero_still_trains_the_model(kind):
    """A tared load cell reads either side of zero (pbtangle/scale.py): an empty herb pick can
    read -0.2 g, a measurement like any other.  The smoke's E6 fits were refused for it."""
    model = make_model(kind).fit([20.0, 20.0, 30.0, 40.0], [-0.2, 0.0, 1.0, 2.2], "plastic_herb")
    choice = model.aperture_for(1.0)
    assert 20.0 < choice.aperture_mm < 40.0 and not choice.clipped


def test_an_unfitted_model_says_so():
    with pytest.raises(SkillError, match="not fitted"):
        make_model("monotone").aperture_for(10.0)


def test_picking_error_is_spec_pe_and_percentage_is_relative_to_the_target():
    assert picking_error(12.5, 10.0) == pytest.approx(2.5)  # SPEC 1: PE = |m_t - m_n|, grams
    np.testing.assert_allclose(picking_error([9.0, 11.0], [10.0, 10.0]), [1.0, 1.0])
    np.testing.assert_allclose(percentage_error([9.0, 23.0], [10.0, 20.0]), [10.0, 15.0])
    with pytest.raises(SkillError, match="positive target"):
        percentage_error(1.0, 0.0)
