# SPDX-License-Identifier: GPL-3.0-or-later
"""hevctl.simulate against hevctl simulate --json and --out, the trajectory's numpy views,
options and errors; hevctl.reproduce against hevctl reproduce."""

import json

import numpy as np
import pytest

import hevctl


def without_elapsed(doc):
    doc = json.loads(json.dumps(doc))
    doc["solver"].pop("elapsed_s", None)
    return doc


def test_simulate_equals_cli(cli, tmp_path):
    doc = cli.json("simulate", "--t-final", "5", "--out", tmp_path / "out")
    run = hevctl.simulate(t_final=5.0)
    assert without_elapsed(run.json) == without_elapsed(doc)
    assert run.metrics == doc["metrics"] and run.assumptions == doc["assumptions"]
    assert run.status == "ok" and run.elapsed_s > 0
    assert run.to_csv() == (tmp_path / "out" / "trajectory.csv").read_text()
    assert len(run) == run.t.shape[0]


def test_simulate_options_as_the_cli_and_config(cli, tmp_path):
    args = ["--controller", "paper:C_hinf", "--grade", "none", "--t-final", "4",
            "--sample-period", "2e-3"]
    doc = cli.json("simulate", *args)
    run = hevctl.simulate(controller="paper:C_hinf", grade="none", t_final=4,
                          sample_period=2e-3)
    assert without_elapsed(run.json) == without_elapsed(doc)
    config = tmp_path / "run.toml"
    config.write_text('controller = "paper:C_hinf"\ngrade = "none"\nt-final = 9.0\n'
                      'sample_period = 2e-3\n')
    from_file = hevctl.simulate(str(config), t_final=4.0)
    assert without_elapsed(from_file.json) == without_elapsed(doc)
    from_dict = hevctl.simulate({"controller": "paper:C_hinf", "grade": "none",
                                 "t-final": 4.0, "sample_period": 2e-3})
    assert from_dict.metrics == doc["metrics"]


def test_simulate_result_is_typed(cli):
    # The typed attributes are the --json document's numbers (the same struct serialized).
    doc = cli.json("simulate", "--t-final", "5")
    run = hevctl.simulate(t_final=5.0)
    m = doc["metrics"]
    assert (run.iae, run.ise, run.itae) == (m["iae"], m["ise"], m["itae"])
    assert run.final_error == m["steady_state_error"]
    def same(x, documented):  # JSON writes an undefined figure (nan) as null
        return np.isnan(x) if documented is None else x == documented
    assert same(run.overshoot_pct, m["overshoot_pct"])
    assert same(run.rise_time_s, m["rise_time_s"])
    assert same(run.settling_time_s, m["settling_time_s"])
    assert run.controller == "pid" and run.loop == "cascade"
    assert run.solver == doc["solver"]["name"] and run.steps == doc["solver"]["steps"]


def test_simulate_takes_objects_not_text(cli):
    # A TransferFunction is used as given (never printed and parsed back); a dict of Table 1
    # names replaces nominal values. The references are the CLI's runs of the same text and
    # of a parameter file.
    args = ["--controller", "paper:C_hinf", "--grade", "none", "--t-final", "3"]
    doc = cli.json("simulate", *args)
    c = hevctl.lti.TransferFunction("paper:C_hinf")
    run = hevctl.simulate(controller=c, grade="none", t_final=3.0)
    assert run.iae == pytest.approx(doc["metrics"]["iae"], rel=1e-9)
    assert run.assumptions["controller_name"] == str(c)
    heavy = hevctl.simulate(params={"m": 1500.0}, t_final=10.0)
    light = hevctl.simulate(t_final=10.0)
    assert heavy.assumptions["params"] == "given" and heavy.iae != light.iae
    with pytest.raises(ValueError, match="'m'|mass|unknown"):
        hevctl.simulate(params={"mass": 1.0})


def test_trajectory_columns_are_views():
    run = hevctl.simulate(t_final=2.0)
    t = run.t
    assert t.dtype == np.float64 and t.ndim == 1
    assert not t.flags.writeable and not t.flags.owndata
    assert np.shares_memory(t, run.t)  # the same C++ buffer each time, never a copy
    cols = run.trajectory
    assert list(cols) == ["t", "v_ref", "v", "theta_ref", "theta", "i_a", "e_a", "F_e", "beta"]
    assert all(c.shape == t.shape for c in cols.values())
    assert np.shares_memory(cols["v"], run.v)
    del run
    assert t[-1] == pytest.approx(2.0)  # the view keeps the result alive


def test_simulate_bad_input(cli):
    with pytest.raises(ValueError) as e:
        hevctl.simulate(solver="euler")
    assert str(e.value) in cli.error("simulate", "--solver", "euler")
    with pytest.raises(ValueError) as e:
        hevctl.simulate(t_final=-1.0)
    assert str(e.value) in cli.error("simulate", "--t-final", "-1")
    with pytest.raises(ValueError, match="unknown option 'no-such-option'"):
        hevctl.simulate(no_such_option=1)
    with pytest.raises(ValueError, match="must be a string or a number"):
        hevctl.simulate(t_final=[1.0])
    with pytest.raises(ValueError):
        hevctl.simulate(t_final="long")
    # Bounded before it starts, as the CLI (issue 28): 2e13 samples beyond --max-steps 1e8,
    # and the rtol floor 1e-13.
    with pytest.raises(ValueError) as e:
        hevctl.simulate(sample_period=1e-12)
    assert str(e.value) in cli.error("simulate", "--sample-period", "1e-12")
    assert "beyond the limit of 1e+08" in str(e.value)
    with pytest.raises(ValueError, match="expected 1e-13 <= rtol"):
        hevctl.simulate(rtol=1e-300)


def test_simulate_numerical_failure_carries_the_status(cli):
    doc = cli.json("simulate", "--engine-map", "as-written", "--t-final", "2", expect=1)
    with pytest.raises(hevctl.NumericalError) as e:
        hevctl.simulate(engine_map="as-written", t_final=2.0)
    assert e.value.status == doc["status"]
    assert without_elapsed(e.value.result.json) == without_elapsed(doc)


def test_reproduce_a_section_equals_cli(cli, tmp_path):
    cli.run("reproduce", "--only", "table7.P", "--no-figures", "--out", tmp_path / "cli")
    doc = hevctl.reproduce(str(tmp_path / "py"), only="table7.P", figures=False, threads=2)
    expected = json.loads((tmp_path / "cli" / "results.json").read_text())
    assert doc == expected
    for name in ("results.json", "report.md", "report.html"):
        assert (tmp_path / "py" / name).read_text() == (tmp_path / "cli" / name).read_text()
    with pytest.raises(ValueError) as e:
        hevctl.reproduce(str(tmp_path / "bad"), only="nonsense")
    assert str(e.value) in cli.error("reproduce", "--only", "nonsense", "--out",
                                     tmp_path / "bad2")
