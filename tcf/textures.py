"""Seeded procedural textures for the scene bodies of the robot backends (what stereo matching needs).

A simulated stereo rig (``sensor=stereo``) can only match what has texture, and a renderer's flat
body colours have none. Every robot backend that wants stereo depth therefore paints each scene
body (table, bin, objects; not the arm) with the same kind of image: the body's colour modulated
by seeded value noise (:func:`procedural_texture`). The image of a body is a pure function of the
backend-independent :class:`BodyTexture` (:func:`body_texture`), so PyBullet and SAPIEN texture a
body from the same seed with the very same image; only how each engine maps it onto the surface
(its texture coordinates) is the engine's.

Units: extents and texel edges in metres, image sides in pixels (texels), colours in [0, 1].
The noise wavelength is given in metres (``feature``) and converted to texels for the image.

Seeding: a body's noise seed is derived from a text key (:func:`texture_key`) holding the
texture seed (``robot.texture_seed``), the body's scene name, its colour, the image size, the
contrast and the feature size: never the run's seed, so the same scene looks the same in every
run, and changing one body's colour or size changes only that body's pattern.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

# How many body extents the image's width spans: the texel edge of a body is
# ``TEXTURE_SPAN * extent / size`` (m). PyBullet maps a quarter of the image's width onto each
# face of a box, so 4 keeps its texel rule; other engines choose their texture coordinates so a
# face gets the same texel edge.
TEXTURE_SPAN = 4.0


def texture_problem(contrast: float, texel: float, feature: float, max_size: int) -> str | None:
    """What is wrong with a robot backend's texture settings (texel and feature edges in m, size in px), or None."""
    if not 0.0 <= contrast <= 1.0 or texel <= 0 or feature <= 0 or max_size < 16:
        return ("need 0 <= texture_contrast <= 1, texture_texel > 0 and texture_feature > 0 (m), texture_max_size "
                f">= 16 (px), got {contrast}, {texel}, {feature}, {max_size}")
    return None


def texture_size(extent: float, texel: float, max_size: int) -> int:
    """Texture image side (px, a power of two in [16, max_size]) giving about ``texel`` (m) texels on a
    face ``extent`` (m) long. PyBullet maps a quarter of the image's width onto each face of a box."""
    want = max(TEXTURE_SPAN * float(extent) / float(texel), 16.0)
    return int(min(2 ** math.ceil(math.log2(want)), max_size))


def procedural_texture(size: int, rgb: Sequence[float], contrast: float, seed: int,
                       feature_texels: float = 3.0) -> np.ndarray:
    """(size, size, 3) uint8 RGB: the colour ``rgb`` (in [0, 1]) modulated by seeded value noise.

    n = the normalized sum of bicubically upsampled Gaussian noise at wavelengths 1, 2 and 4 times
    ``feature_texels`` texels, clipped to [-1, 1]; texel = clip(rgb * (1 + c n) + 0.25 c n, 0, 1)
    with c = ``contrast`` (dimensionless, in [0, 1]). The additive part keeps some texture on dark
    bodies; the mean colour is the body's (up to the clipping). ``seed`` (any non-negative int)
    fixes the noise: the same arguments give the same image, bit for bit."""
    import cv2

    rng = np.random.default_rng(seed)
    n = np.zeros((size, size), np.float32)
    for octave in (1.0, 2.0, 4.0):
        cell = max(feature_texels * octave, 1.0)
        k = int(math.ceil(size / cell)) + 4
        grid = rng.standard_normal((k, k)).astype(np.float32)
        up = cv2.resize(grid, (int(round(k * cell)), int(round(k * cell))), interpolation=cv2.INTER_CUBIC)
        o = int(round(cell))
        n += up[o : o + size, o : o + size]
    n /= max(float(n.std()), 1e-6) * 2.0
    n = np.clip(n, -1.0, 1.0)[..., None]
    colour = np.asarray(rgb[:3], np.float32)[None, None, :]
    tex = np.clip(colour * (1.0 + contrast * n) + 0.25 * contrast * n, 0.0, 1.0)
    return np.rint(tex * 255.0).astype(np.uint8)


def texture_key(seed: int, name: str, rgb: Sequence[float], size: int, contrast: float, feature_texels: float) -> str:
    """The text that identifies a body's texture (and names PyBullet's cached PNG): every input of
    :func:`procedural_texture` besides the derived noise seed. The trailing version tag changes
    whenever the generator does, so stale cache files are never reused."""
    return (f"{seed}|{name}|{[round(float(v), 6) for v in rgb[:3]]}|{size}|"
            f"{contrast:.6f}|{feature_texels:.4f}|v2")


def key_seed(key: str) -> int:
    """The noise seed (a 64-bit int) of a :func:`texture_key`: its SHA-1's first 8 bytes, little endian."""
    return int.from_bytes(hashlib.sha1(key.encode()).digest()[:8], "little")


@dataclass(frozen=True)
class BodyTexture:
    """Everything that fixes one body's texture image (see :func:`body_texture`).

    ``size``: image side (px); ``texel``: texel edge (m) when ``TEXTURE_SPAN * extent`` metres span
    the image; ``feature_texels``: the shortest noise wavelength (texels); ``key`` / ``seed``: the
    identity and noise seed (:func:`texture_key`, :func:`key_seed`)."""

    name: str
    rgb: tuple[float, float, float]
    contrast: float
    size: int
    texel: float
    feature_texels: float
    key: str
    seed: int

    def image(self) -> np.ndarray:
        """(size, size, 3) uint8 RGB, :func:`procedural_texture` of this body (deterministic)."""
        return procedural_texture(self.size, list(self.rgb), self.contrast, self.seed, self.feature_texels)


def body_texture(name: str, rgb: Sequence[float], extent: float, *, seed: int, contrast: float, feature: float,
                 texel: float, max_size: int) -> BodyTexture:
    """The texture of the scene body ``name`` of colour ``rgb`` (in [0, 1]; alpha ignored) whose
    largest face is ``extent`` (m) long.

    ``seed``: the texture seed (``robot.texture_seed``); ``contrast``: c of :func:`procedural_texture`;
    ``feature``: the shortest noise wavelength (m); ``texel``: the wanted texel edge (m), which sets
    the image side (:func:`texture_size`, at most ``max_size`` px). The actual texel edge is
    ``TEXTURE_SPAN * extent / size`` (coarser than ``texel`` when the size is capped), and the noise
    wavelength in texels follows from it, so the pattern has ``feature`` metres on the body either way.
    """
    size = texture_size(extent, texel, max_size)
    edge = TEXTURE_SPAN * max(float(extent), 1e-3) / size  # the texel edge this size gives on the largest face (m)
    feature_texels = float(feature) / edge
    key = texture_key(seed, name, rgb, size, contrast, feature_texels)
    colour = (float(rgb[0]), float(rgb[1]), float(rgb[2]))
    return BodyTexture(name, colour, float(contrast), size, edge, feature_texels, key, key_seed(key))
