"""tcf.textures: the seeded procedural texture generator the robot backends share."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.textures import TEXTURE_SPAN, body_texture, key_seed, procedural_texture, texture_key, texture_size

GREY = [0.5, 0.5, 0.5]
KW = dict(seed=0, contrast=0.3, feature=0.006, texel=0.002, max_size=2048)


def test_same_seed_same_image_different_seed_different_image() -> None:
    a = procedural_texture(64, GREY, 0.3, seed=7, feature_texels=3.0)
    assert a.shape == (64, 64, 3) and a.dtype == np.uint8
    assert np.array_equal(a, procedural_texture(64, GREY, 0.3, seed=7, feature_texels=3.0))
    b = procedural_texture(64, GREY, 0.3, seed=8, feature_texels=3.0)
    assert np.mean(a != b) > 0.5  # another pattern, not a few changed texels


def test_texture_keeps_the_mean_colour_and_contrast_zero_is_flat() -> None:
    rgb = [0.8, 0.3, 0.2]
    tex = procedural_texture(256, rgb, 0.3, seed=1, feature_texels=3.0).reshape(-1, 3) / 255.0
    assert np.allclose(tex.mean(0), rgb, atol=0.02)
    assert tex.std(0).min() > 0.02  # textured in every channel
    flat = procedural_texture(32, rgb, 0.0, seed=1, feature_texels=3.0)
    assert np.all(flat == np.rint(np.asarray(rgb) * 255).astype(np.uint8))


@pytest.mark.parametrize(("extent", "texel", "max_size", "size"), [
    (0.05, 0.002, 2048, 128),  # 4 * 0.05 / 0.002 = 100 -> the next power of two
    (0.064, 0.002, 2048, 128),  # exactly 128
    (0.001, 0.002, 2048, 16),  # at least 16
    (1.2, 0.002, 2048, 2048),  # 2400 -> 4096, capped
    (1.2, 0.002, 1024, 1024),
])
def test_size_rule(extent: float, texel: float, max_size: int, size: int) -> None:
    assert texture_size(extent, texel, max_size) == size


def test_body_texture_is_a_function_of_the_body_not_of_the_run() -> None:
    t = body_texture("obj0", [0.8, 0.2, 0.2, 1.0], 0.05, **KW)
    assert t.size == 128 and t.texel == pytest.approx(TEXTURE_SPAN * 0.05 / 128)
    assert t.feature_texels == pytest.approx(0.006 / t.texel)  # the noise has `feature` metres on the body
    assert t.key == texture_key(0, "obj0", [0.8, 0.2, 0.2], 128, 0.3, t.feature_texels) and t.seed == key_seed(t.key)
    assert np.array_equal(t.image(), procedural_texture(128, [0.8, 0.2, 0.2], 0.3, t.seed, t.feature_texels))
    again = body_texture("obj0", [0.8, 0.2, 0.2, 0.5], 0.05, **KW)  # alpha is not part of the image
    assert again == t and np.array_equal(again.image(), t.image())
    for other in (body_texture("obj1", [0.8, 0.2, 0.2], 0.05, **KW),  # name, colour, texture seed: new pattern
                  body_texture("obj0", [0.8, 0.2, 0.3], 0.05, **KW),
                  body_texture("obj0", [0.8, 0.2, 0.2], 0.05, **{**KW, "seed": 1})):
        assert other.seed != t.seed
