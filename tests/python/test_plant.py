# SPDX-License-Identifier: GPL-3.0-or-later
"""hevctl.plant against hevctl linearize --json, and its parameter sets and trim."""

import math

import pytest

import hevctl
from hevctl import plant


def test_parameters_as_dicts():
    nominal = plant.parameters()
    assert nominal["m"] > 0 and nominal["g"] == pytest.approx(9.81, rel=1e-2)
    assert plant.parameters("lower")["m"] <= nominal["m"] <= plant.parameters("upper")["m"]
    assert plant.parameters("sample:7") == plant.parameters("sample:7")
    assert plant.parameters({"m": 1500.0})["m"] == 1500.0
    table = plant.parameter_table()
    assert {"symbol", "unit", "nominal", "interval", "description", "derived"} <= set(table[0])
    with pytest.raises(ValueError):
        plant.parameters("sideways")
    with pytest.raises(ValueError):
        plant.parameters({"no_such_parameter": 1.0})


@pytest.mark.parametrize("args", [
    ("vehicle", "origin", "linmod"),
    ("plant", "trim:speed=20,grade=10", "central"),
])
def test_linearize_equals_cli(cli, args):
    subsystem, at, method = args
    doc = cli.json("linearize", "--subsystem", subsystem, "--at", at, "--method", method)
    lin = plant.linearize(subsystem, at=at, method=method)
    assert isinstance(lin, plant.Linearization)
    assert lin.tf.num.tolist() == doc["tf"]["num"] and lin.tf.den.tolist() == doc["tf"]["den"]
    assert lin.ss.A.tolist() == doc["ss"]["a"] and lin.ss.D.tolist() == doc["ss"]["d"]
    assert lin.states == doc["states"] and lin.input == doc["input"]
    assert lin.output == doc["output"]
    assert lin.point["label"] == doc["point"]["label"]
    assert lin.point["x"] == doc["point"]["x"] and lin.point["e_a_V"] == doc["point"]["e_a_V"]
    assert lin.method == method and lin.subsystem == subsystem


def test_linearize_reproduces_eq27():
    lin = plant.linearize("vehicle")
    assert lin.tf.num[0] / lin.tf.den[0] == pytest.approx(7906, rel=1e-3)


def test_linearize_errors(cli):
    with pytest.raises(ValueError) as e:
        plant.linearize(at="trim:speed=fast")
    assert str(e.value) in cli.error("linearize", "--at", "trim:speed=fast")
    with pytest.raises(hevctl.NumericalError) as e:
        plant.linearize(at="trim:speed=20,grade=-25", engine_map="as-written")
    assert e.value.status == "setup_failed"


def test_trim():
    t = plant.trim(20.0, 10.0)
    assert t["status"] == "feasible"
    assert t["grade_rad"] == pytest.approx(math.radians(10.0))
    assert t["min_force_N"] <= t["required_force_N"] <= t["max_force_N"]
    assert t["point"]["label"] != "origin"
    with pytest.raises(hevctl.NumericalError) as e:
        plant.trim(20.0, 0.0, engine_map="as-written")
    assert e.value.status == "closed_throttle_too_strong"
    assert e.value.result["required_force_N"] < e.value.result["min_force_N"]
