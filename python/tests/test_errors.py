"""Scenario errors raise cdpr.ScenarioError with the command's FILE:LINE:COL: path: message."""
import pytest

import cdpr
from conftest import cli

BAD = """robot:
  towers:
    - {base: [0, 0, 0], height: 10}
  platform: {mass: -3}
  cables: []
"""


def test_the_exception_carries_the_commands_messages(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(BAD)
    with pytest.raises(cdpr.ScenarioError) as e:
        cdpr.run(str(p))
    rc, _, err = cli("check", str(p), check=False)
    assert rc == 2
    assert str(e.value) == err.rstrip("\n")
    d = e.value.diagnostics
    mass = [x for x in d if x.path == "robot.platform.mass"]
    assert mass and mass[0].file == str(p) and mass[0].line == 4 and mass[0].col == 20
    assert f"{p}:4:20: robot.platform.mass: " in str(e.value)


def test_an_override_is_blamed_at_its_position():
    with pytest.raises(cdpr.ScenarioError) as e:
        cdpr.Scenario(set={"simulation.duration": 20, "robot.cables[2].E": "stiff"})
    (d,) = e.value.diagnostics
    assert (d.file, d.line, d.col, d.path) == ("--set", 2, 19, "robot.cables[2].E")
    assert str(d) == "--set:2:19: robot.cables[2].E: 'stiff' is not a number"


def test_a_yaml_string_is_named_string():
    with pytest.raises(cdpr.ScenarioError) as e:
        cdpr.run("simulation:\n  duration: soon\n")
    assert "<string>:2:13: simulation.duration: 'soon' is not a number" in str(e.value).split("\n")


def test_a_missing_file():
    with pytest.raises(cdpr.ScenarioError) as e:
        cdpr.Scenario("/nonexistent/robot.yaml")
    assert str(e.value).startswith("/nonexistent/robot.yaml: ")
    assert "No such file" in str(e.value)
