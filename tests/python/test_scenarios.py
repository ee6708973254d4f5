"""Scenario loading and validation from Python: the loader's strict checks, as exceptions."""
import pytest

import hybridnav
from conftest import BROKEN, EXPERIMENT2


def test_load_scenario_reads_the_file_and_applies_overrides():
    s = hybridnav.load_scenario(EXPERIMENT2)
    assert s.robot_count == 3
    assert s.duration_s == 120
    short = hybridnav.load_scenario(str(EXPERIMENT2), overrides={"timing.duration_s": "20", "seed": 7})
    assert short.duration_s == 20
    assert short.seed == 7
    assert "duration_s: 20" in short.yaml()


def test_unknown_key_raises_scenario_error_with_file_line_col_and_key_path():
    path = BROKEN / "unknown_key.yaml"
    with pytest.raises(hybridnav.ScenarioError) as info:
        hybridnav.load_scenario(path)
    text = str(info.value)
    assert f"{path}:13:3: error: controller.gama1: unknown key 'gama1'" in text
    (d,) = info.value.diagnostics
    assert (d["line"], d["column"], d["key_path"]) == (13, 3, "controller.gama1")
    assert isinstance(info.value, ValueError)


def test_every_error_of_a_file_is_listed():
    with pytest.raises(hybridnav.ScenarioError) as info:
        hybridnav.load_scenario(BROKEN / "several_errors.yaml")
    assert len(info.value.diagnostics) >= 2
    for d in info.value.diagnostics:
        assert d["text"] in str(info.value)


def test_a_bad_override_names_its_key():
    with pytest.raises(hybridnav.ScenarioError, match=r"timing\.duration_s"):
        hybridnav.load_scenario(EXPERIMENT2, overrides={"timing.duration_s": "soon"})
    with pytest.raises(hybridnav.ScenarioError, match=r"timing\.durations"):
        hybridnav.load_scenario(EXPERIMENT2, overrides={"timing.durations": "3"})
    with pytest.raises(TypeError):
        hybridnav.load_scenario(EXPERIMENT2, overrides={"timing.duration_s": [1, 2]})


def test_a_missing_file_is_a_scenario_error():
    with pytest.raises(hybridnav.ScenarioError, match="no_such_file.yaml"):
        hybridnav.load_scenario("no_such_file.yaml")


def test_validate_builds_the_controller():
    report = hybridnav.validate(EXPERIMENT2)
    assert report["scenario"].robot_count == 3
    assert isinstance(report["warnings"], list)
    # A file that loads but whose robots start in collision fails the controller checks.
    with pytest.raises(hybridnav.ScenarioError):
        hybridnav.validate(EXPERIMENT2, overrides={"robots[2].x_m": "-0.5"})
