"""The coal checker is found through the `tcf` entry point, built by the registry, validated;
its shapes are the expected hulls and its distances are signed."""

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
from tcf_coal import CoalConfig
from tcf_coal.checker import CoalChecker, CoalShape, create

pytestmark = pytest.mark.coal


def test_entry_point_registers_the_checker() -> None:
    registry = discover(autoload=True)
    spec = registry.get("collision", "coal")
    assert spec.factory == "tcf_coal.checker:create"
    assert spec.config is CoalConfig
    assert spec.requires == ("coal",)
    assert spec.distribution == "tcf-coal"
    assert not registry.missing_imports(spec)
    assert not [b for b in registry.broken if b.plugin == "coal"]


def test_registry_creates_a_working_checker() -> None:
    registry = discover(autoload=True)
    checker = registry.create("collision", CoalConfig())
    assert isinstance(checker, CoalChecker) and isinstance(checker, CollisionChecker)
    cube = checker.convex(box_vertices())
    assert checker.distance(cube, Pose(), cube, Pose(translation=[1.5, 0.0, 0.0])) == pytest.approx(0.5)
    # A mapping, as Hydra gives it, is validated into the schema.
    unsigned = registry.create("collision", {"name": "coal", "signed_distance": False})
    assert unsigned.cfg.signed_distance is False
    with pytest.raises(ConfigError):
        registry.create("collision", {"name": "coal", "gjk_tolerence": 1e-6})


def test_config_is_omegaconf_structured() -> None:
    node = OmegaConf.structured(CoalConfig)
    assert node.name == "coal" and node.gjk_tolerance == 1e-8 and node.signed_distance is True
    cfg = OmegaConf.to_object(OmegaConf.merge(node, {"gjk_tolerance": 1e-7}))
    assert create(cfg).cfg.gjk_tolerance == 1e-7


@pytest.mark.parametrize(
    "change", [{"gjk_tolerance": 0.0}, {"gjk_tolerance": 0.1}, {"min_thickness": -1.0}, {"signed_distance": 1}]
)
def test_impossible_config_is_a_config_error(change: dict) -> None:
    with pytest.raises(ConfigError, match="collision."):
        create(dataclasses.replace(CoalConfig(), **change))


def test_entry_module_imports_no_engine() -> None:
    code = "import sys, tcf_coal.plugin; print('coal' in sys.modules, 'tcf_coal.checker' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60)
    assert out.stdout.split() == ["False", "False"]


def test_shape_is_the_hull_with_outward_faces() -> None:
    checker = create(CoalConfig())
    rng = np.random.default_rng(0)
    shape = checker.convex(np.vstack([box_vertices((0.2, 0.3, 0.4)), rng.uniform(-0.09, 0.09, (40, 3))]))
    assert isinstance(shape, CoalShape) and repr(shape) == "CoalShape(8 vertices, 12 triangles)"
    assert shape.geometry.num_points == 8 and shape.geometry.num_polygons == 12
    # coal's volume integrates the oriented triangles: 0.024 m^3 only if all face outward.
    assert shape.geometry.computeVolume() == pytest.approx(0.2 * 0.3 * 0.4)


@pytest.mark.parametrize("overlap", [1e-4, 0.01, 0.3])
def test_signed_distance_is_minus_the_penetration(overlap: float) -> None:
    cube = box_vertices()
    signed, unsigned = create(CoalConfig()), create(CoalConfig(signed_distance=False))
    pose = Pose(translation=[0.2, 1.0 - overlap, 0.0])
    a, b = signed.convex(cube), unsigned.convex(cube)
    assert signed.distance(a, Pose(), a, pose) == pytest.approx(-overlap, abs=1e-9)
    assert signed.distance_many([(a, Pose(), a, pose)])[0] == pytest.approx(-overlap, abs=1e-9)
    assert unsigned.distance(b, Pose(), b, pose) == 0.0
    assert unsigned.distance_many([(b, Pose(), b, pose)]).tolist() == [0.0]


@pytest.mark.parametrize("gap", [1e-7, 1e-6, 1e-5])
def test_tiny_gaps_are_resolved(gap: float) -> None:
    # With coal's default gjk_tolerance (1e-6) these gaps read as contact (and a 1e-6 m gap
    # between coincident faces as an EPA failure, -DBL_MAX); the checker's 1e-8 resolves them.
    checker = create(CoalConfig())
    cube = checker.convex(box_vertices())
    pose = Pose(translation=[1.0 + gap, 0.0, 0.0])
    assert checker.collide(cube, Pose(), cube, pose) is False
    assert checker.distance(cube, Pose(), cube, pose) == pytest.approx(gap, rel=1e-6)


def test_an_fcl_like_foreign_shape_is_rejected() -> None:
    checker = create(CoalConfig())
    cube = checker.convex(box_vertices())
    with pytest.raises(TcfError, match="argument a is a ndarray, not a CoalShape"):
        checker.distance(box_vertices(), Pose(), cube, Pose())
