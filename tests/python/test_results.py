# SPDX-License-Identifier: GPL-3.0-or-later
"""The command-level results as typed objects (analyze, reduce, mixsyn, kharitonov,
montecarlo): each typed attribute against the CLI's --json document, against certificates
computed here (numpy roots, the loop evaluated at its crossovers) and against the paper's
printed numbers (data/paper.toml, to its digits); the Mapping over the document; systems given
as objects."""

import collections.abc
import math

import numpy as np
import pytest

import hevctl
from hevctl import lti, robust
from conftest import same


def poles_of(doc_poles):
    return np.array([complex(re, im) for re, im in doc_poles])


def check_mapping(obj, doc):
    """The object reads as its document (a read-only Mapping) and equals it."""
    assert isinstance(obj, collections.abc.Mapping)
    assert obj == doc and doc == obj and not (obj != doc)
    assert len(obj) == len(doc) and list(obj) == list(doc)
    assert list(obj.keys()) == list(doc.keys()) and list(obj.values()) == list(doc.values())
    assert list(obj.items()) == list(doc.items())
    first = next(iter(doc))
    assert first in obj and obj[first] == doc[first] and obj.get(first) == doc[first]
    assert "no-such-key" not in obj and obj.get("no-such-key") is None
    assert obj.get("no-such-key", 3) == 3
    with pytest.raises(KeyError):
        obj["no-such-key"]
    with pytest.raises(TypeError):
        hash(obj)
    with pytest.raises(AttributeError):
        obj.json = {}


def test_analyze_returns_a_typed_loop_analysis(cli):
    doc = cli.json("analyze", "--plant", "paper:G_N", "--controller", "gain:1e-4")
    a = hevctl.analyze("paper:G_N", "gain:1e-4")
    assert isinstance(a, hevctl.LoopAnalysis) and a.json == doc
    check_mapping(a, doc)
    assert a["loop"]["stable"] is a.stable is True
    assert repr(a).startswith("LoopAnalysis(stable=True, gain_margin_db=29.88")
    # The typed figures are the document's numbers (null: inf or NaN).
    loop = doc["loop"]
    assert a.step_status == loop["step"]["status"] == "ok"
    assert isinstance(a.margins, lti.StabilityMargins)
    assert a.margins.gain_margin_db == loop["margins"]["gain_margin_db"]
    assert a.margins.phase_margin_deg == loop["margins"]["phase_margin_deg"]
    assert a.margins.gain_crossover == loop["margins"]["gain_crossover_rad_s"]
    assert a.margins.phase_crossover == loop["margins"]["phase_crossover_rad_s"]
    step = loop["step"]
    assert (a.rise_time_s, a.settling_time_s) == (step["rise_time_s"], step["settling_time_s"])
    assert (a.overshoot_pct, a.peak) == (step["overshoot_pct"], step["peak"])
    assert same(a.peak_time_s, step["peak_time_s"]) and a.final_value == step["final_value"]
    norms = loop["hinf_norm"]
    assert (a.s_norm, a.s_peak_rad_s) == (norms["S"], norms["S_peak_rad_s"])
    assert (a.t_norm, a.t_peak_rad_s) == (norms["T"], norms["T_peak_rad_s"])
    assert a.disk_margin["alpha"] == loop["disk_margin"]["alpha"]
    assert a.max_stable_gain == loop["max_stable_gain"]
    assert a.max_gain_multiplier == loop["max_gain_multiplier"]
    assert a.plant_dcgain == doc["plant"]["dcgain"]
    assert a.closed_loop_poles.dtype == np.complex128
    assert np.array_equal(a.closed_loop_poles, poles_of(loop["closed_loop_poles"]))
    assert np.array_equal(a.plant_poles, poles_of(doc["plant"]["poles"]))
    assert a.plant.num.tolist() == doc["plant"]["tf"]["num"]
    assert a.controller.num.tolist() == doc["controller"]["tf"]["num"]
    assert isinstance(a.loop, lti.TransferFunction)
    assert isinstance(a.closed_loop, lti.TransferFunction)

    # Certificates, computed here: the closed-loop poles are the roots of den(L) + num(L)
    # (numpy), T(0) = L(0)/(1 + L(0)) with G_N(0) = 5e7/25.4 (eq 28), |L| = 1 at the gain
    # crossover, arg L = -180 deg and |L| = 1/GM at the phase crossover, |S| = ||S|| at its peak.
    L = a.loop
    roots = np.sort_complex(np.roots(np.polyadd(L.den, L.num)))
    assert np.allclose(np.sort_complex(a.closed_loop_poles), roots, rtol=1e-9)
    k_g0 = 1e-4 * 5e7 / 25.4
    assert a.final_value == pytest.approx(k_g0 / (1 + k_g0), rel=1e-12)
    assert abs(L(1j * a.margins.gain_crossover)) == pytest.approx(1.0, rel=1e-9)
    at_wpc = L(1j * a.margins.phase_crossover)
    assert math.degrees(np.angle(at_wpc)) == pytest.approx(-180.0, abs=1e-7) or \
        math.degrees(np.angle(at_wpc)) == pytest.approx(180.0, abs=1e-7)
    assert abs(at_wpc) == pytest.approx(1 / a.margins.gain_margin, rel=1e-9)
    assert abs(1 / (1 + L(1j * a.s_peak_rad_s))) == pytest.approx(a.s_norm, rel=1e-9)
    # A static gain K under unity feedback: K P loses stability at K times the gain margin.
    assert a.max_gain_multiplier == pytest.approx(a.margins.gain_margin, rel=1e-9)
    assert a.max_stable_gain == pytest.approx(1e-4 * a.max_gain_multiplier, rel=1e-12)
    # Table 7's P row, nominal (data/paper.toml [table7.P.nominal]), to the printed digits.
    assert a.margins.gain_margin_db == pytest.approx(29.9, abs=0.05)
    assert a.margins.phase_margin_deg == pytest.approx(83.5, abs=0.05)
    assert a.rise_time_s == pytest.approx(19.4, abs=0.05)
    assert a.settling_time_s == pytest.approx(35.7, abs=0.05)


def test_analyze_takes_systems_as_objects_and_reports_an_unstable_loop():
    by_text = hevctl.analyze("paper:G_N", "paper:C_hinf", skew=1.0)
    by_object = hevctl.analyze(lti.TransferFunction("paper:G_N"),
                               lti.TransferFunction("paper:C_hinf"), skew=1.0)
    assert by_object == by_text and by_object.disk_margin["skew"] == 1.0
    assert hevctl.analyze(lti.TransferFunction("paper:G_N"), 1e-4) == hevctl.analyze(
        "paper:G_N", "gain:1e-4")
    unstable = hevctl.analyze("1/(s-2)")  # closed loop 1/(s - 1)
    assert not unstable.stable and unstable["loop"]["stable"] is False
    assert unstable.step_status == "unstable" and math.isnan(unstable.rise_time_s)
    assert unstable["loop"]["step"]["rise_time_s"] is None
    assert unstable.closed_loop_poles.tolist() == [1.0]


def test_reduce_returns_a_typed_reduction(cli):
    doc = cli.json("reduce", "--controller", "paper:C_hinf", "--method", "routh", "--order", "2")
    r = hevctl.reduce(controller="paper:C_hinf", method="routh", order=2, plant="paper:G_N")
    assert isinstance(r, hevctl.Reduction) and r.json == doc
    check_mapping(r, doc)
    assert repr(r).startswith("Reduction(method='routh', order=2, reduced='")
    assert (r.method, r.order, r.controller_order) == ("routh", 2, doc["controller"]["order"])
    assert r.reduced.num.tolist() == doc["num"] and r.reduced.den.tolist() == doc["den"]
    assert r.reduced.dcgain() == doc["dcgain"]
    assert r.controller.den.tolist() == doc["controller"]["den"]
    assert r.plant.den.tolist() == lti.TransferFunction("paper:G_N").den.tolist()
    assert r.form == "balanced" and r.balanced is None
    assert isinstance(r.realization, lti.StateSpace) and r.realization.nstates == 2
    assert r.robustly_stable == doc["kharitonov"]["robustly_stable"]
    # The two loops are LoopAnalysis objects: what analyze computes for them.
    assert isinstance(r.loop, hevctl.LoopAnalysis) and isinstance(r.full_loop, hevctl.LoopAnalysis)
    assert r.loop == hevctl.analyze("paper:G_N", r.reduced)
    assert r.full_loop == cli.json("analyze", "--plant", "paper:G_N", "--controller",
                                   "paper:C_hinf")
    closed = doc["closed_loop"]
    assert r.loop.stable == closed["stable"]
    assert r.loop.margins.gain_margin_db == closed["gain_margin_db"]
    assert r.loop.margins.phase_margin_deg == closed["phase_margin_deg"]
    assert r.full_loop.stable == doc["closed_loop_full_controller"]["stable"]
    # The Routh approximation keeps the constant terms, hence the DC gain 770.2/1.13e7 of eq
    # (56); the Appendix's C_hinf_r2 (data/paper.toml, 3 digits) is ours to its digits.
    assert r.reduced.dcgain() == pytest.approx(770.2 / 1.13e7, rel=1e-12)
    assert r.reduced.dcgain() == pytest.approx(r.controller.dcgain(), rel=1e-12)
    # Every coefficient but the s^2 one of the numerator, 2.73e6 against 2.7117e6, which the
    # Appendix inherits from its rounded rows (docs/reduction.md), to 3 digits.
    appendix = r.paper_reduced
    assert appendix.num.tolist() == [2.73e6, 1.53e6, 770.2] == doc["paper"]["num"]
    assert r.reduced.den == pytest.approx(appendix.den, rel=5e-3)
    assert r.reduced.num[1:] == pytest.approx(appendix.num[1:], rel=5e-3)
    assert r.reduced.num[0] == pytest.approx(2.7117e6, rel=5e-5)


def test_reduce_balanced_with_objects_and_errors(cli):
    doc = cli.json("reduce", "--controller", "paper:C_hinf", "--method", "balanced", "--order",
                   "2")
    c = lti.TransferFunction("paper:C_hinf")
    b = hevctl.reduce(c, method="balanced", order=2, plant=lti.TransferFunction("paper:G_N"))
    assert b.json["controller"]["spec"] == str(c)  # labelled by its text
    assert b.json["plant"] == str(lti.TransferFunction("paper:G_N"))
    assert dict(b.json, controller=doc["controller"], plant=doc["plant"]) == doc
    assert b.form == "as-synthesized" and b.paper_reduced is None
    assert isinstance(b.balanced, lti.BalancedTruncation)
    hsv = b.balanced.hankel_singular_values
    assert hsv.tolist() == doc["hankel_singular_values"]
    # Balanced truncation's bound (Glover 1984): ||C - C_r||inf <= 2 (sum of the discarded
    # Hankel singular values), and the bound is that sum.
    assert b.balanced.error_bound == pytest.approx(2 * hsv[2:].sum(), rel=1e-12)
    error, _ = lti.hinf_norm(c - b.reduced)
    assert error <= b.balanced.error_bound * (1 + 1e-6)
    with pytest.raises(ValueError) as e:
        hevctl.reduce(method="nope", order=2)
    assert str(e.value) in cli.error("reduce", "--method", "nope", "--order", "2")
    with pytest.raises(ValueError, match="reduction order 7"):
        hevctl.reduce(order=7)
    with pytest.raises(ValueError, match="static gain"):
        hevctl.reduce("gain:2", order=0)


def test_mixsyn_result_reads_as_its_document(cli):
    doc = {k: v for k, v in cli.json("hinf").items() if k not in ("elapsed_s",
                                                                    "certify_elapsed_s")}
    r = robust.mixsyn(lti.TransferFunction("paper:G_N"))
    r.json["problem"]["plant"] = doc["problem"]["plant"]  # the object is labelled by its text
    check_mapping(r, doc)
    assert repr(r) == f"MixsynResult(status='ok', gamma={r.gamma!r}, order={r.K.nstates}, " \
                      "bound_holds=True)"
    assert r.bound_holds and r["gamma"] == r.gamma
    # The loop of K with G_N, all in the left half-plane as the certificate says: each pole a
    # zero of 1 + K G_N, or a pole of G_N that K cancels (mixed sensitivity cancels the stable
    # plant poles: the slow -5.0e-4 and the three of eq 28's throttle and motor).
    g = lti.TransferFunction("paper:G_N")
    poles = r.closed_loop_poles
    assert poles.dtype == np.complex128 and poles.shape == (r.K.nstates + 5,)
    assert max(poles.real) < 0 and r.certificate["closed_loop_stable"]
    for p in poles:
        cancelled = min(abs(p - q) / abs(q) for q in g.poles()) < 1e-4
        assert cancelled or abs(1 + r.K(p)[0, 0] * g(p)) < 1e-6, p
    with pytest.raises(hevctl.NumericalError) as e:
        robust.mixsyn(method="bisection", gamma_max=1e-3)
    assert e.value.result.closed_loop_poles.shape == (0,) and not e.value.result.bound_holds


def kharitonov_polynomials_of(lower, upper):
    """Eq (58), built here: p_k(s) = sum a_i s^i with a_i from the lower or upper bound by the
    four patterns (l, l, u, u), (u, u, l, l), (l, u, u, l), (u, l, l, u) of a_0, a_1, ... ."""
    lo, hi = lower[::-1], upper[::-1]  # a_0 first
    patterns = ("lluu", "uull", "luul", "ullu")
    return [[(lo if p[i % 4] == "l" else hi)[i] for i in range(len(lo))][::-1] for p in patterns]


def test_kharitonov_returns_a_typed_result(cli):
    doc = cli.json("kharitonov", "--case", "paper:2", expect=(0, 1))
    k = robust.kharitonov(case="paper:2")
    assert isinstance(k, robust.KharitonovResult) and k.json == doc
    check_mapping(k, doc)
    assert repr(k) == "KharitonovResult(source='paper:2', robustly_stable=True, failing='')"
    assert k.robustly_stable == doc["robustly_stable"] and k.failing == ""
    assert (k.source, k.equation, k.gain) == ("paper:2", doc["equation"], doc["gain"])
    assert k.controller is None and k.vertices_stable is None and k.segments_stable is None
    assert k.max_gain is None
    lower, upper = k.interval
    assert (lower, upper) == (doc["interval"]["lower"], doc["interval"]["upper"])
    assert k.hurwitz == [doc["hurwitz"][p] for p in ("p1", "p2", "p3", "p4")]
    assert k.lambda_margin == doc["lambda"]["corrected"]["margin"]
    assert k.lambda_margin_printed == doc["lambda"]["printed"]["margin"]
    # The paper's Sec. 5.3 case 2 (data/paper.toml): eq (65)'s bounds, eq (66)'s polynomials,
    # the lambda margin 0.139 printed after eq (66) (3 digits), C = 1e-4.
    assert lower == [1.0, 655.0, 1.19e4, 3.9e4, 1.56e4, 1705.5]
    assert upper == [1.0, 764.0, 2.2e4, 9.1e4, 2.5e5, 18900.0]
    assert [p.tolist() for p in k.polynomials] == [
        [1.0, 655.0, 2.2e4, 9.1e4, 1.56e4, 1705.5], [1.0, 764.0, 2.2e4, 3.9e4, 1.56e4, 18900.0],
        [1.0, 655.0, 1.19e4, 9.1e4, 2.5e5, 1705.5], [1.0, 764.0, 1.19e4, 3.9e4, 2.5e5, 18900.0]]
    # The paper subtracts its rounded lambdas (0.71 - 0.571 = 0.139); from the unrounded ones
    # the margin is 0.1384 (docs/kharitonov.md), within one unit of the printed digit.
    assert k.lambda_margin_printed == pytest.approx(0.139, abs=1e-3)
    assert doc["lambda"]["printed"]["q2"] - doc["lambda"]["printed"]["r4"] == pytest.approx(
        k.lambda_margin_printed, rel=1e-12)
    assert (k.equation, k.gain) == ("65", 1e-4)
    # Built here from the bounds (eq 58), and Hurwitz by numpy's roots.
    built = kharitonov_polynomials_of(lower, upper)
    assert sorted(p.tolist() for p in k.polynomials) == sorted(built)
    assert k.hurwitz == [bool(max(np.roots(p).real) < 0) for p in k.polynomials]


def test_kharitonov_plants_and_controllers_as_objects(cli):
    doc = cli.json("kharitonov", "--plant", "paper:G_interval", "--controller", "paper:C_hinf",
                   expect=(0, 1))
    k = robust.kharitonov(plant="paper:G_interval",
                          controller=lti.TransferFunction("paper:C_hinf"))
    assert (k.vertices_stable, k.segments_stable) == (doc["vertices_stable"],
                                                      doc["segments_stable"])
    assert k.robustly_stable == doc["robustly_stable"] and k.polynomials is None
    assert k.interval is None and k.hurwitz is None and k.lambda_margin is None
    assert k.controller.den.tolist() == doc["controller"]["den"]
    g = robust.IntervalPlant([4e7], [6e7], [1, 600, 1.9e4, 6e4, 5e4, 20],
                             [1, 700, 2e4, 6.2e4, 5.2e4, 30])
    by_object = robust.kharitonov(plant=g, controller=lti.TransferFunction(1e-4))
    assert by_object.robustly_stable == g.is_robustly_stable(lti.TransferFunction(1e-4))
    assert by_object["source"] == "plant"
    gain = robust.kharitonov(plant="paper:G_interval", max_gain=True)
    gain_doc = cli.json("kharitonov", "--plant", "paper:G_interval", "--max-gain", expect=(0, 1))
    assert gain.max_gain["gain"] == gain_doc["max_robust_gain"]
    assert gain.max_gain["status"] == "ok" and gain.max_gain["methods_agree"]
    assert gain.failing == "p1, p2, p3, p4" and not gain.robustly_stable


def test_montecarlo_lti_typed_statistics(cli):
    doc = cli.json("montecarlo", "--controller", "gain:1e-4", "-n", "8", "--seed", "3")
    r = robust.montecarlo("gain:1e-4", samples=8, seed=3, threads=2)
    assert isinstance(r, robust.LtiMonteCarloResult) and r.json == doc
    check_mapping(r, {"summary": doc, "samples": r.samples})
    assert r.samples is r["samples"]
    assert repr(r).startswith("LtiMonteCarloResult(samples=8, stable_count=8, ")
    assert (r.stable_count, r.stable_fraction) == (doc["stable_count"], doc["stable_fraction"])
    assert r.worst_index == doc["worst"]["index"]
    assert r.nominal == {k: v for k, v in doc["nominal"].items() if k in r.nominal}
    stable = r.samples["stable"]
    for name in ("overshoot_pct", "rise_time_s", "settling_time_s", "gain_margin_db",
                 "phase_margin_deg", "spectral_abscissa"):
        st, expected = getattr(r, name), doc["stats"][name]
        assert isinstance(st, robust.Statistics)
        for field in ("count", "non_finite", "min", "max", "mean", "median", "p05", "p95"):
            assert same(getattr(st, field), expected[field]), (name, field)
        # Against the sample columns, by numpy (linear percentiles, Hyndman-Fan type 7).
        column = r.samples[name] if name == "spectral_abscissa" else r.samples[name][stable]
        column = column[np.isfinite(column)]
        assert st.count == column.size
        assert (st.min, st.max) == (column.min(), column.max())
        assert st.median == pytest.approx(np.median(column), rel=1e-12)
        assert st.p05 == pytest.approx(np.percentile(column, 5), rel=1e-12)
        assert st.p95 == pytest.approx(np.percentile(column, 95), rel=1e-12)
        assert st.mean == pytest.approx(column.mean(), rel=1e-12)
    assert repr(r.gain_margin_db).startswith("Statistics(count=8, min=")
    assert r.worst_index == int(np.argmax(r.samples["spectral_abscissa"]))
    # The controller as an object: the same run, labelled by its text.
    by_object = robust.montecarlo(lti.TransferFunction(1e-4), samples=8, seed=3, threads=2)
    assert by_object.json["controller"] == str(lti.TransferFunction(1e-4))
    assert dict(by_object.json, controller="gain:1e-4") == doc


def test_montecarlo_nonlinear_typed_statistics(cli):
    # Three samples of seed 2 on a 5-degree grade, Latin hypercube.
    doc = cli.json("montecarlo", "--controller", "pid", "--mode", "nonlinear", "-n", "3",
                   "--seed", "2", "--sampling", "lhs", "--t-final", "4", "--grade", "const:5")
    r = robust.montecarlo("pid", mode="nonlinear", samples=3, seed=2, sampling="lhs",
                          t_final=4.0, grade="const:5", threads=2)
    assert isinstance(r, robust.NonlinearMonteCarloResult) and r.json == doc
    check_mapping(r, {"summary": doc, "samples": r.samples})
    assert repr(r).startswith("NonlinearMonteCarloResult(samples=3, ok_count=3, ")
    assert (r.ok_count, r.ok_fraction) == (doc["ok_count"], doc["ok_fraction"])
    assert r.worst_index == doc["worst"]["index"]
    assert r.nominal["status"] == doc["nominal"]["status"] and r.nominal["ok"]
    assert (r.nominal["iae"], r.nominal["ise"]) == (doc["nominal"]["iae"], doc["nominal"]["ise"])
    for name, key in (("iae", "iae"), ("ise", "ise"), ("rmsse", "rmsse_mps"), ("dr", "dr_pct"),
                      ("ascr", "ascr_pct"), ("trace_violations", "trace_violations")):
        st = getattr(r, name)
        for field in ("count", "non_finite", "min", "max", "median"):
            assert same(getattr(st, field), doc["stats"][key][field]), (name, field)
    assert r.iae.max == r.samples["iae"].max() and r.ise.min == r.samples["ise"].min()
    # A TransferFunction controller runs in the nonlinear loop as it is.
    c = lti.TransferFunction("paper:C_hinf")
    by_object = robust.montecarlo(c, mode="nonlinear", samples=2, t_final=3.0, grade="none")
    by_text = robust.montecarlo("paper:C_hinf", mode="nonlinear", samples=2, t_final=3.0,
                                grade="none")
    assert by_object.json["controller"] == str(c)
    assert by_object.iae.max == pytest.approx(by_text.iae.max, rel=1e-6, abs=1e-12)
    assert by_object.ok_count == by_text.ok_count == 2


def test_reprs_name_the_headline_figures():
    run = hevctl.simulate(controller="paper:C_hinf", grade="none", t_final=2.0)
    assert repr(run) == (f"Simulation(status='ok', controller='paper:C_hinf', iae={run.iae!r}, "
                         f"samples={len(run)})")
    m = lti.stability_margins(lti.TransferFunction("paper:G_N") * 1e-4)
    assert repr(m).startswith(f"StabilityMargins(gain_margin={m.gain_margin!r}, ")
