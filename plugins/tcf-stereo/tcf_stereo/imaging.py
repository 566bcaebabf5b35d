"""Image formation on top of the renderer: specular highlights, exposure, saturation, sensor noise.

The renderer (PyBullet's TinyRenderer) shades diffusely and knows nothing about shiny
materials; the thesis's stereo rig failed on a metallic jar because "that reflection causes some
pixel to be saturated, and it obstacles the matching algorithm" (Sec. 4.2.3). To reproduce that
failure the camera model adds a Phong highlight to the pixels of ``specular`` bodies:

    I = clip(gain * I_rendered + 255 * s * max(0, r . v)^n + noise, 0, 255)

with ``r`` the mirror direction of the light about the surface normal, ``v`` the direction
towards the camera, ``s`` = ``specular_strength``, ``n`` = ``shininess``. The normal is computed
from the rendered z-depth (the cross product of the back-projected points' image gradients), the
light is a point light in ``world``. Since ``v`` differs between the two cameras, the highlight
sits on different surface points in the two views: a view-dependent, saturated patch, the
matcher's worst case. Noise is Gaussian read noise in DN (0..255 scale), added before the
8-bit clip and rounding, so saturated pixels read exactly 255 as on a real sensor.

Frames and units: depth images are z-depths (m) in the rendering camera's OpenCV frame; the
light position is in ``world`` (m); images are (H, W, 3) RGB.
"""

from __future__ import annotations

import numpy as np

from tcf.camera import CameraSpec, RenderedFrame, depth_to_points


def depth_normals(depth: np.ndarray, camera: CameraSpec) -> tuple[np.ndarray, np.ndarray]:
    """Camera-frame points (H, W, 3) (m) and unit normals (H, W, 3) facing the camera from a z-depth
    image (m, NaN where nothing was hit); NaN where the depth or a neighbour is NaN."""
    h, w = depth.shape
    pts = depth_to_points(depth, camera.intrinsics).reshape(h, w, 3)
    du = np.gradient(pts, axis=1)
    dv = np.gradient(pts, axis=0)
    n = np.cross(du, dv)
    with np.errstate(invalid="ignore", divide="ignore"):
        n /= np.linalg.norm(n, axis=2, keepdims=True)
        flip = np.sum(n * pts, axis=2) > 0  # the normal must face the camera (at the origin)
    n[flip] *= -1.0
    return pts, n


def specular_highlight(
    frame: RenderedFrame,
    light_position_world: np.ndarray,
    shininess: float,
    materials: tuple[str, ...] = ("specular",),
) -> np.ndarray:
    """(H, W) float in [0, 1]: the Phong term max(0, r . v)^shininess on the pixels of bodies whose
    material is in ``materials`` (0 elsewhere), for the camera that rendered ``frame``."""
    seg = frame.segmentation
    shiny = [b for b, m in frame.body_materials.items() if m in materials]
    out = np.zeros(seg.shape, dtype=np.float64)
    if not shiny:
        return out
    mask = np.isin(seg, shiny) & np.isfinite(frame.depth)
    if not mask.any():
        return out
    pts, normals = depth_normals(frame.depth, frame.camera)
    p, n = pts[mask], normals[mask]
    light = frame.camera.pose.inverse().apply(np.asarray(light_position_world, float))
    with np.errstate(invalid="ignore", divide="ignore"):
        l = light - p
        l /= np.linalg.norm(l, axis=1, keepdims=True)
        v = -p / np.linalg.norm(p, axis=1, keepdims=True)
        nl = np.sum(n * l, axis=1)
        r = 2.0 * nl[:, None] * n - l
        rv = np.clip(np.sum(r * v, axis=1), 0.0, 1.0)
        term = np.where(nl > 0, rv**shininess, 0.0)
    out[mask] = np.nan_to_num(term, nan=0.0)
    return out


def expose(
    rgb: np.ndarray,
    highlight: np.ndarray | None,
    gain: float,
    specular_strength: float,
    noise_sigma: float,
    rng: np.random.Generator | None,
) -> np.ndarray:
    """The 8-bit image a camera reads: ``gain * rgb + 255 * strength * highlight`` plus Gaussian read
    noise of ``noise_sigma`` DN (one full-frame draw from ``rng``; none when ``rng`` is None),
    clipped to 0..255 (saturation) and rounded. ``rgb``: (H, W, 3) uint8; ``highlight``: (H, W)."""
    signal = rgb.astype(np.float32) * np.float32(gain)
    if highlight is not None and specular_strength > 0:
        signal += (np.float32(255.0 * specular_strength) * highlight.astype(np.float32))[..., None]
    if rng is not None and noise_sigma > 0:
        signal += np.float32(noise_sigma) * rng.standard_normal(signal.shape, dtype=np.float32)
    return np.clip(np.rint(signal), 0, 255).astype(np.uint8)
