"""The Kinect v1 depth noise model: pure numpy functions of z-depth images.

Every image here is an (H, W) z-depth in the camera frame (OpenCV: x right, y down, z forward),
in metres, NaN where nothing was hit or nothing is measured. Pixel coordinates are (row v,
column u); disparities are in pixels. Random draws come from the ``numpy.random.Generator``
passed in, in a fixed order, so a seeded generator reproduces the same noise.

The Kinect v1 is a structured-light sensor: an IR projector and an IR camera ``b`` apart
triangulate the depth from the disparity ``d = f b / z`` of a dot pattern (``f``: focal
length in pixels). The model, applied by :func:`apply_kinect_noise` in this order:

(a) Lateral noise at depth edges. Nguyen, Izadi & Lovell, "Modeling Kinect sensor noise for
    improved 3D reconstruction and tracking" (3DIMPVT 2012) measure the position of depth
    edges to jitter by sigma_L = 0.8 px (surfaces under 60 deg). Pixels within
    ``edge_band_px`` of a discontinuity (a 4-neighbour jump larger than ``edge_jump`` in the
    true depth, or a hit next to a no-hit pixel) take the true depth of the pixel at a
    rounded Gaussian offset (sigma_L in u and v): the edge moves, no depth in between is
    invented (the Kinect's block matching assigns a pixel to one side or the other). A pixel
    where the renderer hit nothing stays invalid.
(b) Projector shadow. Surfaces the camera sees but the projector does not light return no
    depth (the band of invalid pixels beside every object in Kinect images). With the
    projector at ``+b`` along the camera's x axis a point at column ``u`` lies on projector
    column ``u - d``; in a rectified row it is shadowed when a pixel to its right maps to the
    same or a smaller projector column (a closer surface on the same projector ray).
(c) Axial noise. Gaussian with sigma_z(z) = 0.0012 + 0.0019 (z - 0.4)^2 m (Nguyen et al. 2012,
    10-60 deg incidence): 1.2 mm at 0.5 m, 1.9 mm at 1 m, 6.1 mm at 2 m, 25.8 mm at 4 m. It is
    added before the quantisation, so it acts as disparity noise sigma_d = sigma_z f b / z^2
    (0.07-0.08 px beyond 1 m, 0.2 px at 0.5 m). Nguyen et al. measured sigma_z on the sensor's
    output, quantisation included; by default the Gaussian's variance is sigma_z^2 - q^2/12 so
    that the total matches sigma_z (q the quantisation step below; Sheppard's correction,
    accurate because the Gaussian's sigma stays above 0.43 q over 0.5-4 m).
(d) Disparity quantisation. Khoshelham & Oude Elberink, "Accuracy and resolution of Kinect
    depth data for indoor mapping applications" (Sensors 12(2), 2012): b = 7.5 cm, disparity
    in 1/8 px steps, so depth comes in steps q(z) = z^2 / (8 f b): with f = 571.4 px (58.5 deg
    over 640 px) 2.9 mm at 1 m, 11.7 mm at 2 m, 46.7 mm at 4 m.
(e) Edge dropout. Pixels within ``edge_dropout_band_px`` of a discontinuity read NaN with
    probability ``edge_dropout_prob`` (0.2; an empirical value, chosen so edges look as ragged
    as the thesis reports: "edges are poor noisy", "circular edges are missed").
(f) Range. NaN outside [min_range, max_range] = [0.5, 4.0] m (Kinect v1 default mode,
    Khoshelham & Oude Elberink 2012) and wherever the renderer hit nothing.

Material effects (transparent and specular surfaces) are in :mod:`tcf_kinect.materials`; they
change the true depth this model gets (see-through) and invalidate pixels after it.
Not modelled: the incidence-angle growth of sigma_z and sigma_L beyond 60 deg, the IR/RGB
camera offset (the RGB image is registered to the depth), the 1 mm output rounding.
Cost: about 11 ms for a 640x480 frame on a 2-core CPU (``benchmarks/bench_kinect.py``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from tcf_kinect.config import KinectConfig

__all__ = [
    "add_axial_noise",
    "apply_kinect_noise",
    "apply_range",
    "axial_sigma",
    "depth_discontinuities",
    "dilate",
    "edge_dropout",
    "gaussian_sigma",
    "lateral_edge_noise",
    "projector_shadow",
    "quantisation_step",
    "quantise_depth",
]


# --- (c) axial noise and (d) quantisation ------------------------------------------------
def axial_sigma(z: np.ndarray, a: float = 0.0012, b: float = 0.0019, z0: float = 0.4) -> np.ndarray:
    """Nguyen et al.'s axial noise std sigma_z(z) = a + b (z - z0)^2 (m) at depth ``z`` (m)."""
    z = np.asarray(z)
    return a + b * (z - z0) ** 2


def quantisation_step(z: np.ndarray, focal_px: float, baseline: float, step_px: float = 0.125) -> np.ndarray:
    """Depth step (m) of a disparity step ``step_px`` at depth ``z`` (m): z^2 step / (f b), first order."""
    z = np.asarray(z)
    return z**2 * step_px / (focal_px * baseline)


def quantise_depth(z: np.ndarray, focal_px: float, baseline: float, step_px: float = 0.125) -> np.ndarray:
    """Quantise depth (m) through disparity ``d = f b / z`` (px) rounded to multiples of ``step_px``.

    NaN stays NaN; a disparity that rounds to zero (beyond ``f b / (step/2)``) becomes NaN.
    """
    z = np.asarray(z)
    fb = np.asarray(focal_px * baseline, dtype=z.dtype)
    with np.errstate(divide="ignore", invalid="ignore"):
        dq = np.rint(fb / z / step_px) * np.asarray(step_px, dtype=z.dtype)
        return np.where(dq > 0, fb / dq, np.asarray(np.nan, dtype=z.dtype))


def gaussian_sigma(
    z: np.ndarray,
    focal_px: float,
    baseline: float,
    step_px: float = 0.125,
    a: float = 0.0012,
    b: float = 0.0019,
    z0: float = 0.4,
    includes_quantisation: bool = True,
) -> np.ndarray:
    """Std (m) of the Gaussian added before quantisation at depth ``z`` (m).

    ``includes_quantisation``: sigma_z(z) is the std of the sensor's (quantised) output, so the
    Gaussian gets sqrt(sigma_z^2 - q^2 / 12), q = :func:`quantisation_step` (floored at 0).
    """
    sigma = axial_sigma(z, a, b, z0)
    if not includes_quantisation:
        return sigma
    q = quantisation_step(z, focal_px, baseline, step_px)
    return np.sqrt(np.maximum(sigma**2 - q**2 / 12.0, 0.0))


def add_axial_noise(z: np.ndarray, sigma: np.ndarray | float, rng: np.random.Generator) -> np.ndarray:
    """``z + sigma * N(0, 1)`` per pixel (m); draws one normal per pixel (NaN pixels included)."""
    z = np.asarray(z)
    # One full-frame draw: the generator advances by the same amount whatever the scene.
    noise = rng.standard_normal(z.shape, dtype=np.float32 if z.dtype == np.float32 else np.float64)
    return z + sigma * noise


# --- depth edges ----------------------------------------------------------------------
def depth_discontinuities(z: np.ndarray, jump: float = 0.02) -> np.ndarray:
    """(H, W) bool: both pixels of every 4-neighbour pair whose depths differ by more than
    ``jump`` (m), or of which exactly one is NaN (a surface's silhouette against no hit)."""
    z = np.asarray(z)
    finite = np.isfinite(z)
    mask = np.zeros(z.shape, dtype=bool)
    with np.errstate(invalid="ignore"):
        # NaN differences compare False; the finite/NaN pairs are caught by the xor.
        horiz = (np.abs(z[:, 1:] - z[:, :-1]) > jump) | (finite[:, 1:] ^ finite[:, :-1])
        vert = (np.abs(z[1:, :] - z[:-1, :]) > jump) | (finite[1:, :] ^ finite[:-1, :])
    mask[:, 1:] |= horiz
    mask[:, :-1] |= horiz
    mask[1:, :] |= vert
    mask[:-1, :] |= vert
    return mask


def dilate(mask: np.ndarray, radius: int) -> np.ndarray:
    """Binary dilation of an (H, W) bool mask by a (2r+1) x (2r+1) square (separable, r >= 0)."""
    out = np.array(mask, dtype=bool, copy=True)
    if radius <= 0:
        return out
    rows = out.copy()
    for k in range(1, radius + 1):
        rows[:, k:] |= out[:, :-k]
        rows[:, :-k] |= out[:, k:]
    out = rows.copy()
    for k in range(1, radius + 1):
        out[k:, :] |= rows[:-k, :]
        out[:-k, :] |= rows[k:, :]
    return out


def lateral_edge_noise(
    z: np.ndarray, band: np.ndarray, sigma_px: float, rng: np.random.Generator
) -> np.ndarray:
    """Jitter depth edges: each pixel of ``band`` takes the depth of the pixel at a rounded
    N(0, sigma_px^2) offset in (v, u), clipped to the image. Draws 2 normals per band pixel."""
    z = np.asarray(z)
    out = z.copy()
    h, w = z.shape
    # np.nonzero's order (row-major) from the flat indices: 4x faster on a 640x480 mask.
    v, u = np.divmod(np.flatnonzero(band), w)
    if len(v) == 0 or sigma_px <= 0:
        return out
    offsets = np.rint(rng.normal(0.0, sigma_px, size=(2, len(v)))).astype(np.intp)
    vv = np.clip(v + offsets[0], 0, h - 1)
    uu = np.clip(u + offsets[1], 0, w - 1)
    out[v, u] = z[vv, uu]
    return out


def edge_dropout(band: np.ndarray, prob: float, rng: np.random.Generator) -> np.ndarray:
    """(H, W) bool: the pixels of ``band`` that drop out, each with probability ``prob``.
    Draws one uniform per band pixel."""
    out = np.zeros(np.shape(band), dtype=bool)
    idx = np.flatnonzero(band)  # row-major, as np.nonzero
    if len(idx) == 0 or prob <= 0:
        return out
    out.reshape(-1)[idx] = rng.random(len(idx)) < prob
    return out


# --- (b) projector shadow -------------------------------------------------------------
def projector_shadow(z: np.ndarray, focal_px: float, baseline: float, side: int = 1) -> np.ndarray:
    """(H, W) bool: pixels the camera sees but the projector (``baseline`` m along the camera's
    ``side`` * x axis, rectified with the camera) does not light.

    With the projector at +x, pixel column u at disparity d = f b / z is lit by projector column
    ``u - d``; a pixel is shadowed when some pixel to its right in the same row has a projector
    column no larger than its own (that surface is closer on the same projector ray). NaN
    pixels shadow nothing.
    """
    z = np.asarray(z)
    if side < 0:
        # Mirroring the image moves the projector to +x: u' = W-1-u, u'_p = u' - d.
        return projector_shadow(z[:, ::-1], focal_px, baseline, 1)[:, ::-1]
    w = z.shape[1]
    with np.errstate(divide="ignore", invalid="ignore"):
        up = np.arange(w, dtype=z.dtype)[None, :] - (focal_px * baseline) / z
    up[~np.isfinite(up)] = np.inf
    # Suffix minimum over the columns strictly to the right of each pixel.
    suffix = np.minimum.accumulate(up[:, ::-1], axis=1)[:, ::-1]
    right_min = np.full_like(up, np.inf)
    right_min[:, :-1] = suffix[:, 1:]
    return np.isfinite(up) & (up > right_min)


# --- (f) range --------------------------------------------------------------------------
def apply_range(z: np.ndarray, min_range: float, max_range: float) -> np.ndarray:
    """A copy of ``z`` (m) with NaN outside [min_range, max_range] (m)."""
    out = np.array(z, copy=True)
    with np.errstate(invalid="ignore"):
        out[~((out >= min_range) & (out <= max_range))] = np.nan
    return out


# --- the whole model --------------------------------------------------------------------
def apply_kinect_noise(
    depth: np.ndarray, rng: np.random.Generator, cfg: KinectConfig, focal_px: float
) -> np.ndarray:
    """The measured (H, W) float32 z-depth (m, NaN invalid) for a true z-depth ``depth`` (m).

    Applies (a)-(f) of the module docstring with ``cfg``'s parameters; with ``cfg.noise``
    False only the range (f) is applied. Random draws, in order: 2 normals per edge-band pixel
    (lateral), one normal per pixel (axial), one uniform per dropout-band pixel.
    """
    z_true = np.asarray(depth, dtype=np.float32)
    if not cfg.noise:
        return apply_range(z_true, cfg.min_range, cfg.max_range)

    edges = depth_discontinuities(z_true, cfg.edge_jump)
    z = z_true
    if cfg.lateral_sigma_px > 0 and cfg.edge_band_px > 0:
        z = lateral_edge_noise(z_true, dilate(edges, cfg.edge_band_px), cfg.lateral_sigma_px, rng)
        # Where the renderer hit nothing the sensor measures nothing: silhouettes against
        # no-hit only erode (every valid pixel keeps a true surface, and its segmentation label).
        z[np.isnan(z_true)] = np.nan

    sigma = gaussian_sigma(
        z,
        focal_px,
        cfg.baseline,
        cfg.disparity_step_px,
        cfg.axial_sigma_a,
        cfg.axial_sigma_b,
        cfg.axial_sigma_z0,
        cfg.axial_sigma_includes_quantisation,
    )
    z = add_axial_noise(z, sigma, rng)
    z = quantise_depth(z, focal_px, cfg.baseline, cfg.disparity_step_px)

    invalid = edge_dropout(dilate(edges, cfg.edge_dropout_band_px), cfg.edge_dropout_prob, rng)
    if cfg.projector_shadow:
        # Geometry of the true scene: the projector lights the real surfaces, not the noisy ones.
        invalid |= projector_shadow(z_true, focal_px, cfg.baseline, cfg.projector_side)
    z[invalid] = np.nan
    return apply_range(z, cfg.min_range, cfg.max_range).astype(np.float32, copy=False)
