"""Shared fixtures (composing the real Hydra config without running the app) and the suite's order."""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from pbtangle.config import register
from pbtangle.sim.assets import resource_dir


def pytest_collection_modifyitems(items):
    """Tests marked ``longest`` start first: on two workers the smoke run (some 10 min) then overlaps
    everything else instead of starting after a part of it."""
    items.sort(key=lambda item: item.get_closest_marker("longest") is None)


@pytest.fixture
def compose_config():
    """compose_config(overrides) -> the DictConfig `python -m pbtangle` would run."""
    register()

    def _compose(overrides=(), with_hydra=False):
        GlobalHydra.instance().clear()
        with initialize_config_dir(config_dir=str(resource_dir("conf")), version_base="1.3"):
            return compose(config_name="config", overrides=list(overrides), return_hydra_config=with_hydra)

    yield _compose
    GlobalHydra.instance().clear()
