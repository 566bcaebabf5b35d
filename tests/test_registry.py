"""Plugin discovery: entry points, isolation of broken plugins, clear selection errors."""

from __future__ import annotations

import dataclasses
import textwrap

import pytest

from tcf.errors import PluginError, PluginNotFoundError, PluginUnavailableError
from tcf.registry import Registry, discover


@dataclasses.dataclass
class DummyConfig:
    name: str = "needs_missing"


def test_builtin_backends_come_from_entry_points():
    registry = discover(autoload=True, extra=[])
    robot = registry.get("robot", "pybullet")
    sensor = registry.get("sensor", "kinect")
    assert robot.distribution == "tcf-pybullet" and robot.plugin == "pybullet"
    assert sensor.distribution == "tcf-kinect" and sensor.version
    assert not registry.broken, registry.broken


def test_autoload_switch_and_explicit_plugins(monkeypatch):
    monkeypatch.setenv("TCF_DISABLE_PLUGIN_AUTOLOAD", "1")
    monkeypatch.delenv("TCF_PLUGINS", raising=False)
    assert discover().specs() == []
    monkeypatch.setenv("TCF_PLUGINS", "kinect")
    registry = discover()
    assert [s.name for s in registry.specs()] == ["kinect"]


def test_unknown_backend_lists_choices():
    registry = discover(autoload=True, extra=[])
    with pytest.raises(PluginNotFoundError) as info:
        registry.get("robot", "does_not_exist")
    assert "pybullet" in str(info.value) and "does_not_exist" in str(info.value)


def test_missing_dependency_is_named_at_selection():
    registry = Registry()
    registry.add("robot", "needs_missing", factory="tcf_no_such_module:create", config=DummyConfig,
                 requires=["surely_not_installed_pkg"])
    with pytest.raises(PluginUnavailableError) as info:
        registry.create("robot", DummyConfig())
    assert "surely_not_installed_pkg" in str(info.value)
    assert "pip install surely_not_installed_pkg" in str(info.value)


def test_registration_checks_the_config_schema():
    registry = Registry()
    with pytest.raises(PluginError, match="name"):
        registry.add("robot", "other_name", factory="m:f", config=DummyConfig)
    with pytest.raises(PluginError, match="unknown kind"):
        registry.add("gripper", "needs_missing", factory="m:f", config=DummyConfig)


def write_broken_plugin(folder, error="ModuleNotFoundError(\"No module named 'fancy_engine'\", name='fancy_engine')"):
    """A fake installed distribution whose entry-point module raises on import."""
    dist = folder / "tcf_broken_plugin-0.3.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: tcf-broken-plugin\nVersion: 0.3\n")
    (dist / "entry_points.txt").write_text("[tcf]\nbroken = tcf_broken_plugin\n")
    (folder / "tcf_broken_plugin.py").write_text(textwrap.dedent(f"raise {error}\n"))
    return folder


def test_broken_plugin_does_not_break_the_others(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(write_broken_plugin(tmp_path)))
    registry = discover(autoload=True, extra=[])
    assert registry.get("robot", "pybullet")
    [broken] = registry.broken
    assert broken.plugin == "broken" and broken.distribution == "tcf-broken-plugin"
    assert "fancy_engine" in broken.error
    with pytest.raises(PluginUnavailableError, match="fancy_engine"):
        registry.get("robot", "broken")


# `tcf-plugins` listing broken plugins, and selecting one: tests/test_bad_input.py.
