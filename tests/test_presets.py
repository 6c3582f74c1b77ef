"""The experiment presets of conf/experiment: each composes as SPEC 5 writes it, and shrinks."""

from __future__ import annotations

import pytest
from omegaconf import OmegaConf

from pbtangle.config import resolve
from pbtangle.sim.assets import resource_dir

PRESETS = sorted(p.stem for p in (resource_dir("conf") / "experiment").glob("*.yaml"))
SPEC_TRIALS = {  # SPEC 5: trials per condition, and the sweep each preset sets up itself
    "e1_protrusions": (30, {"material": "plastic_herb,plastic_herb_bare", "gripper.aperture": "20,30,40,50,60"}),
    "e2_protrusion_length": (60, {"material.protrusion_length": "6,8,10,12"}),
    "e3_snp_consistency": (60, {"material.protrusion_length": "6,8,10,12", "strategy": "fp,snp"}),
    "e4_collision_free": (30, {"strategy": "random,gi"}),
    "e5_spread_direction": (30, {"strategy": "random_spread,snp"}),
    "e6_train_plastic_herb": (20, {"strategy": "gi,snp", "gripper.aperture": "20,30,40,50,60"}),
    "e6_target_plastic_herb": (20, {"strategy": "gi,snp", "target_mass": "8,10,12"}),
    "e6_train_wild_rocket": (10, {"strategy": "gi,snp", "gripper.aperture": "20,30,40"}),
    "e6_target_wild_rocket": (10, {"strategy": "gi,snp", "target_mass": "15,20"}),
    "e7_transfer": (10, {"strategy": "gi,snp", "target_mass": "15,20"}),
}


@pytest.mark.parametrize("name", sorted(SPEC_TRIALS))
def test_preset_sets_up_the_study_sweep_and_trial_count(compose_config, name):
    cfg = compose_config([f"experiment={name}"], with_hydra=True)
    trials, sweep = SPEC_TRIALS[name]
    assert cfg.trials == trials
    assert OmegaConf.to_container(cfg.hydra.sweeper.params) == sweep
    assert cfg.hydra.mode.name == "MULTIRUN"  # `python -m pbtangle experiment=<name>` sweeps without -m
    assert cfg.experiment.name.split("_")[0] == name.split("_")[0]


@pytest.mark.parametrize("name", sorted(SPEC_TRIALS))
def test_one_override_shrinks_every_preset(compose_config, name):
    trials, _ = SPEC_TRIALS[name]
    assert compose_config([f"experiment={name}", "trials_scale=0.1"]).trials == max(1, round(0.1 * trials))
    assert compose_config([f"experiment={name}", "trials_scale=0.001"]).trials == 1


def test_every_preset_file_is_known_and_valid(compose_config):
    assert set(PRESETS) == set(SPEC_TRIALS) | {"e6_mass_skill", "smoke", "calibrate_staples", "calibrate_herbs"}
    for name in set(PRESETS) - {"smoke"}:  # smoke keeps its models in its Hydra output dir
        cfg = compose_config([f"experiment={name}"] + (["skill.model=some.json"] if "target" in name or "e7" in name else []))
        resolve(cfg)


def test_smoke_runs_all_seven(compose_config):
    parts = compose_config(["experiment=smoke"]).experiment.parts
    assert [p.run for p in parts] == [
        "e1_protrusions", "e2_protrusion_length", "e3_snp_consistency", "e4_collision_free",
        "e5_spread_direction", "e6_mass_skill", "e7_transfer",
    ]
