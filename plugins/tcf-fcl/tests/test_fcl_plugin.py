"""The fcl checker is found through the `tcf` entry point, built by the registry, validated,
and its shapes are the expected hulls."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from omegaconf import OmegaConf

from tcf.errors import ConfigError, TcfError
from tcf.interfaces.collision import CollisionChecker
from tcf.pose import Pose
from tcf.registry import discover
from tcf.testing.collision_contract import box_vertices
from tcf_fcl import FclConfig
from tcf_fcl.checker import FclChecker, FclShape, create

pytestmark = pytest.mark.fcl


def test_entry_point_registers_the_checker() -> None:
    registry = discover(autoload=True)
    spec = registry.get("collision", "fcl")
    assert spec.factory == "tcf_fcl.checker:create"
    assert spec.config is FclConfig
    assert spec.requires == ("fcl",)
    assert spec.distribution == "tcf-fcl"
    assert not registry.missing_imports(spec)
    assert not [b for b in registry.broken if b.plugin == "fcl"]


def test_registry_creates_a_working_checker() -> None:
    registry = discover(autoload=True)
    checker = registry.create("collision", FclConfig())
    assert isinstance(checker, FclChecker) and isinstance(checker, CollisionChecker)
    cube = checker.convex(box_vertices())
    assert checker.distance(cube, Pose(), cube, Pose(translation=[1.5, 0.0, 0.0])) == pytest.approx(0.5)
    # A mapping, as Hydra gives it, is validated into the schema.
    indep = registry.create("collision", {"name": "fcl", "gjk_solver": "indep"})
    assert indep.cfg.gjk_solver == "indep"
    with pytest.raises(ConfigError):
        registry.create("collision", {"name": "fcl", "gjk_solvr": "indep"})


def test_config_is_omegaconf_structured() -> None:
    node = OmegaConf.structured(FclConfig)
    assert node.name == "fcl" and node.gjk_solver == "libccd"
    cfg = OmegaConf.to_object(OmegaConf.merge(node, {"min_thickness": 1e-4}))
    assert create(cfg).cfg.min_thickness == 1e-4


@pytest.mark.parametrize("change", [{"gjk_solver": "gjk"}, {"min_thickness": 0.0}, {"min_thickness": 0.5}])
def test_impossible_config_is_a_config_error(change: dict) -> None:
    with pytest.raises(ConfigError, match="collision."):
        create(dataclasses.replace(FclConfig(), **change))


def test_entry_module_imports_no_engine() -> None:
    code = "import sys, tcf_fcl.plugin; print('fcl' in sys.modules, 'tcf_fcl.checker' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60)
    assert out.stdout.split() == ["False", "False"]


def test_shape_keeps_only_hull_vertices_with_outward_faces() -> None:
    checker = create(FclConfig())
    rng = np.random.default_rng(0)
    inner = rng.uniform(-0.4, 0.4, (40, 3))  # strictly inside the unit cube
    shape = checker.convex(np.vstack([box_vertices(), inner]))
    assert isinstance(shape, FclShape) and repr(shape) == "FclShape(8 vertices, 12 triangles)"
    assert shape.geometry.num_faces == 12
    v, t = shape.vertices, shape.triangles
    normals = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    centres = v[t].mean(axis=1)
    assert (np.einsum("ij,ij->i", normals, centres) > 0).all()  # the cube's centre is the origin
    # Signed volume by the divergence theorem: 1 m^3 only when every face points outward.
    assert np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6.0 == pytest.approx(1.0)


def test_intersecting_shapes_have_distance_zero() -> None:
    # FCL's signed distance can abort the interpreter (see tcf_fcl.checker); unsigned distance
    # is -1 inside, which the checker reports as 0.0, single and batched.
    checker = create(FclConfig())
    cube = checker.convex(box_vertices())
    inside = Pose(translation=[0.5, 0.0, 0.0])
    assert checker.distance(cube, Pose(), cube, inside) == 0.0
    assert checker.distance_many([(cube, Pose(), cube, inside)]).tolist() == [0.0]


def test_a_coal_like_foreign_shape_is_rejected() -> None:
    checker = create(FclConfig())
    cube = checker.convex(box_vertices())

    class Imposter:
        geometry = cube.geometry  # looks like a shape, but has no fcl placement slots

    with pytest.raises(TcfError, match="argument b is a Imposter, not a FclShape"):
        checker.collide(cube, Pose(), Imposter(), Pose())
