"""Material effects of the Kinect v1: transparent and specular surfaces (pure numpy functions).

Every image here is an (H, W) array over the depth camera's pixels; depths are z-depths in
the camera frame (OpenCV: x right, y down, z forward) in metres, NaN where nothing was hit;
points and normals are (H, W, 3) in the camera frame (m, unit vectors). The material of a
pixel is the scene's tag of the body the renderer saw there (``RenderedFrame.body_materials``).

Structured light needs the projector's IR dots to come back diffusely into the IR camera
(thesis Sec. 4.2: "infra-red light suffers of reflection problem on transparent, shiny, or
very matte and absorbing surfaces"). The model acts on the *true* depth: a see-through body
changes the geometry the noise model of :mod:`tcf_kinect.noise` then gets (its shadows and
edges follow it); the pixels that read nothing are invalidated after the noise model:

(t) Transparent surfaces. IR passes through clear plastic or glass: the Kinect measures the
    surface behind it ("the transparent surface of the bottle is not seen by the Kinect's IR
    camera but it sees directly the table below", Sec. 4.2.3, Fig. 4.3 and 4.20c-d), or
    nothing where the refracted and reflected dots do not decode. Lysenkov, Eruhimov & Bradski,
    "Recognition and pose estimation of rigid transparent objects with a Kinect sensor" (RSS
    2012) report both outcomes on transparent objects: missing depth, or the background's depth.
    ``see_through`` mode gives each transparent pixel the depth behind it (see
    :func:`depth_behind`), except a random fraction ``transparent_invalid_prob`` that reads
    nothing; ``invalid`` mode gives every transparent pixel no depth; ``opaque`` keeps the
    renderer's depth (no effect).
(s) Specular surfaces. A shiny (metal) surface reflects the projector's light mostly into the
    mirror direction. Where the IR camera lies within ``specular_lobe_deg`` of the mirror
    direction of the projector (``baseline`` beside the camera along x), the reflected laser
    saturates the IR image and the dot pattern cannot be decoded: no depth (holes on
    highlights, Mallick, Das & Majumdar, "Characterizations of noise in Kinect depth images: a
    review", IEEE Sensors J. 14(6), 2014). Away from the mirror direction a polished surface
    returns little diffuse light, the less the more grazing the view: beyond an incidence of
    ``specular_max_incidence_deg`` (between the viewing ray and the normal) a specular surface
    returns no depth, which is why the thesis's Kinect "sees nicely" the metallic jar "but the
    circular edges are missed" (Sec. 4.2.3, Fig. 4.21c-d). Normals come from the true depth
    (:func:`surface_normals`). The lobe and the incidence limit are empirical values (no
    literature measures them for the Kinect); see the plugin README.

The depth behind a transparent body is the nearer of (1) a second render through the robot
backend with the near clip plane just behind the body's far side (PyBullet's TinyRenderer
clips per pixel, so the first surface beyond the plane is returned; a renderer that returns
nothing beyond the plane leaves only (2)) and (2) the table's
top plane intersected with the pixel's ray, which recovers the table where the clip plane
also removed it (just behind the foot of a standing bottle). A surface between the body's
back face and the clip plane that is not the table is missed (read as what lies beyond).
"""

from __future__ import annotations

import numpy as np

from tcf.camera import CameraSpec, Intrinsics, depth_to_points
from tcf.scenes.spec import ObjectSpec, TableSpec

__all__ = [
    "MATERIAL_MODES",
    "apply_transparency",
    "body_far_depth",
    "depth_behind",
    "material_mask",
    "mirror_angle",
    "specular_dropout",
    "surface_normals",
    "table_plane_depth",
]

#: The values of ``KinectConfig.transparent_mode``.
MATERIAL_MODES = ("see_through", "invalid", "opaque")


def material_mask(segmentation: np.ndarray, body_materials: dict[int, str], material: str) -> np.ndarray:
    """(H, W) bool: the pixels whose body carries the tag ``material``."""
    ids = [b for b, m in body_materials.items() if m == material]
    if not ids:
        return np.zeros(np.shape(segmentation), dtype=bool)
    return np.isin(segmentation, np.asarray(ids, dtype=np.int64))


# --- normals and the mirror direction -----------------------------------------------
def surface_normals(depth: np.ndarray, intrinsics: Intrinsics) -> np.ndarray:
    """(H, W, 3) unit normals in the camera frame of the surface a z-depth image (m) shows.

    The tangents are one-sided differences of the back-projected points towards the neighbour
    whose depth is closer to the pixel's own (so a pixel at a silhouette takes its tangent on
    its own surface); the normal is their cross product, turned to face the camera. NaN where
    the pixel or both neighbours along an axis are invalid.
    """
    h, w = depth.shape
    pts = depth_to_points(depth, intrinsics).reshape(h, w, 3)

    def tangent(axis: int) -> np.ndarray:
        nan = np.full_like(pts, np.nan)
        fwd, bwd = nan.copy(), nan.copy()
        if axis == 1:
            fwd[:, :-1] = pts[:, 1:] - pts[:, :-1]
            bwd[:, 1:] = pts[:, 1:] - pts[:, :-1]
        else:
            fwd[:-1] = pts[1:] - pts[:-1]
            bwd[1:] = pts[1:] - pts[:-1]
        jf = np.abs(fwd[..., 2])
        jb = np.abs(bwd[..., 2])
        use_fwd = np.isfinite(jf) & (~np.isfinite(jb) | (jf <= jb))
        return np.where(use_fwd[..., None], fwd, bwd)

    n = np.cross(tangent(1), tangent(0))
    with np.errstate(invalid="ignore", divide="ignore"):
        n = n / np.linalg.norm(n, axis=-1, keepdims=True)
        flip = np.sum(n * pts, axis=-1) > 0  # facing away from the camera (at the origin)
    n[flip] *= -1.0
    return n


def mirror_angle(depth: np.ndarray, normals: np.ndarray, intrinsics: Intrinsics, projector: np.ndarray) -> np.ndarray:
    """(H, W) angle (rad) between the mirror direction of the projector's ray at each surface
    point and the direction from that point to the camera (the camera-frame origin).

    ``projector`` is the projector's position in the camera frame (m), e.g. ``[0.075, 0, 0]``.
    0 means the camera sees the projector's specular reflection (a highlight). NaN where the
    depth or the normal is invalid.
    """
    h, w = depth.shape
    x = depth_to_points(depth, intrinsics).reshape(h, w, 3)
    with np.errstate(invalid="ignore", divide="ignore"):
        incident = x - np.asarray(projector, dtype=float)
        incident /= np.linalg.norm(incident, axis=-1, keepdims=True)
        reflected = incident - 2.0 * np.sum(incident * normals, axis=-1, keepdims=True) * normals
        view = -x / np.linalg.norm(x, axis=-1, keepdims=True)
        cos = np.clip(np.sum(reflected * view, axis=-1), -1.0, 1.0)
    return np.arccos(cos)


def specular_dropout(
    depth: np.ndarray,
    specular: np.ndarray,
    intrinsics: Intrinsics,
    projector: np.ndarray,
    lobe_deg: float,
    max_incidence_deg: float,
) -> np.ndarray:
    """(H, W) bool: the ``specular`` pixels that return no depth (effect (s) of the module doc).

    A specular pixel drops out when the camera is within ``lobe_deg`` (deg) of the mirror
    direction of the projector's ray, or when the viewing ray meets the surface at an incidence
    above ``max_incidence_deg`` (deg; 90 disables that part). Depth in m, projector position in
    the camera frame (m).
    """
    out = np.zeros(depth.shape, dtype=bool)
    if not specular.any():
        return out
    # Only the specular pixels' bounding box (1 px more for the normals' differences).
    rows, cols = np.nonzero(specular.any(axis=1))[0], np.nonzero(specular.any(axis=0))[0]
    v0, v1 = max(rows[0] - 1, 0), min(rows[-1] + 2, depth.shape[0])
    u0, u1 = max(cols[0] - 1, 0), min(cols[-1] + 2, depth.shape[1])
    crop = Intrinsics(u1 - u0, v1 - v0, intrinsics.fx, intrinsics.fy, intrinsics.cx - u0, intrinsics.cy - v0)
    out[v0:v1, u0:u1] = _specular_dropout_full(depth[v0:v1, u0:u1], specular[v0:v1, u0:u1], crop, projector,
                                               lobe_deg, max_incidence_deg)
    return out


def _specular_dropout_full(
    depth: np.ndarray,
    specular: np.ndarray,
    intrinsics: Intrinsics,
    projector: np.ndarray,
    lobe_deg: float,
    max_incidence_deg: float,
) -> np.ndarray:
    """:func:`specular_dropout` over the whole of ``depth`` (no cropping)."""
    normals = surface_normals(depth, intrinsics)
    angle = mirror_angle(depth, normals, intrinsics, projector)
    h, w = depth.shape
    x = depth_to_points(depth, intrinsics).reshape(h, w, 3)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos_inc = np.sum(-x * normals, axis=-1) / np.linalg.norm(x, axis=-1)
        highlight = angle < np.radians(lobe_deg)
        grazing = cos_inc < np.cos(np.radians(max_incidence_deg))
    if max_incidence_deg >= 90.0:
        grazing[:] = False
    return specular & np.isfinite(depth) & (highlight | grazing)


# --- transparency ------------------------------------------------------------------
def table_plane_depth(camera: CameraSpec, table: TableSpec) -> np.ndarray:
    """(H, W) z-depth (m, camera frame) at which each pixel's ray meets the table's top face
    (the plane z = ``table.height`` of ``world`` within the table's x-y rectangle), NaN where
    it does not (behind the camera, parallel, or off the table). ``camera.pose`` is in world."""
    k = camera.intrinsics
    u = (np.arange(k.width, dtype=np.float64) - k.cx) / k.fx
    v = (np.arange(k.height, dtype=np.float64) - k.cy) / k.fy
    rays = np.stack(np.broadcast_arrays(u[None, :], v[:, None], 1.0), axis=-1)  # z component 1
    dirs = rays @ camera.pose.rotation.T  # world directions; the ray parameter is the z-depth
    origin = camera.pose.translation
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (table.height - origin[2]) / dirs[..., 2]
    hit = origin + s[..., None] * dirs
    inside = (
        (s > 0)
        & (np.abs(hit[..., 0] - table.center[0]) <= table.size[0] / 2.0)
        & (np.abs(hit[..., 1] - table.center[1]) <= table.size[1] / 2.0)
    )
    return np.where(inside, s, np.nan).astype(np.float32)


def body_far_depth(obj: ObjectSpec, pose: object, camera: CameraSpec) -> float:
    """The largest z-depth (m, camera frame) of the object's bounding box: the corners of its
    ``size`` box (a cylinder's (d, d, h)) placed at ``pose`` (``world`` <- object)."""
    half = np.asarray(obj.size, dtype=float) / 2.0
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    corners_world = pose.apply(signs * half)  # type: ignore[attr-defined]
    corners_cam = camera.pose.inverse().apply(corners_world)
    return float(corners_cam[:, 2].max())


def depth_behind(
    depth: np.ndarray,
    peeled: np.ndarray,
    peeled_blocked: np.ndarray,
    table_depth: np.ndarray | None,
) -> np.ndarray:
    """(H, W) z-depth (m) of the first surface behind a transparent body at every pixel.

    ``depth``: the true depth (the transparent body's front face). ``peeled``: a render with the
    near clip plane behind the body (NaN where nothing lies beyond it). ``peeled_blocked``: the
    peeled pixels that are themselves transparent (they are not used). ``table_depth``: the
    table plane's depth (:func:`table_plane_depth`) or None. The nearer of the peeled surface
    and the table plane behind ``depth``; NaN where neither exists.
    """
    cand = np.where(peeled_blocked, np.nan, peeled).astype(np.float32)
    if table_depth is not None:
        with np.errstate(invalid="ignore"):
            table = np.where(table_depth > depth, table_depth, np.nan)
        cand = np.fmin(cand, table)  # fmin: NaN loses
    return cand


def apply_transparency(depth: np.ndarray, transparent: np.ndarray, behind: np.ndarray) -> np.ndarray:
    """A copy of the true ``depth`` (m) whose ``transparent`` pixels take the ``behind`` depth
    (m, NaN where nothing lies behind): the geometry the projector and the IR camera see
    through transparent bodies (``see_through`` mode; the pixels that read nothing instead are
    drawn by the sensor, :meth:`tcf_kinect.sensor.KinectSensor.material_effects`)."""
    out = np.array(depth, dtype=np.float32, copy=True)
    out[transparent] = behind[transparent]
    return out
