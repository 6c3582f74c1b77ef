"""The load cell that weighs a pick: 10 kg parallel beam through an HX711 (SPEC 2).

Pure numpy: it turns the true lifted mass into the reading the rig would record, with
the amplifier's noise floor, a fixed calibration error within the combined error and
the practical resolution (HARDWARE.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pbtangle.config import SceneConfig


@dataclass(frozen=True)
class ScaleModel:
    capacity: float  # g
    error: float  # combined error, as a fraction of the reading
    noise: float  # g RMS
    resolution: float  # g
    gain: float = 1.0  # calibration gain of this scale (drawn once per job)

    @classmethod
    def from_scene(cls, scene: SceneConfig, rng: np.random.Generator) -> ScaleModel:
        """A scale whose gain error (within the combined error) is drawn once, like one physical load cell."""
        return cls(
            capacity=scene.scale_capacity,
            error=scene.scale_error,
            noise=scene.scale_noise,
            resolution=scene.scale_resolution,
            gain=1.0 + rng.uniform(-scene.scale_error, scene.scale_error),
        )

    def read(self, true_mass_g: float, rng: np.random.Generator) -> float:
        """Reading (g) for ``true_mass_g``: gain, noise, then rounding to the resolution.

        A tared HX711 reads either side of zero, so an empty or near-empty pick can read
        below 0 g; clipping there would bias light picks upwards (by +0.06 g on an empty
        pick at 0.15 g noise).  Only the load cell's capacity bounds the reading.
        """
        raw = self.gain * true_mass_g + rng.normal(0.0, self.noise)
        quantised = round(raw / self.resolution) * self.resolution
        return float(min(quantised, self.capacity))
