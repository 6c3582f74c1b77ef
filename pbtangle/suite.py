"""Experiments made of steps: run other presets, fit picking models between them.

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

A ``run`` part may set its own ``sweep_limit`` (smoke's E6 and E7 pick at one target mass
each), ``min_sweep``, the fewest values of each axis it keeps under any limit (E6's
training keeps 3 apertures, the 3 picks a method's fit needs), and ``overrides`` of its
own, after ``experiment.part_overrides`` (smoke grips herbs more cheaply than staples).

``experiment.workers`` (default 1) runs that many parts at a time, each as soon as what it
depends on has finished: a ``fit`` waits for the run it reads, a ``run`` with ``needs``
for the fits that make those models (or, when they are made elsewhere, for every part
before it), and any other ``run`` for nothing.  So E6's two plants train at once.
"""

from __future__ import annotations

import json
import logging
import subprocess
import sys
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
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


def run_suite(
    run: RunConfig, parts: list[dict], user_overrides: list[str], part_overrides: list[str], output: Path, workers: int = 1
) -> Path:
    """Run ``parts`` under ``output``, ``workers`` at a time as their dependencies allow; returns the combined report."""
    models_dir = Path(run.models_dir).resolve()
    shared = [
        f"trials_scale={run.trials_scale}",
        f"seed={run.seed}",
        f"paired={str(run.paired).lower()}",
        f"models_dir={models_dir}",
        f"skill.kind={run.skill.kind}",
        *([] if run.pile_cache is None else [f"pile_cache={Path(run.pile_cache).resolve()}"]),
    ]
    own = {"experiment", "sweep_limit", *map(key, shared)}
    passed = [o for o in user_overrides if key(o) not in own and not key(o).startswith(("hydra.", "experiment."))]
    if workers < 1:
        raise ConfigError(f"experiment.workers: {workers} must be at least 1")
    output.mkdir(parents=True, exist_ok=True)

    def do(part: dict) -> dict:
        if "run" in part:
            missing = [m for m in part.get("needs", []) if not (models_dir / f"{m}.json").exists()]
            if missing:
                return {"part": part["run"], "status": "skipped", "reason": f"no fitted model {', '.join(missing)}"}
            limit = part.get("sweep_limit", run.sweep_limit)
            if limit is not None:
                limit = max(limit, part.get("min_sweep", 1))
            limited = [] if limit is None else [f"sweep_limit={limit}", *limited_sweep(part["run"], limit)]
            nested = [f"++experiment.workers={workers}"] if preset(part["run"]).get("experiment", {}).get("parts") else []
            own_overrides = part.get("overrides", [])
            run_part(part["run"], output / part["run"], [*shared, *part_overrides, *own_overrides, *passed, *limited, *nested])
            return {"part": part["run"], "status": "done"}
        try:
            path = fit_part(part["fit"], output, models_dir, run.skill.kind)
            return {"part": f"fit {part['fit']['model']}", "status": "done", "model": str(path)}
        except SkillError as error:  # a training set that does not increase: recorded, the parts needing it skip
            log.warning("suite: model %s refused: %s", part["fit"]["model"], error)
            return {"part": f"fit {part['fit']['model']}", "status": "refused", "reason": str(error)}

    outcomes: dict[int, dict] = {}
    waiting = dict(enumerate(dependencies(parts)))
    running: dict[Future, int] = {}
    with ThreadPoolExecutor(max_workers=workers) as pool:
        while waiting or running:
            ready = [i for i, needs in waiting.items() if needs <= outcomes.keys()]
            for i in ready[: workers - len(running)]:
                del waiting[i]
                running[pool.submit(do, parts[i])] = i
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in finished:  # a failed part raises here: no new part starts, the pool lets the running ones finish
                outcomes[running.pop(future)] = future.result()
            (output / SUITE_FILE).write_text(json.dumps([outcomes[i] for i in sorted(outcomes)], indent=2))
    return write_report(output)


def dependencies(parts: list[dict]) -> list[set[int]]:
    """For each part, the indices of the earlier parts that must finish before it starts."""
    made_by, needs = {}, []
    for i, part in enumerate(parts):
        if "fit" in part:
            reads = {j for j in range(i) if parts[j].get("run") == part["fit"]["results"]}
            needs.append(reads or set(range(i)))
            made_by[part["fit"]["model"]] = i
        elif "run" not in part:
            raise ConfigError(f"experiment.parts: {part} is neither a 'run' nor a 'fit' step")
        elif all(m in made_by for m in part.get("needs", [])):
            needs.append({made_by[m] for m in part.get("needs", [])})
        else:  # a model made elsewhere (E7 needs E6's, fitted inside E6's own suite): after everything before it
            needs.append(set(range(i)))
    return needs


def key(override: str) -> str:
    """The config key an override sets (``++experiment.workers=2`` -> ``experiment.workers``)."""
    return override.split("=")[0].lstrip("+~")


def preset(name: str):
    """A preset's own YAML, uncomposed."""
    return OmegaConf.load(resource_dir("conf") / "experiment" / f"{name}.yaml")


def limited_sweep(name: str, limit: int) -> list[str]:
    """Override of a preset's sweep keeping every strategy and material, and ``limit`` values of the other axes."""
    params = preset(name).get("hydra", {}).get("sweeper", {}).get("params")
    if not params:
        return []
    kept = {k: str(v).split(",") if k in WHOLE_AXES else str(v).split(",")[:limit] for k, v in params.items()}
    return ["hydra.sweeper.params={" + ",".join(f"{k}:'{','.join(v)}'" for k, v in kept.items()) + "}"]


def run_part(name: str, directory: Path, overrides: list[str]) -> None:
    """One preset as its own child run, in ``directory`` (its sweep or run dir)."""
    command = [
        sys.executable,
        "-m",
        "pbtangle",
        f"experiment={name}",
        *overrides,
        f"hydra.sweep.dir={directory}",
        f"hydra.run.dir={directory}",
    ]
    log.info("suite: %s", " ".join(command[2:]))
    finished = subprocess.run(command)
    if finished.returncode != 0:
        raise ConfigError(f"experiment.parts: {name} failed (exit {finished.returncode}); see its log in {directory}")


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
