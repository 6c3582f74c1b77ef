"""`python -m pbtangle` end to end in a subprocess: results, provenance, determinism, resume."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from pbtangle.trial import TIMING_COLUMNS

TINY = ["material.pile_mass=1.5", "trials=2", "seed=4"]


def run_cli(tmp: Path, name: str, *overrides: str) -> subprocess.CompletedProcess:
    out = tmp / name
    return subprocess.run(
        [sys.executable, "-m", "pbtangle", *TINY, f"pile_cache={tmp / 'piles'}", f"hydra.run.dir={out}", *overrides],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=tmp,
    )


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cli")
    first = run_cli(tmp, "a", "pile_cache=null")
    second = run_cli(tmp, "b", "pile_cache=null")
    return tmp, first, second


def test_cli_writes_trials_and_provenance(two_runs):
    tmp, first, _ = two_runs
    assert first.returncode == 0, first.stderr[-3000:]
    frame = pd.read_csv(tmp / "a" / "trials.csv")
    required = [
        "trial", "seed", "strategy", "material", "protrusion_length_mm", "pile_mass_g", "aperture_mm",
        "picked_mass_g", "true_mass_g", "n_lifted", "n_entangled", "valid", "max_penetration_mm", "wall_s", "sim_s",
    ]
    assert set(required) <= set(frame.columns)
    assert list(frame["trial"]) == [0, 1]
    assert (frame["material"] == "staples").all() and (frame["aperture_mm"] == 40.0).all()
    meta = json.loads((tmp / "a" / "run.json").read_text())
    assert meta["seed"] == 4 and meta["config"]["gripper"]["aperture"] == 40.0 and meta["code_version"]
    assert (tmp / "a" / ".hydra" / "config.yaml").exists()
    assert "picked mass" in first.stdout or "no kept trials" in first.stdout


def test_same_seed_gives_identical_records_in_separate_processes(two_runs):
    tmp, first, second = two_runs
    assert second.returncode == 0, second.stderr[-3000:]
    a = pd.read_csv(tmp / "a" / "trials.csv").drop(columns=list(TIMING_COLUMNS))
    b = pd.read_csv(tmp / "b" / "trials.csv").drop(columns=list(TIMING_COLUMNS))
    pd.testing.assert_frame_equal(a, b)


def test_an_interrupted_run_resumes_without_losing_finished_trials(tmp_path):
    done = run_cli(tmp_path, "r", "trials=1")
    assert done.returncode == 0, done.stderr[-3000:]
    first_row = pd.read_csv(tmp_path / "r" / "trials.csv")
    resumed = run_cli(tmp_path, "r", "trials=2")
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    frame = pd.read_csv(tmp_path / "r" / "trials.csv")
    assert list(frame["trial"]) == [0, 1]
    pd.testing.assert_frame_equal(frame.iloc[:1].drop(columns=list(TIMING_COLUMNS)), first_row.drop(columns=list(TIMING_COLUMNS)))


def test_bad_value_stops_with_one_clear_message(tmp_path):
    result = run_cli(tmp_path, "bad", "gripper.aperture=80")
    assert result.returncode != 0
    assert "gripper.aperture: 80.0 mm is outside" in result.stdout + result.stderr
    assert "Traceback" not in result.stdout + result.stderr
