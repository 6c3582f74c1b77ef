"""Parallel and cluster launchers (conf/hydra/launcher/): they compose, and real sweeps run through them.

The sweeps are the cheapest real jobs (a 1.5 g pile, one pick each, as in test_cli.py)
and run through ``python -m pbtangle -m`` in a subprocess, each with its own sweep dir.
``hydra.sweeper.max_batch_size=1`` hands the launcher one job at a time, so a test never
runs two simulations at once (it keeps the suite on one core); the jobs still go through
the launcher under test: submitit starts a fresh process per job, joblib hands them to
its worker processes (or, with n_jobs=1, runs them one after the other in one process,
which is what a reused worker sees).
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from pbtangle.config import NAME_MAX, register
from pbtangle.sim.assets import resource_dir
from pbtangle.trial import TIMING_COLUMNS

CHEAP = ["material.pile_mass=1.5", "trials=1", "seed=4"]
SWEEP = ["strategy=fp,random"]  # two jobs
ONE_AT_A_TIME = ["hydra.sweeper.max_batch_size=1"]
HAVE_RAY = importlib.util.find_spec("hydra_plugins.hydra_ray_launcher") is not None


def composed(*overrides: str):
    """The config for ``overrides``, with its ``hydra`` node (what `--cfg all` prints)."""
    register()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
            return compose(config_name="config", overrides=list(overrides), return_hydra_config=True)
    finally:
        GlobalHydra.instance().clear()


def hydra_config(*overrides: str):
    """The composed ``hydra`` node for ``overrides`` (what `--cfg hydra` prints)."""
    return composed(*overrides).hydra


def restated_defaults() -> list[str]:
    """Every numeric robot and gripper setting restated at its default: overrides that change no
    trial but make a job's directory name longer than a file system allows (as a sweep from a
    calibrated parameter set does)."""
    config = composed()
    overrides = [f"{group}.{key}={value}" for group in ("robot", "gripper")
                 for key, value in config[group].items() if isinstance(value, float)]
    assert len(",".join(overrides)) > NAME_MAX
    return overrides


def sweep(tmp: Path, name: str, *overrides: str) -> tuple[subprocess.CompletedProcess, Path]:
    out = tmp / name
    result = subprocess.run(
        [
            sys.executable, "-m", "pbtangle", "-m", *SWEEP, *CHEAP, *ONE_AT_A_TIME,
            f"pile_cache={tmp / 'piles'}", f"hydra.sweep.dir={out}", *overrides,
        ],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp,
    )
    return result, out


def rows_by_strategy(out: Path) -> dict[str, pd.DataFrame]:
    frames = [pd.read_csv(path) for path in sorted(out.glob("*/trials.csv"))]
    return {str(frame["strategy"].iloc[0]): frame for frame in frames}


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("launchers")  # one pile cache for every sweep: the pile is poured once


@pytest.fixture(scope="module")
def submitit_sweep(workdir):
    return sweep(workdir, "submitit", "hydra/launcher=submitit_local")


@pytest.fixture(scope="module")
def joblib_sweep(workdir):
    """Both cores' launcher, with worker processes (loky), fed one job at a time; its
    jobs' overrides are too long for a directory name."""
    return sweep(workdir, "joblib", "hydra/launcher=local_parallel", "hydra.launcher.n_jobs=2", *restated_defaults())


@pytest.fixture(scope="module")
def same_process_sweep(workdir):
    """joblib with n_jobs=1 runs the jobs one after the other in one process: a reused worker, for sure."""
    return sweep(workdir, "same_process", "hydra/launcher=local_parallel", "hydra.launcher.n_jobs=1")


# --- composition ---------------------------------------------------------------------------


def test_local_parallel_is_joblib_with_one_process_per_core():
    launcher = hydra_config("hydra/launcher=local_parallel").launcher
    assert launcher._target_ == "hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher"
    assert launcher.n_jobs == -1 and launcher.prefer == "processes"
    assert hydra_config("hydra/launcher=joblib", "hydra.launcher.n_jobs=2").launcher.n_jobs == 2


def test_slurm_asks_for_one_core_per_job_and_takes_the_partition_from_the_command_line():
    launcher = hydra_config("hydra/launcher=slurm", "hydra.launcher.partition=cpu").launcher
    assert launcher._target_ == "hydra_plugins.hydra_submitit_launcher.submitit_launcher.SlurmLauncher"
    assert launcher.cpus_per_task == 1 and launcher.tasks_per_node == 1 and launcher.nodes == 1
    assert launcher.mem_gb == 2 and launcher.timeout_min == 60 and launcher.array_parallelism == 64
    assert launcher.partition == "cpu"
    assert hydra_config("hydra/launcher=slurm").launcher.partition is None


def test_submitit_local_composes():
    launcher = hydra_config("hydra/launcher=submitit_local").launcher
    assert launcher._target_ == "hydra_plugins.hydra_submitit_launcher.submitit_launcher.LocalLauncher"


@pytest.mark.skipif(not HAVE_RAY, reason="hydra-ray-launcher is not installed (pip install '.[ray]')")
def test_ray_local_starts_a_local_ray_with_one_core_per_job():
    launcher = hydra_config("hydra/launcher=ray_local").launcher
    assert launcher._target_ == "hydra_plugins.hydra_ray_launcher.ray_launcher.RayLauncher"
    assert launcher.ray.init.address is None and launcher.ray.remote.num_cpus == 1


# --- real sweeps ---------------------------------------------------------------------------


def assert_one_row_per_job(result: subprocess.CompletedProcess, out: Path) -> None:
    assert result.returncode == 0, result.stderr[-3000:]
    rows = rows_by_strategy(out)
    assert sorted(rows) == ["fp", "random"]
    assert all(len(frame) == 1 and list(frame["trial"]) == [0] for frame in rows.values())


def test_a_two_job_sweep_runs_through_submitit_local(submitit_sweep):
    result, out = submitit_sweep
    assert_one_row_per_job(result, out)
    results = sorted((out / ".submitit").glob("*/*_result.pkl"))  # <job id>/<job id>_0_result.pkl
    assert len({path.parent.name for path in results}) == 2, "the jobs did not run as two submitit jobs"


def test_a_two_job_sweep_runs_through_joblib_workers(joblib_sweep):
    result, out = joblib_sweep
    assert "Joblib.Parallel(n_jobs=2,backend=loky" in result.stdout + result.stderr
    assert_one_row_per_job(result, out)


def test_a_job_after_another_in_the_same_process_gives_the_rows_of_a_fresh_process(submitit_sweep, same_process_sweep):
    """`random` ran after `fp` in one process here, and in a process of its own under submitit."""
    (fresh, fresh_out), (reused, reused_out) = submitit_sweep, same_process_sweep
    assert_one_row_per_job(reused, reused_out)
    assert fresh.returncode == 0, fresh.stderr[-3000:]
    for strategy in ("fp", "random"):
        a = rows_by_strategy(fresh_out)[strategy].drop(columns=list(TIMING_COLUMNS))
        b = rows_by_strategy(reused_out)[strategy].drop(columns=list(TIMING_COLUMNS))
        pd.testing.assert_frame_equal(a, b)


@pytest.mark.skipif(not HAVE_RAY, reason="hydra-ray-launcher is not installed (pip install '.[ray]')")
def test_a_two_job_sweep_runs_through_a_local_ray(workdir):
    # num_cpus=1: the local Ray runs one job at a time (see the module docstring)
    result, out = sweep(workdir, "ray", "hydra/launcher=ray_local", "hydra.launcher.ray.init.num_cpus=1")
    assert "Ray Launcher is launching" in result.stdout + result.stderr
    assert_one_row_per_job(result, out)
