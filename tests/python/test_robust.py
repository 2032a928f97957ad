# SPDX-License-Identifier: GPL-3.0-or-later
"""hevctl.robust against the CLI (hinf, kharitonov, montecarlo --json), and the round trip of
a controller through hinfsyn, c2d and simulate."""

import json

import numpy as np
import pytest

import hevctl
from hevctl import lti, robust


def without_times(doc):
    return {k: v for k, v in doc.items() if k not in ("elapsed_s", "certify_elapsed_s")}


def test_mixsyn_equals_hinf_with_the_hinfopt_trace(cli):
    doc = cli.json("hinf")
    r = robust.mixsyn()
    assert isinstance(r, robust.MixsynResult) and r.message == ""
    assert r.json == without_times(doc)
    assert r.status == "ok" and r.vartheta == pytest.approx(1 / r.gamma)
    assert [row["value"] for row in r.trace] == [t["vartheta"] for t in doc["iterations"]]
    assert [row["info"] for row in r.trace] == [t["verdict"] for t in doc["iterations"]]
    assert r.trace[r.best_iteration - 1]["feasible"]
    assert r.certificate["closed_loop_stable"]
    assert r.z_names == ["W1S", "W2KS", "W3T"]
    assert isinstance(r.K, lti.StateSpace) and r.elapsed_s >= 0
    # The same problem given as objects, and the plain gamma bisection.
    b = robust.mixsyn(lti.TransferFunction("paper:G_N"), "paper:W1", "paper:W2", None,
                      method="bisection")
    assert b.z_names == ["W1S", "W2KS"] and b.gamma > 0
    expected = without_times(cli.json("hinf", "--w3", "none", "--method", "bisection"))
    assert b.json["problem"]["plant"] != expected["problem"]["plant"]  # labelled by its text
    b.json["problem"]["plant"] = expected["problem"]["plant"]
    assert b.json == expected


def test_mixsyn_errors(cli):
    with pytest.raises(ValueError) as e:
        robust.mixsyn(tol=-1.0)
    assert str(e.value) in cli.error("hinf", "--tol", "-1")
    with pytest.raises(hevctl.NumericalError) as e:
        robust.mixsyn(method="bisection", gamma_max=1e-3)
    assert e.value.status == "no_solution"
    assert e.value.result.status == "no_solution"


def test_hinfsyn_c2d_simulate_round_trip(tmp_path):
    p, nz, names = robust.augw(lti.TransferFunction("paper:G_N"), lti.TransferFunction("paper:W1"),
                               lti.TransferFunction("paper:W2"), lti.TransferFunction("paper:W3"))
    assert nz == 3 and names == ["W1S", "W2KS", "W3T"]
    r = robust.hinfsyn(p, 1, 1)
    assert isinstance(r, robust.HinfsynResult) and r.message == ""
    assert r.status == "ok" and r.certificate["closed_loop_stable"]
    assert r.certificate["closed_loop_norm"] <= r.gamma * (1 + 1e-5)
    assert r.iterations[-1]["gamma"] > 0 and r.elapsed_s >= 0
    k = r.K
    kd = lti.c2d(k, 1e-3, method="tustin")
    assert kd.nstates == k.nstates
    # Tustin maps s = 0 to z = 1: the same DC gain, up to the rounding of an ill-conditioned
    # realization (poles from 1e-3 to 1e3 rad/s; 1.5e-6 relative measured).
    assert kd.dcgain()[0, 0] == pytest.approx(k.dcgain()[0, 0], rel=1e-4)
    # The controller as a controller file (hevctl hinf --out's realization), in the loop.
    realization = {"a": k.A.tolist(), "b": k.B.tolist(), "c": k.C.tolist(), "d": k.D.tolist(),
                   "order": k.nstates, "form": "as-synthesized"}
    path = tmp_path / "controller.json"
    path.write_text(json.dumps({"realization": realization}))
    run = hevctl.simulate(controller=str(path), t_final=8.0, discretization="tustin")
    assert run.status == "ok"
    assert run.assumptions["controller_name"] == str(path)
    assert run.metrics["iae"] > 0
    with pytest.raises(hevctl.NumericalError) as e:
        robust.hinfsyn(p, 1, 1, gamma_max=1e-6)
    assert e.value.status == "no_solution"


def test_kharitonov_equals_cli(cli):
    assert robust.kharitonov(case="paper:2") == cli.json("kharitonov", "--case", "paper:2",
                                                         expect=(0, 1))
    assert robust.kharitonov(plant="paper:G_interval", controller="gain:1e-4") == cli.json(
        "kharitonov", "--plant", "paper:G_interval", "--controller", "gain:1e-4", expect=(0, 1))
    # A controller as an object is used as given (the query is typed, never text): C_hinf of
    # eq 56 on eq 61's interval plant gives the CLI's verdict and segment test.
    by_text = cli.json("kharitonov", "--plant", "paper:G_interval", "--controller",
                       "paper:C_hinf", expect=(0, 1))
    by_object = robust.kharitonov(plant="paper:G_interval",
                                  controller=lti.TransferFunction("paper:C_hinf"))
    assert by_object["robustly_stable"] == by_text["robustly_stable"]
    with pytest.raises(ValueError) as e:
        robust.kharitonov(lower=[1.0, 2.0], upper=[1.0])
    assert str(e.value) in cli.error("kharitonov", "--lower", "1,2", "--upper", "1")


def test_kharitonov_polynomials_and_interval_plant():
    polys, hurwitz, stable = robust.kharitonov_polynomials([1, 2, 3], [1, 4, 5])
    assert len(polys) == 4 and all(hurwitz) and stable
    g = robust.IntervalPlant([4e7], [6e7], [1, 600, 1.9e4, 6e4, 5e4, 20],
                             [1, 700, 2e4, 6.2e4, 5.2e4, 30])
    k = g.max_robust_gain()
    assert k["status"] == "ok" and 0 < k["gain"] < 0.01
    assert g.is_robustly_stable(lti.TransferFunction(1e-4))
    with pytest.raises(ValueError):
        robust.IntervalPlant([2.0], [1.0], [1.0, 1.0], [1.0, 1.0])


def test_montecarlo_lti_equals_cli(cli):
    doc = cli.json("montecarlo", "--controller", "gain:1e-4", "-n", "8", "--seed", "3")
    r = robust.montecarlo("gain:1e-4", samples=8, seed=3, threads=2)
    assert r["summary"] == doc
    s = r["samples"]
    assert s["x"].shape == (8, len(s["names"])) and s["x"].dtype == np.float64
    assert s["index"].tolist() == list(range(8))
    assert s["stable"].dtype == np.bool_
    # threads= changes nothing but the speed.
    assert robust.montecarlo("gain:1e-4", samples=8, seed=3, threads=1)["summary"] == doc


def test_montecarlo_nonlinear_equals_cli(cli):
    args = ["montecarlo", "--controller", "pid", "--mode", "nonlinear", "-n", "2", "--t-final",
            "3", "--grade", "none"]
    doc = cli.json(*args)
    r = robust.montecarlo("pid", mode="nonlinear", samples=2, t_final=3.0, grade="none",
                          threads=2)
    assert r["summary"] == doc
    assert r["samples"]["ok"].all() and r["samples"]["iae"].shape == (2,)
    with pytest.raises(ValueError) as e:
        robust.montecarlo("pid", mode="nonlinear", samples=2, grade="95")
    assert str(e.value) in cli.error("montecarlo", "--controller", "pid", "--mode", "nonlinear",
                                     "-n", "2", "--grade", "95")
    with pytest.raises(ValueError):
        robust.montecarlo("gain:1e-4", mode="sideways")
    with pytest.raises(ValueError):
        robust.montecarlo("gain:1e-4", t_final=3.0)
