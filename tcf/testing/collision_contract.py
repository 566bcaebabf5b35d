"""The contract every collision checker backend must pass (backend-agnostic: fcl, coal, ...).

Use it by subclassing in the backend's test module and providing the ``checker`` fixture::

    from tcf.testing.collision_contract import CollisionContract

    class TestMyCheckerContract(CollisionContract):
        @pytest.fixture
        def checker(self):
            return registry.create("collision", MyConfig())

What it checks, with shapes in their own frames and poses in ``world`` (metres):

- the checker satisfies :class:`tcf.interfaces.collision.CollisionChecker` and also has
  ``distance_many`` (the batch form of ``distance``);
- two unit cubes: separated by a gap g along any axis -> no collision and distance g to
  rounding (``exact_tol``), for g from 10 micrometres to 0.5 m; touching -> distance 0 within
  ``distance_tol`` (whether exactly touching shapes "collide" is left to the backend: it is
  a boundary case inside the solvers' tolerance); overlapping by 10 micrometres up to
  containment -> collision and distance <= 0;
- rotations are applied: a cube turned 45 degrees about z (or with a body diagonal along x)
  reaches sqrt(2)/2 (sqrt(3)/2) from its centre, not 1/2;
- vertices given off the shape's origin compose with the pose (``p_world = R p + t``), and
  results do not change under a common rigid motion of both shapes;
- degenerate vertex sets still give usable shapes: a flat (coplanar) set such as a top
  surface, also tilted, and 3, 2 and 1 points; distances to them are right within
  ``flat_tol`` (a backend may give them a tiny thickness);
- non-finite or mis-shaped vertices, and arguments that are not the checker's shapes or
  not :class:`Pose`, raise a :class:`tcf.errors.TcfError` naming the problem;
- ``collide_many`` / ``distance_many`` equal the single calls exactly, also with shapes and
  Pose objects repeated across pairs, a shape paired with itself, and single calls in
  between; empty batches give empty arrays;
- results are symmetric ((a, b) vs (b, a)), consistent (collide iff distance <= 0, away
  from the tolerance band) and repeatable.

Helpers for other tests and benchmarks: :func:`box_vertices`, :func:`random_convex_pairs`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tcf.errors import TcfError
from tcf.interfaces.collision import CollisionChecker
from tcf.pose import Pose


def box_vertices(size: Any = (1.0, 1.0, 1.0), center: Any = (0.0, 0.0, 0.0)) -> np.ndarray:
    """(8, 3) corners of an axis-aligned box with edge lengths ``size`` (m) around ``center``."""
    half = 0.5 * np.asarray(size, float)
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    return signs * half + np.asarray(center, float)


def random_convex_pairs(
    n: int,
    seed: int,
    n_vertices: int | tuple[int, int] = (4, 40),
    flat_fraction: float = 0.0,
    half_extent: tuple[float, float] = (0.01, 0.1),
    spread: float = 0.065,
) -> list[tuple[np.ndarray, Pose, np.ndarray, Pose]]:
    """``n`` seeded random ``(vertices_a, pose_a, vertices_b, pose_b)`` pairs in ``world`` (m).

    Each vertex set is ``n_vertices`` points (an int, or a (low, high) range) uniform in a box
    of random half-extents within ``half_extent``; a fraction ``flat_fraction`` of the sets
    is flat (one coordinate zero: coplanar points). Poses have uniformly random rotations
    and translations uniform in [-spread, spread]^3; the defaults make roughly half the
    pairs intersect.
    """
    rng = np.random.default_rng(seed)

    def vertices() -> np.ndarray:
        k = n_vertices if isinstance(n_vertices, int) else int(rng.integers(n_vertices[0], n_vertices[1] + 1))
        pts = rng.uniform(-1.0, 1.0, (k, 3)) * rng.uniform(half_extent[0], half_extent[1], 3)
        if rng.random() < flat_fraction:
            pts[:, rng.integers(3)] = 0.0
        return pts

    def pose() -> Pose:
        rot = Rotation.random(random_state=int(rng.integers(2**31))).as_matrix()
        return Pose(rot, rng.uniform(-spread, spread, 3), "world", "shape")

    return [(vertices(), pose(), vertices(), pose()) for _ in range(n)]


def _at(x: float = 0.0, y: float = 0.0, z: float = 0.0, rotation: np.ndarray | None = None) -> Pose:
    return Pose(np.eye(3) if rotation is None else rotation, [x, y, z], "world", "shape")


class CollisionContract:
    """Backend-agnostic tests of a :class:`CollisionChecker`; subclasses provide ``checker``."""

    #: known polytope distances (touching, rotated corners): absolute tolerance (m)
    distance_tol: float = 1e-6
    #: face-to-face gaps of boxes: absolute tolerance (m); "exact" up to rounding
    exact_tol: float = 1e-9
    #: distances to degenerate (flat, 1-3 point) sets, which may be given a tiny thickness (m)
    flat_tol: float = 1e-4

    #: The registered checker to test (``backend = "NAME"``; :mod:`tcf.testing`) instead of a ``checker`` fixture.
    backend: str | None = None
    backend_config: dict = {}

    @pytest.fixture
    def checker(self) -> CollisionChecker:
        """The checker named by ``backend``, built through the registry."""
        from tcf.testing import contract_backend

        return contract_backend(self, "collision")

    # --- protocol ------------------------------------------------------------------------
    def test_satisfies_the_protocol(self, checker: Any) -> None:
        assert isinstance(checker, CollisionChecker)
        assert callable(getattr(checker, "distance_many", None)), "distance_many(pairs) is part of the contract"

    def test_result_types(self, checker: Any) -> None:
        cube = checker.convex(box_vertices())
        hit = checker.collide(cube, _at(), cube, _at(0.5))
        miss = checker.collide(cube, _at(), cube, _at(2.0))
        assert type(hit) is bool and type(miss) is bool and hit and not miss
        assert type(checker.distance(cube, _at(), cube, _at(2.0))) is float
        assert checker.collide_many([(cube, _at(), cube, _at(0.5))]).dtype == np.bool_
        assert checker.distance_many([(cube, _at(), cube, _at(2.0))]).dtype == np.float64

    def test_vertices_may_be_a_list(self, checker: Any) -> None:
        cube = checker.convex(box_vertices().tolist())
        assert checker.distance(cube, _at(), cube, _at(1.25)) == pytest.approx(0.25, abs=self.exact_tol)

    # --- two unit cubes ------------------------------------------------------------------
    @pytest.mark.parametrize("axis", [0, 1, 2])
    @pytest.mark.parametrize("gap", [1e-5, 1e-3, 0.02, 0.5])
    def test_separated_cubes_distance_is_the_gap(self, checker: Any, axis: int, gap: float) -> None:
        cube = checker.convex(box_vertices())
        other = checker.convex(box_vertices())
        t = np.zeros(3)
        t[axis] = 1.0 + gap
        t[(axis + 1) % 3] = 0.3  # offset sideways: the faces still face each other
        pose_b = _at(*t)
        assert checker.collide(cube, _at(), other, pose_b) is False
        assert checker.distance(cube, _at(), other, pose_b) == pytest.approx(gap, abs=self.exact_tol)

    @pytest.mark.parametrize("axis", [0, 1, 2])
    def test_touching_cubes_have_zero_distance(self, checker: Any, axis: int) -> None:
        cube = checker.convex(box_vertices())
        t = np.zeros(3)
        t[axis] = 1.0
        d = checker.distance(cube, _at(), cube, _at(*t))
        assert abs(d) <= self.distance_tol
        assert isinstance(checker.collide(cube, _at(), cube, _at(*t)), bool)  # boundary: either answer

    @pytest.mark.parametrize("overlap", [1e-5, 1e-3, 0.1, 0.5, 1.0])
    def test_overlapping_cubes_collide(self, checker: Any, overlap: float) -> None:
        cube = checker.convex(box_vertices())
        for axis in range(3):
            t = np.zeros(3)
            t[axis] = 1.0 - overlap
            assert checker.collide(cube, _at(), cube, _at(*t)) is True
            assert checker.distance(cube, _at(), cube, _at(*t)) <= 0.0

    def test_contained_cube_collides(self, checker: Any) -> None:
        big = checker.convex(box_vertices((1.0, 1.0, 1.0)))
        small = checker.convex(box_vertices((0.1, 0.2, 0.3)))
        pose = _at(0.1, -0.2, 0.05, Rotation.from_euler("xyz", [0.3, 0.2, 0.1]).as_matrix())
        assert checker.collide(big, _at(), small, pose) and checker.collide(small, pose, big, _at())
        assert checker.distance(big, _at(), small, pose) <= 0.0

    def test_boxes_of_different_sizes(self, checker: Any) -> None:
        a = checker.convex(box_vertices((0.06, 0.04, 0.08)))  # an object of the thesis's scale
        b = checker.convex(box_vertices((0.10, 0.05, 0.04)))
        # a spans y in [-0.02, 0.02]; b, centred at y = 0.02 + 0.025 + 0.003, spans [0.023, 0.073].
        pose_b = _at(0.01, 0.045 + 0.003, -0.01)
        assert checker.collide(a, _at(), b, pose_b) is False
        assert checker.distance(a, _at(), b, pose_b) == pytest.approx(0.003, abs=self.exact_tol)

    # --- rotation and pose composition ------------------------------------------------
    @pytest.mark.parametrize("gap", [0.01, -0.01])
    def test_rotated_cube_corner_reaches(self, checker: Any, gap: float) -> None:
        cube = checker.convex(box_vertices())
        rz = Rotation.from_euler("z", 45, degrees=True).as_matrix()
        reach = math.sqrt(2.0) / 2.0  # a vertical edge of the turned cube lies at x = sqrt(2)/2
        pose_b = _at(reach + 0.5 + gap)
        assert checker.collide(cube, _at(rotation=rz), cube, pose_b) is (gap < 0)
        d = checker.distance(cube, _at(rotation=rz), cube, pose_b)
        if gap > 0:
            assert d == pytest.approx(gap, abs=self.distance_tol)
        else:
            assert d <= 0.0
        # The same with the rotated cube second and on the other side.
        assert checker.collide(cube, _at(-(reach + 0.5 + gap)), cube, _at(rotation=rz)) is (gap < 0)

    @pytest.mark.parametrize("gap", [0.02, -0.02])
    def test_cube_with_a_corner_forward(self, checker: Any, gap: float) -> None:
        # Turn the body diagonal (1, 1, 1) onto +x: the corner reaches sqrt(3)/2.
        diag = np.ones(3) / math.sqrt(3.0)
        rot = Rotation.align_vectors([[1.0, 0.0, 0.0]], [diag])[0].as_matrix()
        cube = checker.convex(box_vertices())
        pose_b = _at(math.sqrt(3.0) / 2.0 + 0.5 + gap, 0.0, 0.0)
        assert checker.collide(cube, _at(rotation=rot), cube, pose_b) is (gap < 0)
        if gap > 0:
            assert checker.distance(cube, _at(rotation=rot), cube, pose_b) == pytest.approx(gap, abs=self.distance_tol)

    def test_off_origin_vertices_compose_with_the_pose(self, checker: Any) -> None:
        center = np.array([0.3, -0.2, 0.5])
        shifted = checker.convex(box_vertices((0.2, 0.2, 0.2), center))
        centred = checker.convex(box_vertices((0.2, 0.2, 0.2)))
        probe = checker.convex(box_vertices((0.1, 0.1, 0.1)))
        rz = Rotation.from_euler("z", 90, degrees=True).as_matrix()
        pose = _at(1.0, 2.0, 0.0, rz)
        world_center = rz @ center + pose.translation  # (1.2, 2.3, 0.5)
        equivalent = _at(*world_center, rotation=rz)
        probe_pose = _at(world_center[0] + 0.15 + 0.01, world_center[1], world_center[2])
        d_shifted = checker.distance(shifted, pose, probe, probe_pose)
        assert d_shifted == pytest.approx(0.01, abs=self.distance_tol)
        assert d_shifted == pytest.approx(checker.distance(centred, equivalent, probe, probe_pose), abs=self.distance_tol)
        assert checker.collide(shifted, pose, probe, _at(*world_center)) is True
        # Composed poses: placing the shape at (world <- parent) @ (parent <- shape).
        parent = Pose(Rotation.from_euler("z", 30, degrees=True).as_matrix(), [0.5, 0.0, 0.2], "world", "parent")
        local = Pose(rz, [0.0, 0.1, 0.0], "parent", "shape")
        composed = parent @ local
        expected_center = parent.apply(local.apply(center))
        d = checker.distance(shifted, composed, probe, _at(*(expected_center + [0.0, 0.0, 0.15 + 0.01])))
        assert d == pytest.approx(0.01, abs=self.distance_tol)

    def test_common_rigid_motion_changes_nothing(self, checker: Any) -> None:
        motion = Pose(Rotation.from_euler("xyz", [0.7, -1.1, 2.3]).as_matrix(), [0.4, -0.3, 0.8], "world", "world")
        for va, pa, vb, pb in random_convex_pairs(30, seed=11, n_vertices=20):
            a, b = checker.convex(va), checker.convex(vb)
            d0 = checker.distance(a, pa, b, pb)
            d1 = checker.distance(a, motion @ pa, b, motion @ pb)
            if d0 > self.distance_tol:
                assert d1 == pytest.approx(d0, abs=self.distance_tol)
                assert not checker.collide(a, motion @ pa, b, motion @ pb)
            elif d0 < -self.distance_tol or checker.collide(a, pa, b, pb):
                assert d1 <= self.distance_tol

    # --- degenerate vertex sets -------------------------------------------------------
    def test_flat_top_surface(self, checker: Any) -> None:
        # A 10 cm square top surface at z = 0.05: four coplanar points.
        square = np.array([[-0.05, -0.05, 0.05], [0.05, -0.05, 0.05], [0.05, 0.05, 0.05], [-0.05, 0.05, 0.05]])
        top = checker.convex(square)
        box = checker.convex(box_vertices((0.1, 0.1, 0.1)))
        below = _at(0.0, 0.0, 0.05 - 0.01 - 0.05)  # the box's top 1 cm under the surface
        assert checker.collide(top, _at(), box, below) is False
        assert checker.distance(top, _at(), box, below) == pytest.approx(0.01, abs=self.flat_tol)
        assert checker.collide(top, _at(), box, _at(0.0, 0.0, 0.05)) is True  # the box straddles it
        beside = _at(0.05 + 0.02 + 0.05, 0.0, 0.05)
        assert checker.distance(top, _at(), box, beside) == pytest.approx(0.02, abs=self.flat_tol)
        assert checker.distance(box, beside, top, _at()) == pytest.approx(0.02, abs=self.flat_tol)

    def test_tilted_flat_point_set(self, checker: Any) -> None:
        rng = np.random.default_rng(3)
        frame = Rotation.from_euler("xyz", [0.4, -0.9, 1.3]).as_matrix()  # columns: e1, e2, normal
        origin = np.array([0.2, -0.1, 0.3])
        local = np.column_stack([rng.uniform(-0.04, 0.04, (50, 2)), np.zeros(50)])
        flat = checker.convex(local @ frame.T + origin)  # 50 coplanar points in the shape frame
        probe = checker.convex(box_vertices((0.01, 0.01, 0.01), (0.0, 0.0, 0.02 + 0.005)))
        probe_pose = Pose(frame, origin, "world", "probe")  # the probe 2 cm above the plane
        assert checker.collide(flat, _at(), probe, probe_pose) is False
        assert checker.distance(flat, _at(), probe, probe_pose) == pytest.approx(0.02, abs=self.flat_tol)
        through = Pose(frame, origin - 0.025 * frame[:, 2], "world", "probe")  # probe centred on the plane
        assert checker.collide(flat, _at(), probe, through) is True

    @pytest.mark.parametrize("count", [3, 2, 1])
    def test_fewer_than_four_points(self, checker: Any, count: int) -> None:
        pts = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]])[:count]
        few = checker.convex(pts)
        box = checker.convex(box_vertices((0.1, 0.1, 0.1)))
        above = _at(0.0, 0.0, 0.03 + 0.05)  # the box's bottom 3 cm above the points' plane
        assert checker.collide(few, _at(), box, above) is False
        assert checker.distance(few, _at(), box, above) == pytest.approx(0.03, abs=self.flat_tol)
        assert checker.collide(few, _at(), box, _at(0.0, 0.0, 0.04)) is True
        assert checker.collide(box, _at(0.0, 0.0, 0.04), few, _at()) is True

    # --- errors ------------------------------------------------------------------------
    @pytest.mark.parametrize(
        ("vertices", "words"),
        [
            (np.array([[0.0, 0.0, 0.0], [1.0, 0.0, np.nan], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), "NaN"),
            (np.array([[0.0, 0.0, 0.0], [1.0, 0.0, np.inf], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), "inf"),
            (np.zeros((4, 2)), "(N, 3)"),
            (np.zeros((0, 3)), "no vertices"),
        ],
    )
    def test_bad_vertices_raise_a_tcf_error(self, checker: Any, vertices: np.ndarray, words: str) -> None:
        with pytest.raises(TcfError, match=r"vertices") as info:
            checker.convex(vertices)
        assert words in str(info.value)

    def test_foreign_arguments_raise_a_tcf_error(self, checker: Any) -> None:
        cube = checker.convex(box_vertices())
        with pytest.raises(TcfError, match="argument a"):
            checker.collide(box_vertices(), _at(), cube, _at(2.0))
        with pytest.raises(TcfError, match="argument pose_b"):
            checker.distance(cube, _at(), cube, np.eye(4))
        with pytest.raises(TcfError, match="argument b"):
            checker.collide_many([(cube, _at(), "cube", _at(2.0))])
        with pytest.raises(TcfError, match="argument pose_a"):
            checker.distance_many([(cube, None, cube, _at(2.0))])

    # --- batches, symmetry, consistency -------------------------------------------------
    def _mixed_pairs(self, checker: Any) -> list[tuple[Any, Pose, Any, Pose]]:
        """Pairs that reuse shapes and Pose objects, consecutively and not, and self-pairs."""
        rng = np.random.default_rng(7)
        data = random_convex_pairs(8, seed=5, n_vertices=(4, 30), flat_fraction=0.25)
        shapes = [checker.convex(v) for va, _, vb, _ in data for v in (va, vb)]
        poses = [p for _, pa, _, pb in data for p in (pa, pb)]
        pairs = []
        for _ in range(120):
            i, j = rng.integers(len(shapes), size=2)
            pairs.append((shapes[i], poses[int(rng.integers(len(poses)))], shapes[j], poses[int(rng.integers(len(poses)))]))
        # one moving shape against all the others at fixed poses, twice (a state-generation pattern)
        for pose in poses[:3]:
            pairs += [(shapes[0], pose, shapes[k], poses[k]) for k in range(1, len(shapes))]
        pairs += [(shapes[3], poses[2], shapes[3], poses[9])]  # a shape against itself
        return pairs

    def test_batches_equal_single_calls(self, checker: Any) -> None:
        pairs = self._mixed_pairs(checker)
        hits = checker.collide_many(pairs)
        dists = checker.distance_many(pairs)
        assert hits.shape == dists.shape == (len(pairs),)
        assert 0 < hits.sum() < len(pairs), "the mixed pairs should both collide and not"
        single_hits = np.array([checker.collide(*p) for p in pairs])
        single_dists = np.array([checker.distance(*p) for p in pairs])
        np.testing.assert_array_equal(hits, single_hits)
        np.testing.assert_array_equal(dists, single_dists)
        # Single calls in between must not leave stale placements for the next batch.
        np.testing.assert_array_equal(checker.collide_many(pairs[::-1]), single_hits[::-1])
        np.testing.assert_array_equal(checker.distance_many(pairs[::-1]), single_dists[::-1])

    def test_empty_batches(self, checker: Any) -> None:
        hits, dists = checker.collide_many([]), checker.distance_many([])
        assert hits.shape == (0,) and hits.dtype == np.bool_
        assert dists.shape == (0,) and dists.dtype == np.float64

    def test_shape_against_itself(self, checker: Any) -> None:
        cube = checker.convex(box_vertices())
        assert checker.distance(cube, _at(), cube, _at(0.0, 1.3, 0.0)) == pytest.approx(0.3, abs=self.exact_tol)
        assert checker.collide(cube, _at(), cube, _at(0.0, 0.0, 0.9)) is True

    def test_symmetric(self, checker: Any) -> None:
        for va, pa, vb, pb in random_convex_pairs(60, seed=21, flat_fraction=0.1):
            a, b = checker.convex(va), checker.convex(vb)
            dab, dba = checker.distance(a, pa, b, pb), checker.distance(b, pb, a, pa)
            if max(dab, dba) > self.distance_tol:
                assert dab == pytest.approx(dba, abs=self.distance_tol)
                assert checker.collide(a, pa, b, pb) is checker.collide(b, pb, a, pa) is False
            elif max(dab, dba) < -self.distance_tol:
                assert checker.collide(a, pa, b, pb) is checker.collide(b, pb, a, pa) is True

    def test_collide_agrees_with_distance(self, checker: Any) -> None:
        data = random_convex_pairs(200, seed=2, flat_fraction=0.1)
        pairs = [(checker.convex(va), pa, checker.convex(vb), pb) for va, pa, vb, pb in data]
        hits, dists = checker.collide_many(pairs), checker.distance_many(pairs)
        apart = dists > self.distance_tol
        assert not hits[apart].any(), "pairs at a positive distance collide"
        assert (dists[hits] <= self.distance_tol).all(), "colliding pairs have a positive distance"
        assert hits[dists < -self.distance_tol].all(), "pairs at a negative distance do not collide"
        assert 0.2 < hits.mean() < 0.8, f"random pairs collide in {hits.mean():.0%}: adjust random_convex_pairs"

    def test_repeatable(self, checker: Any) -> None:
        pairs = self._mixed_pairs(checker)
        first = (checker.collide_many(pairs), checker.distance_many(pairs))
        for va, pa, vb, pb in random_convex_pairs(20, seed=99):
            checker.distance(checker.convex(va), pa, checker.convex(vb), pb)
        np.testing.assert_array_equal(checker.collide_many(pairs), first[0])
        np.testing.assert_array_equal(checker.distance_many(pairs), first[1])
