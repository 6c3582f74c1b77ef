"""Every bad value stops with one clear message naming its field."""

from __future__ import annotations

import pytest
from hydra.errors import ConfigCompositionException

from pbtangle.config import NAME_MAX, ConfigError, build, resolve, sweep_subdir
from pbtangle.experiment import check_fits
from pbtangle.sim.scene import container_for


def test_defaults_resolve_to_the_study_defaults(compose_config):
    run = resolve(compose_config())
    material = build(run.material)
    assert (material.name, material.protrusion_length, material.pile_mass) == ("staples", 10.0, 60.0)
    assert run.gripper.aperture == 40.0 and run.gripper.aperture_m == pytest.approx(0.04)
    assert build(run.strategy).name == "fp"
    check_fits(material, container_for(run.scene))


@pytest.mark.parametrize("aperture", ["80", "71.2", "0", "-5"])
def test_aperture_outside_the_gripper_range_names_the_field(compose_config, aperture):
    with pytest.raises(ConfigError, match=r"^gripper\.aperture: .*71\.12"):
        resolve(compose_config([f"gripper.aperture={aperture}"]))


def test_full_aperture_is_allowed(compose_config):
    assert resolve(compose_config(["gripper.aperture=71.12"])).gripper.aperture == 71.12


@pytest.mark.parametrize("length", ["0", "-2"])
def test_non_positive_protrusion_length_names_the_field(compose_config, length):
    run = resolve(compose_config([f"material.protrusion_length={length}"]))
    with pytest.raises(ConfigError, match=r"^material\.protrusion_length: "):
        build(run.material)


def test_a_pile_too_big_for_its_box_names_the_field(compose_config):
    run = resolve(compose_config(["material.pile_mass=2000"]))
    with pytest.raises(ConfigError, match=r"^material\.pile_mass: 2000(\.0)? g .* container holds"):
        check_fits(build(run.material), container_for(run.scene))


def test_unknown_strategy_is_refused_naming_the_group(compose_config):
    with pytest.raises(ConfigCompositionException, match=r"strategy/nonsense"):
        compose_config(["strategy=nonsense"])


def test_wrongly_typed_value_is_refused_naming_the_key(compose_config):
    with pytest.raises(Exception, match=r"gripper\.aperture"):
        compose_config(["gripper.aperture=wide"])


def test_unknown_key_is_refused(compose_config):
    with pytest.raises(Exception, match=r"apperture"):
        compose_config(["gripper.apperture=40"])


def test_trials_must_be_positive(compose_config):
    with pytest.raises(ConfigError, match=r"^trials: "):
        resolve(compose_config(["trials=0"]))


def test_a_descent_at_the_pile_s_step_with_resting_items_is_refused_naming_the_field(compose_config):
    with pytest.raises(ConfigError, match=r"^sim\.grip_refine_descent: .*sim\.rest_margin: null"):
        resolve(compose_config(["sim.grip_refine_descent=false"]))  # staples rest items beyond the plates' reach
    assert not resolve(compose_config(["sim.grip_refine_descent=false", "sim.rest_margin=null"])).sim.grip_refine_descent


@pytest.mark.parametrize("preset", ["calibrate_staples", "calibrate_herbs"])
def test_a_continued_calibration_search_draws_fresh_parameters(compose_config, tmp_path, preset):
    """The sampler's seed moves on by the study's length, so a continued search does not
    re-run its first run's start-up draws, and differs between studies of the same length,
    so a new study does not replay an old one's.  The database's folder need not exist
    (runs/ on a fresh clone)."""
    import optuna

    storage = f"sqlite:///{tmp_path / 'runs' / 'study.db'}"

    def sampler_seed(*overrides):
        overrides = [f"experiment={preset}", f"hydra.sweeper.storage={storage}", *overrides]
        return compose_config(overrides, with_hydra=True).hydra.sweeper.sampler.seed

    sweeper = compose_config([f"experiment={preset}"], with_hydra=True).hydra.sweeper
    new_study_seed = sampler_seed()
    assert new_study_seed == sweeper.sampler.seed  # in memory, as a new study in a database
    for study_name in (sweeper.study_name, "another_search"):
        study = optuna.create_study(study_name=study_name, storage=storage)
        for value in (3.0, 2.0, 1.0):
            study.add_trial(optuna.trial.create_trial(value=value))
    assert sampler_seed() == new_study_seed + 3
    assert sampler_seed("hydra.sweeper.study_name=another_search") != new_study_seed + 3


def test_a_sweep_job_s_directory_is_named_by_its_overrides():
    assert sweep_subdir(3, "gripper.aperture=30,strategy=snp") == "3_gripper.aperture=30,strategy=snp"


def test_overrides_longer_than_a_file_name_give_a_short_distinct_directory():
    fixed = ",".join(f"material.parameter_{index}=0.123456789" for index in range(12))
    names = [sweep_subdir(number, f"{fixed},robot.press_limit={press}") for number, press in enumerate((3, 15))]
    assert all(len(name.encode()) <= NAME_MAX and name.startswith(f"{number}_material.parameter_0=")
               for number, name in enumerate(names))
    assert sweep_subdir(0, f"{fixed},robot.press_limit=3") == names[0]
    assert sweep_subdir(0, f"{fixed},robot.press_limit=15") != names[0]  # the digest tells jobs apart
