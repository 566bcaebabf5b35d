"""Unit tests of the Kinect noise model (tcf_kinect.noise) on synthetic z-depth images (m)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tcf.camera import Intrinsics
from tcf_kinect.config import KinectConfig
from tcf_kinect.noise import (
    add_axial_noise,
    apply_kinect_noise,
    apply_range,
    axial_sigma,
    depth_discontinuities,
    dilate,
    edge_dropout,
    gaussian_sigma,
    lateral_edge_noise,
    projector_shadow,
    quantisation_step,
    quantise_depth,
)

pytestmark = pytest.mark.kinect

CFG = KinectConfig()
FX = Intrinsics.from_fov(CFG.width, CFG.height, CFG.fov_deg, CFG.fov_vertical_deg).fx  # 571.4 px
FB = FX * CFG.baseline  # focal length x baseline (px m)


def wall(z: float, shape: tuple[int, int] = (480, 640)) -> np.ndarray:
    """A fronto-parallel wall at z-depth ``z`` (m) filling the image."""
    return np.full(shape, z, dtype=np.float32)


def step_scene(z_back: float = 0.85, z_front: float = 0.77) -> np.ndarray:
    """A wall with a raised rectangle (rows 200-279, columns 300-399) nearer the camera."""
    z = wall(z_back)
    z[200:280, 300:400] = z_front
    return z


def noise_only(**changes: object) -> KinectConfig:
    """The default config with some noise stages switched off or changed."""
    return dataclasses.replace(CFG, **changes)


# --- (d) quantisation ------------------------------------------------------------------
@pytest.mark.parametrize("z0", [1.0, 2.0])
def test_quantisation_step_matches_disparity_theory(z0: float) -> None:
    z = np.linspace(z0 - 0.05, z0 + 0.05, 200_001)
    levels = np.unique(quantise_depth(z, FX, CFG.baseline, CFG.disparity_step_px))
    # Every level is f b / (k / 8) for an integer k: depth is quantised through disparity.
    k = FB / levels / CFG.disparity_step_px
    np.testing.assert_allclose(k, np.rint(k), atol=1e-6)
    # The gap between the two levels around z0 (first-order theory holds at its middle).
    gaps, mids = np.diff(levels), (levels[1:] + levels[:-1]) / 2
    step = gaps[np.argmin(np.abs(mids - z0))]
    theory = z0**2 * CFG.disparity_step_px / FB  # 2.92 mm at 1 m, 11.67 mm at 2 m
    assert step == pytest.approx(theory, rel=0.005)
    assert float(quantisation_step(z0, FX, CFG.baseline)) == pytest.approx(theory)
    # Rounding to the nearest level: the error never exceeds half the local step.
    err = quantise_depth(z, FX, CFG.baseline) - z
    assert (np.abs(err) <= 0.5 * quantisation_step(z, FX, CFG.baseline) * 1.01).all()


def test_quantisation_keeps_nan() -> None:
    z = np.array([np.nan, 1.0, np.inf], dtype=np.float32)
    out = quantise_depth(z, FX, CFG.baseline)
    assert np.isnan(out[0]) and np.isfinite(out[1]) and np.isnan(out[2])
    assert out.dtype == np.float32


# --- (c) axial noise -------------------------------------------------------------------
def test_axial_sigma_literature_values() -> None:
    # Nguyen et al. 2012: 0.0012 + 0.0019 (z - 0.4)^2.
    assert float(axial_sigma(1.0)) == pytest.approx(0.001884)
    assert float(axial_sigma(2.0)) == pytest.approx(0.006064)


def test_gaussian_alone_has_sigma_z() -> None:
    rng = np.random.default_rng(0)
    z = wall(1.0)
    noisy = add_axial_noise(z, axial_sigma(z), rng)
    assert np.std(noisy) == pytest.approx(float(axial_sigma(1.0)), rel=0.02)
    assert abs(np.mean(noisy) - 1.0) < 1e-4


@pytest.mark.parametrize("z0", [1.0, 2.0])
def test_measured_axial_std_on_a_flat_wall_matches_sigma_z(z0: float) -> None:
    # The whole model on a wall (no edges): its std is Nguyen et al.'s sigma_z, which they
    # measured on the sensor's quantised output.
    measured = apply_kinect_noise(wall(z0), np.random.default_rng(1), CFG, FX)
    assert np.isfinite(measured).all()
    assert np.std(measured) == pytest.approx(float(axial_sigma(z0)), rel=0.15)
    assert abs(np.mean(measured) - z0) < 0.1 * float(axial_sigma(z0))


def test_gaussian_before_quantisation_adds_step_variance_when_not_compensated() -> None:
    cfg = noise_only(axial_sigma_includes_quantisation=False)
    measured = apply_kinect_noise(wall(1.0), np.random.default_rng(2), cfg, FX)
    sigma, q = float(axial_sigma(1.0)), float(quantisation_step(1.0, FX, CFG.baseline))
    assert np.std(measured) == pytest.approx(np.hypot(sigma, q / np.sqrt(12.0)), rel=0.05)
    compensated = gaussian_sigma(np.float64(1.0), FX, CFG.baseline)
    assert float(compensated) == pytest.approx(np.sqrt(sigma**2 - q**2 / 12.0))


# --- (f) range ---------------------------------------------------------------------------
@pytest.mark.parametrize("z0", [0.3, 0.45, 4.3, 5.0])
def test_out_of_range_is_invalid(z0: float) -> None:
    measured = apply_kinect_noise(wall(z0), np.random.default_rng(3), CFG, FX)
    assert np.isnan(measured).all()


def test_in_range_values_stay_in_range() -> None:
    # Walls at the range limits: noise pushes about half the pixels out, and those read NaN.
    for z0 in (0.5, 4.0):
        measured = apply_kinect_noise(wall(z0), np.random.default_rng(4), CFG, FX)
        finite = measured[np.isfinite(measured)]
        assert 0.2 < finite.size / measured.size < 0.8
        assert finite.min() >= CFG.min_range and finite.max() <= CFG.max_range
    out = apply_range(np.array([0.49, 0.5, 2.0, 4.0, 4.01, np.nan]), 0.5, 4.0)
    np.testing.assert_array_equal(np.isnan(out), [True, False, False, False, True, True])


def test_no_hit_stays_invalid_and_noise_off_is_exact() -> None:
    z = step_scene()
    z[:40] = np.nan
    measured = apply_kinect_noise(z, np.random.default_rng(5), CFG, FX)
    assert np.isnan(measured[:40]).all()
    exact = apply_kinect_noise(z, np.random.default_rng(5), noise_only(noise=False), FX)
    np.testing.assert_array_equal(exact, z)


# --- (a) lateral noise, (e) edge dropout ---------------------------------------------------
def test_discontinuities_and_dilation() -> None:
    z = step_scene()
    edges = depth_discontinuities(z, CFG.edge_jump)
    # The rectangle's outline: one pixel on each side of its border.
    assert edges[199, 350] and edges[200, 350] and not edges[201, 350] and not edges[198, 350]
    assert edges[250, 299] and edges[250, 300] and not edges[250, 301]
    # A slanted plane (1 mm per pixel) has no discontinuity.
    slope = 0.8 + 0.001 * np.arange(640, dtype=np.float32)[None, :].repeat(480, 0)
    assert not depth_discontinuities(slope, CFG.edge_jump).any()
    # A no-hit region's border is a discontinuity.
    z[:10] = np.nan
    assert depth_discontinuities(z, CFG.edge_jump)[9:11, 0].all()
    band = dilate(edges, 2)
    assert band[197, 350] and not band[196, 350] and band[250, 302] and not band[250, 303]


def test_edge_dropout_only_near_discontinuities() -> None:
    z = step_scene()
    cfg = noise_only(projector_shadow=False, lateral_sigma_px=0.0)
    measured = apply_kinect_noise(z, np.random.default_rng(6), cfg, FX)
    near = dilate(depth_discontinuities(z, cfg.edge_jump), cfg.edge_dropout_band_px)
    dropped = np.isnan(measured)
    assert dropped.any()
    assert not (dropped & ~near).any(), "a pixel away from every depth edge dropped out"
    # The dropout probability holds in the band (about 1400 band pixels: 3 sigma is 0.03).
    assert dropped[near].mean() == pytest.approx(cfg.edge_dropout_prob, abs=0.035)
    assert not edge_dropout(np.zeros((4, 4), bool), 1.0, np.random.default_rng(0)).any()


def test_lateral_noise_moves_edges_without_inventing_depths() -> None:
    z = step_scene()
    band = dilate(depth_discontinuities(z, CFG.edge_jump), CFG.edge_band_px)
    out = lateral_edge_noise(z, band, CFG.lateral_sigma_px, np.random.default_rng(7))
    changed = out != z
    assert changed.any() and not (changed & ~band).any()
    assert set(np.unique(out)) <= set(np.unique(z))
    # Edge position jitter: along rows crossing the left edge (column 300), the first
    # foreground column per row. sigma_L = 0.8 px, rounded: about 0.85 px.
    rows = out[205:275, 290:310] < 0.8
    first = np.argmax(rows, axis=1) + 290
    assert np.std(first - 300) == pytest.approx(np.hypot(CFG.lateral_sigma_px, np.sqrt(1 / 12)), rel=0.35)


# --- (b) projector shadow ----------------------------------------------------------------
def test_projector_shadow_left_of_nearer_surfaces() -> None:
    z_back, z_front = 0.85, 0.77
    z = step_scene(z_back, z_front)
    shadow = projector_shadow(z, FX, CFG.baseline, side=1)
    width = FB / z_front - FB / z_back  # disparity jump: 5.2 px
    cols = np.nonzero(shadow[240])[0]
    # Background columns just left of the rectangle, as wide as the disparity jump.
    assert cols.max() == 299 and len(cols) in (int(np.floor(width)), int(np.ceil(width)))
    assert not shadow[:200].any() and not shadow[280:].any() and not shadow[:, 300:].any()
    # Projector on the other side: the shadow moves to the right of the rectangle.
    mirrored = projector_shadow(z, FX, CFG.baseline, side=-1)
    cols = np.nonzero(mirrored[240])[0]
    assert cols.min() == 400 and len(cols) in (int(np.floor(width)), int(np.ceil(width)))
    # A plane lit from the side casts no shadow on itself.
    slope = 0.8 + 0.001 * np.arange(640, dtype=np.float32)[None, :].repeat(8, 0)
    assert not projector_shadow(slope, FX, CFG.baseline).any()


def test_full_model_invalid_pixels_are_near_edges() -> None:
    z = step_scene()
    measured = apply_kinect_noise(z, np.random.default_rng(8), CFG, FX)
    reach = int(np.ceil(FB / 0.77 - FB / 0.85)) + CFG.edge_band_px  # shadow width + lateral band
    near = dilate(depth_discontinuities(z, CFG.edge_jump), reach)
    assert not (np.isnan(measured) & ~near).any()


# --- seeded determinism -----------------------------------------------------------------
def test_same_seed_same_noise_different_seed_different() -> None:
    z = step_scene()
    z[:20] = np.nan

    def run(seed: int) -> list[np.ndarray]:
        rng = np.random.default_rng(np.random.SeedSequence([seed, 99]))
        return [apply_kinect_noise(z, rng, CFG, FX) for _ in range(2)]

    a, b, c = run(1), run(1), run(2)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[0], a[1], equal_nan=True)
    assert not np.array_equal(a[0], c[0], equal_nan=True)
