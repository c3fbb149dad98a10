"""cdpr.run against the command: the same scenario gives the same numbers, bit for bit."""
import json
import os

import numpy as np
import pytest

import cdpr
from conftest import cli

SETS = {"simulation.duration": 12}  # the paper's closed loop with wind, filters and damper, shortened


@pytest.fixture(scope="module")
def paper_run():
    return cdpr.run(set=SETS)


def test_timeseries_equals_the_commands_npy_bit_for_bit(paper_run, tmp_path):
    cli("run", "--quiet", "-o", str(tmp_path), "--set", "simulation.duration=12", "--set", "output.format=npy")
    ref = np.load(tmp_path / "timeseries.npy")
    assert list(ref.dtype.names) == paper_run.columns
    assert len(ref) == len(paper_run.t) == 1201
    for name in ref.dtype.names:
        a = np.ascontiguousarray(ref[name]).view(np.uint64)
        b = np.ascontiguousarray(paper_run.timeseries[name]).view(np.uint64)
        assert np.array_equal(a, b), name


def test_timeseries_printed_is_the_commands_csv(paper_run, tmp_path):
    cli("run", "--quiet", "-o", str(tmp_path), "--set", "simulation.duration=12")
    lines = (tmp_path / "timeseries.csv").read_text().splitlines()
    assert lines[0] == ",".join(paper_run.columns)
    assert len(lines) == 1 + len(paper_run.t)
    data = paper_run.data
    for r in range(0, data.shape[1], 37):  # every 37th row, each value through the CSV writer's formatter
        assert lines[1 + r] == ",".join(cdpr.format_double(v, 10) for v in data[:, r]), r


def test_summary_equals_the_commands(paper_run, tmp_path):
    cli("run", "--quiet", "-o", str(tmp_path), "--set", "simulation.duration=12")
    ref = json.loads((tmp_path / "summary.json").read_text())
    mine = dict(paper_run.summary)
    for s in (ref, mine):
        s.pop("timing")  # wall time: the one part that varies run to run
    ref["scenario"] = mine["scenario"]  # the command names the embedded scenario "<embedded paper scenario>" too
    assert mine == ref
    assert mine["status"] == ("complete_with_warnings" if mine["warnings"] else "complete")
    # the statistics agree with the series themselves
    assert paper_run.summary["errors"]["ez"]["rms"] == pytest.approx(paper_run.rms("ez"), rel=1e-12)


def test_a_file_a_yaml_string_and_a_dict_give_the_same_run(example):
    path = example("small.yaml")
    by_file = cdpr.run(path)
    with open(path) as f:
        by_text = cdpr.run(f.read())
    as_dict = {
        "robot": {
            "damping": {"linear": 2, "angular": 0.5},
            "towers": [{"base": [-5, -3, 0], "height": 8, "E": 200e9, "outer_diameter": 0.2, "wall": 0.005},
                       {"base": [5, -3, 0], "height": 8, "E": 200e9, "outer_diameter": 0.2, "wall": 0.005}],
            "platform": {"mass": 20, "shape": {"type": "box", "size": [0.6, 0.6, 0.3]}},
            "cable_defaults": {"diameter": 0.006, "force_max": 5000},
            "cables": [
                {"name": "left_a", "role": "upper", "tower": 1, "height": 8, "distal": [0, -0.3, 0.15]},
                {"name": "left_c", "role": "upper", "tower": 1, "height": 8,
                 "distal": [-0.25980762113533157, 0.15, 0.15]},
                {"name": "right_a", "role": "upper", "tower": 2, "height": 8, "distal": [0, -0.3, 0.15]},
                {"name": "right_b", "role": "upper", "tower": 2, "height": 8,
                 "distal": [0.25980762113533157, 0.15, 0.15]},
                {"name": "wall_b", "role": "upper", "point": [0, 6, 8], "distal": [0.25980762113533157, 0.15, 0.15]},
                {"name": "wall_c", "role": "upper", "point": [0, 6, 8],
                 "distal": [-0.25980762113533157, 0.15, 0.15]}]},
        "trajectory": {"kind": "polyline", "center": [0, 0, 4], "waypoints": [[0, 0, 4], [1, 0, 4], [1, 1, 4.5]],
                       "blend_radius": 0.2, "max_speed": 0.1, "max_accel": 0.05, "hold_start": 1, "hold_end": 2},
        "simulation": {"rest_lengths": "pretension", "pretension": {"upper": 100, "lower": 100, "other": 100}},
        "output": {"rate": 50},
    }
    by_dict = cdpr.run(as_dict)
    assert by_file.data.shape[1] > 100
    for r in (by_text, by_dict):
        assert r.columns == by_file.columns
        assert np.array_equal(r.data.view(np.uint64), by_file.data.view(np.uint64))
    assert cdpr.Scenario(as_dict).cables[5]["name"] == "wall_c"


def test_overrides_as_dict_and_as_strings():
    a = cdpr.run(set={"simulation.duration": 1.5, "wind.enabled": False})
    b = cdpr.run(set=["simulation.duration=1.5", "wind.enabled=false"])
    assert a.t[-1] == 1.5 and len(a.t) == 151
    assert np.array_equal(a.data, b.data)
    assert not np.any(a["wind_fx"])  # the wind is off
