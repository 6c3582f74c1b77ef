"""`python -m pbtangle experiment=smoke`: all seven presets, shrunk, run for real."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from pbtangle.suite import SUITE_FILE

SWEEPS = ["e1_protrusions", "e2_protrusion_length", "e3_snp_consistency", "e4_collision_free", "e5_spread_direction"]


@pytest.mark.longest
def test_smoke_runs_every_experiment_and_reports(tmp_path):
    out = tmp_path / "smoke"
    result = subprocess.run(
        [sys.executable, "-m", "pbtangle", "experiment=smoke", f"hydra.run.dir={out}", f"pile_cache={tmp_path / 'piles'}"],
        capture_output=True, text=True, timeout=1500, cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    outcomes = {o["part"]: o for o in json.loads((out / SUITE_FILE).read_text())}
    assert [outcomes[p]["status"] for p in SWEEPS] == ["done"] * 5
    for part in SWEEPS:
        assert list((out / part).rglob("trials.csv")), part
    # E6 trains, fits (or refuses a fit that does not increase, saying why) and picks to targets
    e6 = {o["part"]: o for o in json.loads((out / "e6_mass_skill" / SUITE_FILE).read_text())}
    assert list((out / "e6_mass_skill" / "e6_train_plastic_herb").rglob("trials.csv"))
    for name, outcome in e6.items():
        assert outcome["status"] in {"done", "refused", "skipped"} and (outcome["status"] == "done" or outcome["reason"])
    assert outcomes["e7_transfer"]["status"] in {"done", "skipped"}
    assert (out / "report" / "report.md").exists()
