"""Mass-constrained picking (SPEC 4.6): a model m = N(w) of picked mass against aperture.

The model is fitted on training picks and inverted, w = N^-1(m_t), to choose the
aperture that should lift a target mass.  Two models share one interface: the
study's least-squares line (``skill=linear``) and a monotone non-linear curve
(``skill=monotone``, SPEC 7) for materials whose mass does not grow linearly with the
opening.  Only an increasing model can be inverted, so a fit that does not increase
is refused.  A fitted model is saved as JSON, so that the wild-rocket model of E6 is
applied unchanged to parsley in E7.
"""

from __future__ import annotations

import json
import math
import warnings
from abc import ABC, abstractmethod
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import ClassVar, NamedTuple, Self

import numpy as np
from scipy import stats
from scipy.optimize import isotonic_regression

from pbtangle.config import MAX_APERTURE_MM

# The gripper's range is (0, 71.12] mm; this is its open lower end made concrete.
# Plates 1 mm apart can hold no strand or staple (stems and wires are 0.55-2.5 mm thick).
MIN_APERTURE_MM = 1.0
MIN_TRAINING_PICKS = 3  # a line through 2 points has no residuals, so no standard error
MODEL_FILE = "mass_model.json"  # the name a job saves its fitted model under
MODEL_FORMAT = 1  # bump when the JSON layout changes, so an old file is refused, not misread


class SkillError(ValueError):
    """A picking model that cannot be fitted, inverted or read; the message says why."""


class ApertureClipped(UserWarning):
    """The target mass is outside what the model reaches; the nearest reachable aperture is used."""


class ApertureChoice(NamedTuple):
    """The aperture for a target mass, and whether the target was out of the model's reach."""

    aperture_mm: float
    clipped: bool


@dataclass(frozen=True)
class ApertureSummary:
    """The training picks at one aperture."""

    aperture_mm: float
    n: int
    mean_g: float
    sd_g: float | None  # None for a single pick


@dataclass(frozen=True)
class TrainingSummary:
    """What a model was fitted on, saved with it so a reader can judge where it applies."""

    material: str
    n: int
    per_aperture: tuple[ApertureSummary, ...]

    @classmethod
    def of(cls, apertures_mm: np.ndarray, masses_g: np.ndarray, material: str) -> TrainingSummary:
        rows = []
        for aperture in np.unique(apertures_mm):
            masses = masses_g[apertures_mm == aperture]
            sd = float(np.std(masses, ddof=1)) if len(masses) > 1 else None
            rows.append(ApertureSummary(float(aperture), len(masses), float(np.mean(masses)), sd))
        return cls(material, len(masses_g), tuple(rows))

    @classmethod
    def from_dict(cls, data: dict) -> TrainingSummary:
        return cls(data["material"], data["n"], tuple(ApertureSummary(**row) for row in data["per_aperture"]))


def training_data(apertures_mm, masses_g) -> tuple[np.ndarray, np.ndarray]:
    """The training picks as arrays, refused when no model could be fitted on them."""
    apertures = np.asarray(apertures_mm, dtype=float).ravel()
    masses = np.asarray(masses_g, dtype=float).ravel()
    if apertures.shape != masses.shape:
        raise SkillError(f"{len(apertures)} apertures but {len(masses)} picked masses: one of each per training pick")
    if not (np.all(np.isfinite(apertures)) and np.all(np.isfinite(masses))):
        raise SkillError("training picks contain NaN or infinite values; drop invalid trials first")
    if len(apertures) < MIN_TRAINING_PICKS:
        raise SkillError(f"{len(apertures)} training picks: at least {MIN_TRAINING_PICKS} are needed")
    if np.any(apertures <= 0.0) or np.any(apertures > MAX_APERTURE_MM):
        raise SkillError(f"training apertures must lie in (0, {MAX_APERTURE_MM}] mm, got {apertures.min():g}-{apertures.max():g} mm")
    if len(np.unique(apertures)) < 2:
        raise SkillError(f"all training picks are at {apertures[0]:g} mm: a mass-aperture model needs at least two apertures")
    return apertures, masses


class MassModel(ABC):
    """Picked mass against aperture: fit on training picks, predict, invert, save."""

    kind: ClassVar[str]

    def __init__(self) -> None:
        self.training: TrainingSummary | None = None
        self.standard_error_g = math.nan  # residual standard deviation: the scatter of picks about the model

    def fit(self, apertures_mm, masses_g, material: str) -> Self:
        """Fit on training picks (mm, g) of ``material``; refused unless mass increases with aperture."""
        apertures, masses = training_data(apertures_mm, masses_g)
        self._fit(apertures, masses)
        residuals = masses - self._predict(apertures)
        dof = len(masses) - self.n_parameters
        self.standard_error_g = float(np.sqrt(np.sum(residuals**2) / dof)) if dof > 0 else math.nan
        self.training = TrainingSummary.of(apertures, masses, material)
        return self

    @property
    def material(self) -> str:
        return self._fitted().material

    def predict(self, aperture_mm):
        """Expected picked mass (g) at ``aperture_mm`` (scalar or array)."""
        self._fitted()
        return self._predict(aperture_mm)

    def aperture_for(self, target_mass_g: float) -> ApertureChoice:
        """w = N^-1(m_t), clipped to where the model and the gripper reach (with an :class:`ApertureClipped` warning)."""
        self._fitted()
        if not target_mass_g > 0.0:
            raise SkillError(f"target mass {target_mass_g} g must be positive")
        wanted = self._invert(target_mass_g)
        low, high = self.aperture_range
        aperture = float(min(max(wanted, low), high))
        clipped = aperture != wanted
        if clipped:
            warnings.warn(
                f"target {target_mass_g:g} g is outside what the {self.kind} model of {self.material} reaches "
                f"in [{low:g}, {high:g}] mm ({self.predict(low):.3g}-{self.predict(high):.3g} g); using {aperture:g} mm",
                ApertureClipped,
                stacklevel=2,
            )
        return ApertureChoice(aperture, clipped)

    def save(self, path: Path | str) -> Path:
        """Write the model, what it was trained on and its error as JSON."""
        training = self._fitted()
        document = {
            "format": MODEL_FORMAT,
            "kind": self.kind,
            "standard_error_g": _finite_or_none(self.standard_error_g),
            "parameters": self._parameters(),
            "training": asdict(training),
        }
        path = Path(path)
        path.write_text(json.dumps(document, indent=2, allow_nan=False))
        return path

    def _fitted(self) -> TrainingSummary:
        if self.training is None:
            raise SkillError(f"the {self.kind} model is not fitted: call fit() or load_model() first")
        return self.training

    @property
    @abstractmethod
    def n_parameters(self) -> int:
        """Degrees of freedom the fit uses up (for the standard error)."""

    @property
    @abstractmethod
    def aperture_range(self) -> tuple[float, float]:
        """The apertures (mm) the model may answer with."""

    @abstractmethod
    def _predict(self, aperture_mm): ...

    @abstractmethod
    def _fit(self, apertures: np.ndarray, masses: np.ndarray) -> None: ...

    @abstractmethod
    def _invert(self, target_mass_g: float) -> float:
        """The aperture for ``target_mass_g``, unclipped (+-inf past the model's reach)."""

    @abstractmethod
    def _parameters(self) -> dict: ...

    @abstractmethod
    def _restore(self, parameters: dict) -> None: ...


class LinearMassModel(MassModel):
    """The study's model (SPEC 4.6): least squares m = slope * w + intercept."""

    kind = "linear"
    n_parameters = 2
    aperture_range = (MIN_APERTURE_MM, MAX_APERTURE_MM)

    def _fit(self, apertures: np.ndarray, masses: np.ndarray) -> None:
        line = stats.linregress(apertures, masses)
        if not line.slope > 0.0:
            raise SkillError(
                f"the fitted slope is {line.slope:.4g} g/mm: picked mass does not increase with aperture, "
                "so the linear model cannot be inverted for a target mass"
            )
        self.slope = float(line.slope)  # g/mm
        self.intercept = float(line.intercept)  # g
        self.slope_se = float(line.stderr)
        self.intercept_se = float(line.intercept_stderr)
        self.r_squared = float(line.rvalue**2)

    def _predict(self, aperture_mm):
        return self.slope * np.asarray(aperture_mm, dtype=float) + self.intercept

    def _invert(self, target_mass_g: float) -> float:
        return (target_mass_g - self.intercept) / self.slope

    def _parameters(self) -> dict:
        return {
            "slope_g_per_mm": self.slope,
            "intercept_g": self.intercept,
            "slope_se": _finite_or_none(self.slope_se),
            "intercept_se": _finite_or_none(self.intercept_se),
            "r_squared": _finite_or_none(self.r_squared),
        }

    def _restore(self, parameters: dict) -> None:
        self.slope = parameters["slope_g_per_mm"]
        self.intercept = parameters["intercept_g"]
        self.slope_se = _nan_if_none(parameters["slope_se"])
        self.intercept_se = _nan_if_none(parameters["intercept_se"])
        self.r_squared = _nan_if_none(parameters["r_squared"])


class MonotoneMassModel(MassModel):
    """Increasing piecewise-linear mass curve: isotonic regression, centred (Oron & Flournoy 2017).

    The mean mass at each training aperture is made non-decreasing by isotonic
    regression (pool adjacent violators, weighted by picks).  Each pooled block becomes
    one knot at its pick-weighted mean aperture, so consecutive knots rise strictly and
    the straight lines between them can be inverted.  Beyond the outer knots the curve
    is flat: the model claims nothing outside the apertures it was trained on.
    """

    kind = "monotone"

    def _fit(self, apertures: np.ndarray, masses: np.ndarray) -> None:
        distinct, index, counts = np.unique(apertures, return_inverse=True, return_counts=True)
        means = np.bincount(index, weights=masses) / counts
        pooled = isotonic_regression(means, weights=counts, increasing=True)
        starts, ends = pooled.blocks[:-1], pooled.blocks[1:]
        knots = [np.average(distinct[s:e], weights=counts[s:e]) for s, e in zip(starts, ends)]
        if len(knots) < 2:
            raise SkillError(
                f"the monotone fit is flat ({pooled.x[0]:.4g} g at every aperture from {distinct[0]:g} to "
                f"{distinct[-1]:g} mm): picked mass does not increase with aperture, so it cannot be inverted"
            )
        self.knots_mm = np.asarray(knots, dtype=float)
        self.levels_g = np.asarray(pooled.x[starts], dtype=float)

    @property
    def n_parameters(self) -> int:
        return len(self.knots_mm)

    @property
    def aperture_range(self) -> tuple[float, float]:
        return float(self.knots_mm[0]), float(self.knots_mm[-1])

    def _predict(self, aperture_mm):
        return np.interp(aperture_mm, self.knots_mm, self.levels_g)

    def _invert(self, target_mass_g: float) -> float:
        return float(np.interp(target_mass_g, self.levels_g, self.knots_mm, left=-math.inf, right=math.inf))

    def _parameters(self) -> dict:
        return {"knots_mm": self.knots_mm.tolist(), "levels_g": self.levels_g.tolist()}

    def _restore(self, parameters: dict) -> None:
        self.knots_mm = np.asarray(parameters["knots_mm"], dtype=float)
        self.levels_g = np.asarray(parameters["levels_g"], dtype=float)


MODEL_KINDS: dict[str, type[MassModel]] = {"linear": LinearMassModel, "monotone": MonotoneMassModel}


def make_model(kind: str) -> MassModel:
    """An unfitted model of ``kind`` (the ``skill`` option)."""
    if kind not in MODEL_KINDS:
        raise SkillError(f"skill: unknown model kind {kind!r}; choose one of {', '.join(MODEL_KINDS)}")
    return MODEL_KINDS[kind]()


def load_model(path: Path | str) -> MassModel:
    """A model saved by :meth:`MassModel.save`, ready to invert without refitting."""
    path = Path(path)
    try:
        document = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise SkillError(f"cannot read a picking model from {path}: {error}") from None
    if document.get("format") != MODEL_FORMAT:
        raise SkillError(f"{path}: model format {document.get('format')!r}, this code reads format {MODEL_FORMAT}")
    model = make_model(document.get("kind"))
    try:
        model._restore(document["parameters"])
        model.standard_error_g = _nan_if_none(document["standard_error_g"])
        model.training = TrainingSummary.from_dict(document["training"])
    except (KeyError, TypeError) as error:
        raise SkillError(f"{path}: not a complete {model.kind} model ({type(error).__name__}: {error})") from None
    return model


def picking_error(picked_g, target_g):
    """SPEC 1's picking error PE = |m_t - m_n|, in grams."""
    return np.abs(np.asarray(target_g, dtype=float) - np.asarray(picked_g, dtype=float))


def percentage_error(picked_g, target_g):
    """PE as a percentage of the target, 100 |m_t - m_n| / m_t: comparable across target masses."""
    target = np.asarray(target_g, dtype=float)
    if not np.all(target > 0.0):
        raise SkillError("a target mass is zero, negative or missing: the percentage error needs a positive target")
    return 100.0 * picking_error(picked_g, target) / target


def _finite_or_none(value: float) -> float | None:
    """JSON has no NaN; an undefined statistic is saved as null."""
    return float(value) if math.isfinite(value) else None


def _nan_if_none(value: float | None) -> float:
    return math.nan if value is None else float(value)
