"""The load cell model: noise floor, resolution, seeded, unbiased around zero."""

from __future__ import annotations

import numpy as np
import pytest

from pbtangle.scale import ScaleModel


def test_reading_is_quantised_and_close_to_the_truth():
    scale = ScaleModel(capacity=10000, error=0.0005, noise=0.15, resolution=0.2)
    rng = np.random.default_rng(1)
    readings = np.array([scale.read(3.0, rng) for _ in range(2000)])
    assert np.allclose(readings / 0.2, np.round(readings / 0.2))
    assert readings.mean() == pytest.approx(3.0, abs=0.02)
    assert 0.12 < readings.std() < 0.25


def test_reading_is_seeded():
    scale = ScaleModel(capacity=10000, error=0.0005, noise=0.15, resolution=0.2)
    first = [scale.read(0.0, np.random.default_rng(5)) for _ in range(3)]
    again = [scale.read(0.0, np.random.default_rng(5)) for _ in range(3)]
    assert first == again


def test_an_empty_pick_reads_zero_on_average_like_a_tared_scale():
    scale = ScaleModel(capacity=10000, error=0.0005, noise=0.15, resolution=0.2)
    rng = np.random.default_rng(2)
    readings = np.array([scale.read(0.0, rng) for _ in range(4000)])
    assert readings.min() < 0.0
    assert readings.mean() == pytest.approx(0.0, abs=0.01)


def test_a_reading_saturates_at_the_capacity():
    scale = ScaleModel(capacity=100, error=0.0, noise=0.15, resolution=0.2)
    assert scale.read(250.0, np.random.default_rng(0)) == 100
