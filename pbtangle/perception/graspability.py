"""Graspability Index (SPEC 4.3, after Domae et al., ICRA 2014) and the
entanglement map of Spread-and-Pick (SPEC 4.4), on one top-down depth image.

numpy + OpenCV only, so that GI — computed before every pick — stays cheap.

Image-frame conventions: pixels are (col, row); an angle runs from +col towards
+row (clockwise on screen). ``yaw`` is the angle of the gripper's opening
direction (the line through both plates); the plates run perpendicular to it.
Turn image angles into world yaws with ``Observation.image_angle_to_world_yaw``
(for ``OverheadCamera`` that is simply world yaw = −image angle).

Convolutions count overlapping pixels. They run through the DFT, which leaves
float32 rounding noise, so counts are compared with 0.5 rather than 0.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class GripperFootprint:
    """Parallel-gripper plates seen from above, metres.

    ``aperture`` is w, the gap between the plates' inner faces; ``plate_width``
    runs along each plate (across the opening direction); ``plate_thickness``
    runs along the opening direction.
    """

    aperture: float
    plate_width: float
    plate_thickness: float

    def __post_init__(self) -> None:
        if min(self.aperture, self.plate_width, self.plate_thickness) <= 0.0:
            raise ValueError("gripper dimensions must be positive")


@dataclass(frozen=True)
class GraspabilityParams:
    """Tunables of the sweep.

    ``n_yaws`` yaws are spread evenly over [0, π) (the gripper is symmetric);
    ``sigma`` is the standard deviation of the Gaussian X in metres, which makes
    the score prefer poses that stay graspable under a few millimetres of
    camera-to-robot error.
    """

    n_yaws: int = 18
    sigma: float = 0.004

    def __post_init__(self) -> None:
        if self.n_yaws < 1 or self.sigma <= 0.0:
            raise ValueError("need n_yaws >= 1 and sigma > 0")

    @property
    def yaws(self) -> np.ndarray:
        """The swept yaws, radians."""
        return np.arange(self.n_yaws) * (math.pi / self.n_yaws)


@dataclass(frozen=True, eq=False)
class GraspResult:
    """Outcome of one GI evaluation; maps are H×W and belong to the chosen yaw.

    ``pixel`` is u = (col, row) and ``yaw`` its opening direction; ``score`` is
    f(u); ``entanglement_pixel`` is v and ``line_angle`` the direction from u to v
    (in (−π, π]), along which SnP opens the plates. ``yaw_scores`` holds the best
    score per yaw of ``yaws`` (0 for discarded yaws). When nothing is found the
    per-yaw maps and pose fields are None and ``reason`` says why.
    """

    found: bool
    reason: str
    yaws: np.ndarray
    yaw_scores: np.ndarray
    contact_region: np.ndarray  # O_c: depth ≤ contact_depth
    collision_region: np.ndarray  # O_c': depth ≤ insertion_depth
    pixel: tuple[int, int] | None = None
    yaw: float | None = None
    score: float = 0.0
    entanglement_pixel: tuple[int, int] | None = None
    line_angle: float | None = None
    contact_counts: np.ndarray | None = None  # W_c = O_c ⊛ G_c
    collision_counts: np.ndarray | None = None  # W_c' = O_c' ⊛ G_c'
    graspability: np.ndarray | None = None  # G = (W_c ∧ ¬W_c') ⊛ X
    score_map: np.ndarray | None = None  # f = G where the pose is collision-free
    entanglement: np.ndarray | None = None  # G' = W_c' ⊛ X


def _kernel_half_size(gripper: GripperFootprint, pixel_size: float) -> int:
    reach = math.hypot(0.5 * gripper.aperture + gripper.plate_thickness, 0.5 * gripper.plate_width)
    return math.ceil(reach / pixel_size)


@functools.lru_cache(maxsize=128)
def gripper_masks(
    gripper: GripperFootprint, yaw: float, pixel_size: float
) -> tuple[np.ndarray, np.ndarray]:
    """(G_c, G_c'): the region between the plates and the two plate footprints.

    Square float32 kernels of odd size, centred on the gripper axis and rotated
    by ``yaw``; a pixel belongs to a mask when its centre lies inside. Both are
    point-symmetric about the centre, so convolving with them equals correlating
    (what cv2.filter2D does). Cached read-only: every pick reuses the same sweep.
    """
    if min(gripper.aperture, gripper.plate_width, gripper.plate_thickness) < pixel_size:
        raise ValueError(f"gripper features below one pixel ({pixel_size * 1e3:.2f} mm)")
    half = _kernel_half_size(gripper, pixel_size)
    offsets = np.arange(-half, half + 1) * pixel_size
    dx, dy = offsets[np.newaxis, :], offsets[:, np.newaxis]  # along +col, +row
    across = np.abs(dx * math.cos(yaw) + dy * math.sin(yaw))  # along the opening
    along = np.abs(dy * math.cos(yaw) - dx * math.sin(yaw))  # along the plates
    on_plate_line = along < 0.5 * gripper.plate_width
    inner = 0.5 * gripper.aperture
    contact = on_plate_line & (across < inner)
    plates = on_plate_line & (across >= inner) & (across < inner + gripper.plate_thickness)
    masks = contact.astype(np.float32), plates.astype(np.float32)
    for mask in masks:
        mask.setflags(write=False)
    return masks


class _Convolver:
    """One binary image convolved with many same-size kernels (zero outside the image).

    Equivalent to cv2.filter2D with BORDER_CONSTANT, but the image's spectrum is
    computed once per sweep instead of once per yaw: about twice as fast.
    """

    def __init__(self, image: np.ndarray, half: int) -> None:
        self.shape, self.half = image.shape, half
        # Padding by one kernel half-size keeps the circular convolution linear;
        # the buffer must also hold the whole kernel.
        size = tuple(cv2.getOptimalDFTSize(max(n + half, 2 * half + 1)) for n in image.shape)
        padded = np.zeros(size, dtype=np.float32)
        padded[: image.shape[0], : image.shape[1]] = image
        self.spectrum = cv2.dft(padded)
        self.buffer = np.zeros(size, dtype=np.float32)

    def __call__(self, kernel: np.ndarray) -> np.ndarray:
        side = kernel.shape[0]
        self.buffer[:side, :side] = kernel
        product = cv2.mulSpectrums(self.spectrum, cv2.dft(self.buffer, nonzeroRows=side), 0)
        full = cv2.idft(product, flags=cv2.DFT_SCALE | cv2.DFT_REAL_OUTPUT)
        h = self.half
        return full[h : h + self.shape[0], h : h + self.shape[1]]


def _blur(image: np.ndarray, sigma_px: float, radius: int) -> np.ndarray:
    side = 2 * radius + 1
    return cv2.GaussianBlur(image, (side, side), sigma_px, borderType=cv2.BORDER_CONSTANT)


def _inside(kernel: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Pixels where the whole kernel lies inside the image.

    Off-image counts as occupied, so a plate may not hang off the image.
    """
    rows, cols = np.nonzero(kernel)
    centre = kernel.shape[0] // 2
    inside = np.zeros(shape, dtype=bool)
    inside[centre - rows.min() : shape[0] - (rows.max() - centre),
           centre - cols.min() : shape[1] - (cols.max() - centre)] = True
    return inside


def _grow(box: tuple[int, int, int, int], margin: int, shape: tuple[int, int]):
    """Box (row0, row1, col0, col1), half-open, grown by ``margin`` and clipped."""
    r0, r1, c0, c1 = box
    return (max(r0 - margin, 0), min(r1 + margin, shape[0]),
            max(c0 - margin, 0), min(c1 + margin, shape[1]))


def _bounding_box(mask: np.ndarray) -> tuple[int, int, int, int]:
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    return int(rows[0]), int(rows[-1]) + 1, int(cols[0]), int(cols[-1]) + 1


def evaluate_graspability(
    depth: np.ndarray,
    pixel_size: float,
    gripper: GripperFootprint,
    contact_depth: float,
    insertion_depth: float,
    params: GraspabilityParams = GraspabilityParams(),
) -> GraspResult:
    """Best top-down pick u = argmax f(x, y, θ) and the SnP line of entanglement.

    ``depth`` is H×W metres from a camera looking straight down; ``pixel_size``
    the metres per pixel at the working depth (``Observation.pixel_size_at``).
    ``contact_depth`` is the depth of the target's top; ``insertion_depth`` that
    of the plate tips at r_z. Tips that "just touch" the floor need an insertion
    depth a little short of the floor's depth (by the depth noise), or the floor
    itself counts as collision. Degenerate scenes give ``found=False``.
    """
    depth = np.asarray(depth, dtype=np.float32)
    pixel_size = float(pixel_size)  # a hashable key for the mask cache
    if depth.ndim != 2 or pixel_size <= 0.0:
        raise ValueError("need an H×W depth image and a positive pixel size")
    shape = depth.shape
    contact_region = depth <= contact_depth
    collision_region = depth <= insertion_depth
    yaws = params.yaws
    yaw_scores = np.zeros(len(yaws))
    not_found = functools.partial(
        GraspResult, False, yaws=yaws, yaw_scores=yaw_scores,
        contact_region=contact_region, collision_region=collision_region,
    )
    if contact_depth > insertion_depth:
        return not_found(
            f"nothing to grasp: the target top ({contact_depth:.4f} m deep) lies below "
            f"the insertion depth ({insertion_depth:.4f} m), out of the plates' reach"
        )
    if not contact_region.any():
        return not_found(
            "nothing to grasp: no surface at or above the contact depth (the scene is flat)"
        )

    sigma_px = params.sigma / pixel_size
    blur_radius = math.ceil(3.0 * sigma_px)  # OpenCV's own truncation for 8-bit images
    half = _kernel_half_size(gripper, pixel_size)
    collision = collision_region.astype(np.float32)
    # f vanishes farther than half + blur_radius from O_c, so the sweep runs on that
    # window only; W_c' there needs O_c' one kernel half-size further out.
    r0, r1, c0, c1 = window = _grow(_bounding_box(contact_region), half + blur_radius, shape)
    o0, o1, q0, q1 = _grow(window, half, shape)
    in_window = np.s_[r0:r1, c0:c1]
    count_contact = _Convolver(contact_region[in_window].astype(np.float32), half)
    count_collision = _Convolver(collision[o0:o1, q0:q1], half)
    best, any_free = None, False
    for k, yaw in enumerate(yaws):
        contact_mask, plate_mask = gripper_masks(gripper, float(yaw), pixel_size)
        contact_counts = count_contact(contact_mask)
        collision_counts = count_collision(plate_mask)[r0 - o0 : r1 - o0, c0 - q0 : c1 - q0]
        free = (collision_counts < 0.5) & _inside(plate_mask, shape)[in_window]
        graspable = free & (contact_counts >= 0.5)
        any_free = any_free or bool(free.any())
        if not graspable.any():
            continue
        graspability = _blur(graspable.astype(np.float32), sigma_px, blur_radius)
        score_map = graspability * free
        index = int(np.argmax(score_map))
        yaw_scores[k] = score_map.flat[index]
        if best is None or yaw_scores[k] > yaw_scores[best[0]]:
            best = k, index, contact_counts, graspability, score_map
    if best is None:
        if any_free:
            return not_found(
                "no graspable pose: no collision-free pose has the target between the plates"
            )
        return not_found("no graspable pose: every pose collides")

    def whole_image(window_map: np.ndarray) -> np.ndarray:
        full = np.zeros(shape, dtype=np.float32)
        full[in_window] = window_map
        return full

    k, index, contact_counts, graspability, score_map = best
    row, col = np.unravel_index(index, (r1 - r0, c1 - c0))
    row, col = int(row) + r0, int(col) + c0
    # The entanglement map spans the whole image: v may lie outside the window.
    _, plate_mask = gripper_masks(gripper, float(yaws[k]), pixel_size)
    collision_counts = np.rint(_Convolver(collision, half)(plate_mask))
    entanglement = _blur(collision_counts, sigma_px, blur_radius)
    e_row, e_col = np.unravel_index(
        int(np.argmax(np.where(collision_counts > 0, entanglement, -np.inf))), shape
    )
    return GraspResult(
        True,
        "ok",
        yaws=yaws,
        yaw_scores=yaw_scores,
        contact_region=contact_region,
        collision_region=collision_region,
        pixel=(col, row),
        yaw=float(yaws[k]),
        score=float(yaw_scores[k]),
        entanglement_pixel=(int(e_col), int(e_row)),
        line_angle=math.atan2(e_row - row, e_col - col),
        contact_counts=whole_image(np.rint(contact_counts)),
        collision_counts=collision_counts,
        graspability=whole_image(graspability),
        score_map=whole_image(score_map),
        entanglement=entanglement,
    )
