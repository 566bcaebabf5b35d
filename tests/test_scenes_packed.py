"""The packed-blocks generator: seeded rows, grids and rings of touching blocks, some stacked."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from omegaconf import OmegaConf

from tcf.errors import SceneError
from tcf.scenes import BinSpec, SceneConfig, SceneSpec, TableSpec, resolve_scene, validate_scene
from tcf.scenes.packed import generate_packed, group_sizes
from tcf.scenes.resolve import object_prism
from tcf.scenes.geometry import signed_distance_2d
from tcf.scenes.spec import PackedSpec

CONF_SCENE = Path(__file__).resolve().parents[1] / "conf" / "scene"


def packed(n: int, seed: int, **params) -> list:
    return generate_packed(n, seed, PackedSpec(**params), TableSpec())


def _ground_and_tops(objects: list) -> tuple[list, list]:
    ground = [o for o in objects if abs(o.position[2] - o.size[2] / 2) < 1e-6]
    return ground, [o for o in objects if o not in ground]


@pytest.mark.parametrize("n", [3, 4, 5, 6, 7, 8, 9, 12])
def test_every_ground_block_touches_a_neighbour_and_nothing_interpenetrates(n: int) -> None:
    for seed in range(10):
        objects = packed(n, seed)
        assert len(objects) == n and [o.name for o in objects] == [f"obj{i}" for i in range(n)]
        validate_scene(SceneSpec("packed", TableSpec(), BinSpec(), objects))  # no interpenetration, on the table
        ground, tops = _ground_and_tops(objects)
        prisms = {o.name: object_prism(o) for o in ground}
        for o in ground:
            gaps = [signed_distance_2d(prisms[o.name], prisms[p.name]) for p in ground if p is not o]
            assert min(gaps) <= 0.002 + 1e-4, (n, seed, o.name, min(gaps))  # touching at the face or corner
        for t in tops:  # a stacked block rests on a ground block and lies within its top face
            base = [g for g in ground if abs(g.position[2] + g.size[2] / 2 - (t.position[2] - t.size[2] / 2)) < 1e-6
                    and np.allclose(g.position[:2], t.position[:2])]
            assert len(base) == 1 and t.size[0] <= base[0].size[0] + 1e-9 and t.size[1] <= base[0].size[1] + 1e-9
        for o in objects:
            assert all(0.04 - 1e-9 <= s <= 0.06 + 1e-9 for s in o.size[2:]), o.size
            assert min(o.size[:2]) >= 0.04 - 1e-9 and max(o.size[:2]) <= 0.06 + 1e-9


def test_same_seed_same_scene_other_seed_other_scene() -> None:
    assert packed(7, 3) == packed(7, 3)
    assert packed(7, 3) != packed(7, 4)


def test_stack_share_and_groups() -> None:
    assert group_sizes(3, PackedSpec()) == (0, [3])
    assert group_sizes(12, PackedSpec()) == (2, [5, 5])  # 10 ground blocks: two groups of at most 8
    assert group_sizes(7, PackedSpec(stack_fraction=1.0)) == (2, [5])  # never more than a third stacked
    ground, tops = _ground_and_tops(packed(12, 0))
    assert len(tops) == 2 and len(ground) == 10


def test_layouts_can_be_restricted_to_rows() -> None:
    # One row: the blocks' centres are collinear (a 4-block row, any yaw).
    objects = packed(4, 0, layouts=["row"], stack_fraction=0.0)
    xy = np.array([o.position[:2] for o in objects])
    d = xy - xy.mean(axis=0)
    assert np.linalg.svd(d, compute_uv=False)[1] < 0.01


@pytest.mark.parametrize(("params", "key"), [
    ({"block_range": [0.06, 0.04]}, "block_range"),
    ({"layouts": ["spiral"]}, "layouts"),
    ({"gap_range": [-0.01, 0.0]}, "gap_range"),
    ({"region_min": [0.0, -2.0]}, "region_min"),
])
def test_bad_parameters_name_the_key(params: dict, key: str) -> None:
    with pytest.raises(SceneError, match=f"scene.packed.{key}"):
        packed(5, 0, **params)


def test_too_many_blocks_for_the_region_is_a_scene_error_with_a_fix() -> None:
    with pytest.raises(SceneError, match="could not place") as err:
        packed(40, 0, region_min=[0.5, -0.05], region_max=[0.6, 0.05])
    assert "scene.num_objects" in str(err.value)


def test_the_packed_preset_resolves_through_the_scene_config() -> None:
    data = yaml.safe_load((CONF_SCENE / "packed.yaml").read_text())
    data.pop("defaults")
    cfg = OmegaConf.merge(OmegaConf.structured(SceneConfig), data, {"seed": 5, "num_objects": 8})
    spec = resolve_scene(cfg)
    assert spec.name == "packed" and len(spec.objects) == 8
    assert spec.objects == packed(8, 5)
    with pytest.raises(SceneError, match="unknown key|layout"):
        resolve_scene(OmegaConf.merge(cfg, {"packed": {"layouts": ["spiral"]}}))
