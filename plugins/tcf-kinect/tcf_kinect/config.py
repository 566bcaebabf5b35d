"""Configuration of the simulated Kinect (the ``sensor`` group's ``kinect`` schema).

Only OmegaConf-friendly types (so Hydra can validate ``tcf sensor.KEY=VALUE`` overrides) and
no heavy import: the registry imports this module to build the ConfigStore.

Frames and units: the mount pose is in ``world`` (the robot base frame, z up), metres; the
camera frame follows OpenCV (x right, y down, z forward); ranges are z-depths in metres,
noise parameters are metres or pixels as each comment says.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List


@dataclass
class KinectConfig:
    """The simulated Kinect v1: image, mount pose, working range and the noise model.

    The defaults reproduce the thesis set-up (Sec. 1.5: the Kinect above the table looking
    down, translation t from the robot base) and the literature's Kinect v1 noise (see
    :mod:`tcf_kinect.noise`).
    """

    name: str = "kinect"

    # Image (pixels) and field of view (degrees): 640x480 depth, 58.5 x 46.6 deg (thesis Tab. 4.2).
    width: int = 640
    height: int = 480
    fov_deg: float = 58.5  # horizontal
    fov_vertical_deg: float = 46.6

    # Mount pose in world (m). position: thesis Sec. 1.5, t = [0.9014760, -0.0594, 0.725172].
    # look_at: the centre of the clutter region (x 0.38..0.66, y -0.22..0.22 on the table top
    # z = 0), so the whole region, objects up to 0.15 m tall included, is in view (0.6-0.9 m away).
    # up: the image's up direction hint; -x puts the robot base at the image top, as the
    # thesis's rotation rpy = [0.28, 1.379, -2.921] does.
    position: List[float] = field(default_factory=lambda: [0.9014760, -0.0594, 0.725172])
    look_at: List[float] = field(default_factory=lambda: [0.52, 0.0, 0.0])
    up: List[float] = field(default_factory=lambda: [-1.0, 0.0, 0.0])

    # Working range on the z-depth (m): Kinect v1 default mode (Khoshelham & Oude Elberink 2012).
    min_range: float = 0.5
    max_range: float = 4.0
    # Renderer clip planes (m): wider than the working range so that out-of-range surfaces are
    # rendered and then invalidated (a too-close object reads NaN, it is not seen through).
    clip_near: float = 0.05
    clip_far: float = 6.0
    # Wall-clock limit (s) of one robot.render() call (any robot backend); past it the capture
    # raises tcf.errors.TimeLimitError. A guard against a hung renderer, far above the normal
    # times: PyBullet's tiny renderer 0.1 s, SAPIEN's first picture ~6 s (shader compilation).
    # A renderer stuck in native code is only reported when it returns (tcf.timeouts).
    render_timeout: float = 60.0

    # --- noise model (tcf_kinect.noise); noise=False gives the noise-free depth, range-limited ---
    noise: bool = True
    # Projector-camera baseline (m): 7.5 cm (Khoshelham & Oude Elberink 2012). The focal length
    # in pixels is the configured intrinsics' fx (571.4 px for 58.5 deg over 640 px; ~580 px in
    # the literature).
    baseline: float = 0.075
    # Disparity resolution (px): the Kinect's disparity has 1/8 px sub-pixel steps (Khoshelham &
    # Oude Elberink 2012), so the depth step is z^2 * step / (f * b): 2.9 mm at 1 m, 11.7 mm at 2 m.
    disparity_step_px: float = 0.125
    # Axial noise sigma_z(z) = a + b (z - z0)^2 (m, z in m), Nguyen, Izadi & Lovell 2012, valid
    # for surfaces at 10-60 deg to the optical axis: 1.9 mm at 1 m, 6.1 mm at 2 m.
    axial_sigma_a: float = 0.0012  # m
    axial_sigma_b: float = 0.0019  # 1/m
    axial_sigma_z0: float = 0.4  # m
    # Nguyen et al. measured sigma_z on the sensor's output, quantisation included: when True
    # the Gaussian's variance is reduced by the quantisation's step^2/12 so that the total std
    # equals sigma_z(z); when False the Gaussian alone has sigma_z(z).
    axial_sigma_includes_quantisation: bool = True
    # Lateral noise (px): sigma_L = 0.8 px for surfaces under 60 deg (Nguyen et al. 2012); applied
    # to pixels near depth discontinuities, where it moves the edge (a pixel takes the depth of
    # the neighbour at a Gaussian offset).
    lateral_sigma_px: float = 0.8
    # A depth discontinuity is a 4-neighbour jump larger than this (m) in the true depth, or a
    # hit next to a no-hit pixel. 2 cm is above the neighbour difference of any surface seen at
    # up to 80 deg incidence at 1 m (about 8 mm), below the smallest object height (3 cm).
    edge_jump: float = 0.02
    # Half-width (px) of the band around a discontinuity where the lateral noise acts: 2 px
    # reaches 2.5 sigma_L. Kinect v1 matches 9x9 windows, so edges are unreliable over a few px.
    edge_band_px: int = 2
    # Edge dropout: a pixel within edge_dropout_band_px (px) of a discontinuity reads NaN with
    # this probability. Not a literature value: chosen so edges look ragged, as the thesis sees
    # (Fig. 4.19d "edges are poor noisy", Fig. 4.21 "circular edges are missed").
    edge_dropout_prob: float = 0.2
    edge_dropout_band_px: int = 1
    # Projector shadow: surfaces the camera sees but the IR projector does not light read NaN.
    # The projector sits `baseline` along the camera's +x (projector_side = 1: image right,
    # as on the Kinect v1, which leaves shadows left of objects) or -x (projector_side = -1).
    projector_shadow: bool = True
    projector_side: int = 1

    # --- material effects (tcf_kinect.materials), from RenderedFrame.body_materials ----------
    # materials=False turns every material effect off (the output is then that of a scene whose
    # bodies are all diffuse). They act whether or not `noise` is on: they are the sensor's
    # physics, not its noise.
    materials: bool = True
    # Transparent bodies: "see_through" (the IR passes through, the Kinect measures the surface
    # behind: thesis Fig. 4.3, 4.20c-d), "invalid" (no depth) or "opaque" (no effect).
    transparent_mode: str = "see_through"
    # In see_through mode, the fraction of transparent pixels that read nothing instead (both
    # outcomes are reported by Lysenkov et al. 2012); empirical, not a measured value.
    transparent_invalid_prob: float = 0.2
    # The second render for the depth behind a transparent body puts the near clip plane this
    # far (m) behind the body's bounding box; a mesh body (no box size) uses its nearest visible
    # depth + transparent_mesh_depth (m) instead.
    transparent_clip_margin: float = 0.002
    transparent_mesh_depth: float = 0.3
    # Specular bodies lose depth where the IR camera is within specular_lobe_deg of the mirror
    # direction of the projector's ray (saturated highlight), and where the viewing ray meets
    # the surface beyond specular_max_incidence_deg (too little diffuse return; the thesis's
    # "circular edges are missed" on the metallic jar, Fig. 4.21c-d). 90 disables the latter.
    # Empirical values: no literature measures them for the Kinect v1.
    specular: bool = True
    specular_lobe_deg: float = 10.0
    specular_max_incidence_deg: float = 70.0
