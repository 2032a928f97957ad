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
