"""The Hydra app: ``python -m pbtangle [overrides]`` runs one job and writes its results."""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra import compose
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from pbtangle.calibration import write_evaluation
from pbtangle.config import ConfigError, register, resolve
from pbtangle.experiment import TRIALS_FILE, run_trials, summary
from pbtangle.suite import run_suite
from pbtangle.sim.assets import resource_dir

log = logging.getLogger("pbtangle")
register()


def calibrate(cfg: DictConfig, output: Path) -> float:
    """One calibration evaluation: every rig condition with this job's parameters, scored against the rig.

    Each condition is the job's own overrides plus the condition's, composed afresh,
    and runs into a subdirectory; the loss is returned for the Optuna sweeper.
    """
    calibration = cfg.experiment.calibration
    task = list(HydraConfig.get().overrides.task)
    for name, condition in calibration.conditions.items():
        run_trials(compose(config_name="config", overrides=[*task, *condition]), output / name, experiment=cfg.experiment.name)
    searched = HydraConfig.get().sweeper.get("params") or {}
    fit = write_evaluation(output, calibration.target, {key: OmegaConf.select(cfg, key) for key in searched})
    log.info("%s: loss %.4g (%s)", calibration.target, fit.loss, "within tolerance" if fit.passed else "outside tolerance")
    return fit.loss


@hydra.main(config_path=str(resource_dir("conf")), config_name="config", version_base="1.3")
def app(cfg: DictConfig) -> float | None:
    output = Path(HydraConfig.get().runtime.output_dir)
    experiment = cfg.experiment.name if cfg.get("experiment") else "default"
    try:
        if cfg.get("experiment") and cfg.experiment.get("calibration"):
            return calibrate(cfg, output)
        if cfg.get("experiment") and cfg.experiment.get("parts"):
            steps = OmegaConf.to_container(cfg.experiment.parts, resolve=True)
            part_overrides = list(cfg.experiment.get("part_overrides", []))
            workers = int(cfg.experiment.get("workers", 1))
            report = run_suite(resolve(cfg), steps, list(HydraConfig.get().overrides.task), part_overrides, output, workers)
            log.info("%s finished -> %s", experiment, report)
            return
        frame = run_trials(cfg, output, experiment=experiment)
    except ConfigError as error:
        log.error("invalid configuration: %s", error)
        sys.exit(2)
    log.info("%s -> %s", summary(frame), output / TRIALS_FILE)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
