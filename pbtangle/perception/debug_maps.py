"""Pictures of one GI / SnP evaluation, drawn like the study's figure, to check picks by eye.

numpy + OpenCV only. Each map is colour-mapped on its own range and overlaid with
the pick u (white cross), the entanglement peak v (magenta dot), the line of peak
entanglement through both (magenta) and the outlines of the plates placed at u
(white): the depth image, the GI score map f and the entanglement map G'.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from pbtangle.perception.graspability import GraspResult, GripperFootprint, gripper_masks
from pbtangle.perception.observation import Observation

WHITE = (255, 255, 255)
MAGENTA = (255, 0, 255)
LABEL_HEIGHT = 16  # px of black strip above each map for its caption


def _colour(values: np.ndarray | None, shape: tuple[int, int]) -> np.ndarray:
    """BGR image of ``values`` stretched over their whole range (black if absent)."""
    if values is None:
        return np.zeros((*shape, 3), dtype=np.uint8)
    low, high = float(values.min()), float(values.max())
    scaled = np.clip((values - low) / max(high - low, 1e-12), 0.0, 1.0)
    return cv2.applyColorMap(np.rint(255.0 * scaled).astype(np.uint8), cv2.COLORMAP_TURBO)


def _plate_outlines(result: GraspResult, gripper: GripperFootprint, pixel_size: float, shape) -> list[np.ndarray]:
    """Contours of the exact plate masks GI tested at u (one per plate)."""
    _, plates = gripper_masks(gripper, result.yaw, pixel_size)
    half = plates.shape[0] // 2
    col, row = result.pixel
    canvas = np.zeros((shape[0] + 2 * half, shape[1] + 2 * half), dtype=np.uint8)  # room for plates off the image
    canvas[row : row + 2 * half + 1, col : col + 2 * half + 1] = plates.astype(np.uint8)
    contours, _ = cv2.findContours(canvas, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    return [contour - half for contour in contours]


def _overlay(image: np.ndarray, result: GraspResult, gripper: GripperFootprint, pixel_size: float, caption: str):
    """Draw u, v, the line u→v and the plates on ``image`` and put ``caption`` above it."""
    if result.pixel is not None:
        cv2.drawContours(image, _plate_outlines(result, gripper, pixel_size, image.shape), -1, WHITE, 1)
        if result.entanglement_pixel is not None:
            u, v = np.array(result.pixel), np.array(result.entanglement_pixel)
            reach = (v - u) / np.linalg.norm(v - u) * sum(image.shape[:2])  # the whole line, clipped by OpenCV
            cv2.line(image, tuple(np.rint(u - reach).astype(int)), tuple(np.rint(u + reach).astype(int)), MAGENTA, 1)
            cv2.circle(image, tuple(int(c) for c in v), 3, MAGENTA, -1)
        cv2.drawMarker(image, tuple(int(c) for c in result.pixel), WHITE, cv2.MARKER_CROSS, 9, 1)
    strip = np.zeros((LABEL_HEIGHT, image.shape[1], 3), dtype=np.uint8)
    cv2.putText(strip, caption, (3, LABEL_HEIGHT - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.4, WHITE, 1, cv2.LINE_AA)
    return np.vstack([strip, image])


def save_debug_maps(
    result: GraspResult,
    observation: Observation,
    path_prefix: str | Path,
    gripper: GripperFootprint,
    pixel_size: float,
) -> list[Path]:
    """Write ``<prefix>_depth.png``, ``_gi.png``, ``_entanglement.png`` and ``_panel.png`` (all three).

    ``gripper`` and ``pixel_size`` must be those GI was evaluated with, so the plate
    outlines are the footprints it tested. Without a pose (``found=False``) the maps
    are black and the captions give the reason. Returns the paths written.
    """
    prefix = Path(path_prefix)
    prefix.parent.mkdir(parents=True, exist_ok=True)
    shape = observation.shape
    status = "" if result.found else f" - {result.reason}"
    maps = {
        "depth": (_colour(-observation.depth, shape), "depth (near = red)"),
        "gi": (_colour(result.score_map, shape), f"GI score f, {result.score:.2f}{status}"),
        "entanglement": (_colour(result.entanglement, shape), "entanglement G'"),
    }
    pictures = {name: _overlay(image, result, gripper, pixel_size, caption) for name, (image, caption) in maps.items()}
    pictures["panel"] = np.hstack(list(pictures.values()))
    paths = []
    for name, picture in pictures.items():
        path = prefix.with_name(f"{prefix.name}_{name}.png")
        if not cv2.imwrite(str(path), picture, [cv2.IMWRITE_PNG_COMPRESSION, 9]):
            raise OSError(f"could not write {path}")
        paths.append(path)
    return paths
