"""Experiments made of steps: run other presets in order, fit picking models between them.

Most presets are one sweep (``hydra.mode: MULTIRUN`` inside the preset).  Some are a
sequence: E6 trains on picks at several apertures, fits the model, then picks to target
masses with it; ``smoke`` runs every preset.  Such a preset lists ``experiment.parts``:

    - run: e6_train_plastic_herb        # another preset, run as its own sweep
    - fit: {results: e6_train_plastic_herb, where: {strategy: gi}, model: e6_plastic_herb_gi, material: plastic_herb}

Each ``run`` part is started exactly as a user would start it (``python -m pbtangle
experiment=<name>``) in a child process with its own sweep directory under this job's
output, so it meets the same validation, caching, resume and report as a direct run.  The
parent's command-line overrides and ``experiment.part_overrides`` are passed down.  A
fit that the skill refuses (mass does not increase with aperture) is recorded, and the
parts that ``needs`` its model are skipped with the reason, in ``suite.json``.
"""

from __future__ import annotations

import json
import logging
import subprocess
import sys
from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

from pbtangle.config import ConfigError, RunConfig
from pbtangle.experiment import TRIALS_FILE
from pbtangle.report import write_report
from pbtangle.sim.assets import resource_dir
from pbtangle.skill import SkillError, make_model

log = logging.getLogger("pbtangle")
SUITE_FILE = "suite.json"  # what each part did: done, refused (a model fit) or skipped (and why)
WHOLE_AXES = ("strategy", "material")  # a limited sweep still tries every method and material


def run_suite(run: RunConfig, parts: list[dict], user_overrides: list[str], part_overrides: list[str], output: Path) -> Path:
    """Run ``parts`` in order under ``output``; returns the combined report."""
    models_dir = Path(run.models_dir).resolve()
    shared = [
        f"trials_scale={run.trials_scale}",
        f"seed={run.seed}",
        f"paired={str(run.paired).lower()}",
        f"models_dir={models_dir}",
        f"skill.kind={run.skill.kind}",
        *([] if run.sweep_limit is None else [f"sweep_limit={run.sweep_limit}"]),
        *([] if run.pile_cache is None else [f"pile_cache={Path(run.pile_cache).resolve()}"]),
    ]
    own = {"experiment", *(s.split("=")[0] for s in shared)}
    passed = [o for o in user_overrides if o.split("=")[0].lstrip("+~") not in own and not o.startswith("hydra.")]
    outcomes = []
    for part in parts:
        if "run" in part:
            missing = [m for m in part.get("needs", []) if not (models_dir / f"{m}.json").exists()]
            if missing:
                outcomes.append({"part": part["run"], "status": "skipped", "reason": f"no fitted model {', '.join(missing)}"})
            else:
                limited = [] if run.sweep_limit is None else limited_sweep(part["run"], run.sweep_limit)
                run_part(part["run"], output / part["run"], [*shared, *part_overrides, *passed, *limited])
                outcomes.append({"part": part["run"], "status": "done"})
        elif "fit" in part:
            try:
                path = fit_part(part["fit"], output, models_dir, run.skill.kind)
                outcomes.append({"part": f"fit {part['fit']['model']}", "status": "done", "model": str(path)})
            except SkillError as error:  # a training set that does not increase: recorded, the parts needing it skip
                log.warning("suite: model %s refused: %s", part["fit"]["model"], error)
                outcomes.append({"part": f"fit {part['fit']['model']}", "status": "refused", "reason": str(error)})
        else:
            raise ConfigError(f"experiment.parts: {part} is neither a 'run' nor a 'fit' step")
        (output / SUITE_FILE).write_text(json.dumps(outcomes, indent=2))
    return write_report(output)


def limited_sweep(preset: str, limit: int) -> list[str]:
    """Override of a preset's sweep keeping every strategy and material, and ``limit`` values of the other axes."""
    params = OmegaConf.load(resource_dir("conf") / "experiment" / f"{preset}.yaml").get("hydra", {}).get("sweeper", {}).get("params")
    if not params:
        return []
    kept = {k: str(v).split(",") if k in WHOLE_AXES else str(v).split(",")[:limit] for k, v in params.items()}
    return ["hydra.sweeper.params={" + ",".join(f"{k}:'{','.join(v)}'" for k, v in kept.items()) + "}"]


def run_part(preset: str, directory: Path, overrides: list[str]) -> None:
    """One preset as its own child run, in ``directory`` (its sweep or run dir)."""
    command = [
        sys.executable,
        "-m",
        "pbtangle",
        f"experiment={preset}",
        *overrides,
        f"hydra.sweep.dir={directory}",
        f"hydra.run.dir={directory}",
    ]
    log.info("suite: %s", " ".join(command[2:]))
    finished = subprocess.run(command)
    if finished.returncode != 0:
        raise ConfigError(f"experiment.parts: {preset} failed (exit {finished.returncode}); see its log in {directory}")


def fit_part(step: dict, output: Path, models_dir: Path, kind: str) -> Path:
    """Fit ``kind`` on the valid, kept picks of a finished part and save it as ``models_dir``/<model>.json."""
    models_dir.mkdir(parents=True, exist_ok=True)
    (models_dir / f"{step['model']}.json").unlink(missing_ok=True)  # a refused refit must not leave an old model behind
    files = sorted((output / step["results"]).rglob(TRIALS_FILE))
    if not files:
        raise ConfigError(f"experiment.parts: no {TRIALS_FILE} under {output / step['results']} to fit a model on")
    picks = pd.concat([pd.read_csv(f) for f in files], ignore_index=True)
    kept = picks[picks["valid"].astype(bool) & ~picks["discarded"].astype(bool)]
    for column, value in step.get("where", {}).items():
        kept = kept[kept[column] == value]
    model = make_model(kind).fit(kept["aperture_mm"], kept["picked_mass_g"], material=step["material"])
    path = model.save(models_dir / f"{step['model']}.json")
    log.info("suite: fitted %s model on %d picks of %s -> %s (s.e. %.3f g)", kind, len(kept), step["material"], path, model.standard_error_g)
    return path
