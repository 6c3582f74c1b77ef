"""Pair friction coefficients as Bullet needs them.

Bullet gives every body one friction value and uses the *product* of the two
values for a contact (measured: two bodies at 0.5 slide at mu = 0.25).  A config
states the coefficient of a pair, as tables do (steel on steel 0.4-0.6), so the
per-body values are derived here: items get sqrt(mu_item_item), and the plates
get mu_item_plate / sqrt(mu_item_item), which makes both pairs come out as stated.
"""

from __future__ import annotations

import math

from pbtangle.config import require


def item_surface(item_item: float) -> float:
    """Per-body value of an item so that two items touch at ``item_item``."""
    return math.sqrt(item_item)


def plate_surface(item_item: float, item_plate: float) -> float:
    """Per-body value of a plate so that it touches an item at ``item_plate``."""
    return item_plate / item_surface(item_item)


def check_pair(item_item: float, item_plate: float) -> None:
    """Stop on coefficients that no pair of per-body values can give."""
    require(item_item > 0, "material.friction", f"{item_item} must be positive (item on item)")
    require(item_plate >= 0, "material.plate_friction", f"{item_plate} must not be negative (item on plate)")
