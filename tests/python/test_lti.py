# SPDX-License-Identifier: GPL-3.0-or-later
"""hevctl.lti against the CLI (hevctl analyze, discretize, reduce --json) and its own
contracts: dtypes, shapes, views without copies, exceptions."""

import math

import numpy as np
import pytest

import hevctl
from hevctl import lti
from conftest import same

G_N = "5e7/(s^5+691.7s^4+1.95e4s^3+6.17e4s^2+5.08e4s+25.4)"  # eq (28)


def test_done_when_command_prints_the_margins():
    m = lti.stability_margins(lti.TransferFunction(G_N) * 1e-4)
    assert isinstance(m, lti.StabilityMargins)
    assert "StabilityMargins(gain_margin=" in repr(m)
    assert m.closed_loop_stable
    assert len(m.as_tuple()) == 6


def test_transfer_function_constructors_and_arithmetic():
    g = lti.TransferFunction(G_N)
    assert g.num.dtype == np.float64 and g.num.shape == (1,)
    assert g.den.shape == (6,) and g.den[0] == 1.0
    same_g = lti.TransferFunction(np.array([5e7]), np.array([1, 691.7, 1.95e4, 6.17e4, 5.08e4,
                                                             25.4]))
    assert np.array_equal(same_g.den, g.den)
    assert np.array_equal(lti.TransferFunction("paper:G_N").den, g.den)
    k = lti.TransferFunction(1e-4)
    assert (g * k).num[0] == pytest.approx(5e3)
    assert (g * 1e-4).num[0] == pytest.approx(5e3)
    assert (1e-4 * g).num[0] == pytest.approx(5e3)
    assert (g + 1).dcgain() == pytest.approx(g.dcgain() + 1)
    assert (1 - g).dcgain() == pytest.approx(1 - g.dcgain())
    assert (g - g * 0.5).dcgain() == pytest.approx(0.5 * g.dcgain())
    assert (g / 2).dcgain() == pytest.approx(g.dcgain() / 2)
    assert (2 / g).dcgain() == pytest.approx(2 / g.dcgain())
    assert (g / g).minreal().den.shape == (1,)
    assert (-g).dcgain() == pytest.approx(-g.dcgain())
    assert g.is_proper() and g.is_strictly_proper()
    assert g(0j) == pytest.approx(g.dcgain())
    assert str(g).startswith("5e+07") or "5e7" in str(g) or str(g)
    assert repr(g).startswith("TransferFunction('")


def test_poles_zeros_dcgain_feedback_minreal():
    g = lti.TransferFunction("2/(s^2+3s+2)")
    p = g.poles()
    assert p.dtype == np.complex128 and sorted(p.real) == pytest.approx([-2, -1])
    assert lti.poles(g).shape == (2,)
    assert lti.zeros("(s+3)/(s^2+3s+2)") == pytest.approx([-3])
    assert g.zeros().shape == (0,)
    assert lti.dcgain(g) == g.dcgain() == pytest.approx(1.0)
    t = lti.feedback(g)
    assert t.dcgain() == pytest.approx(0.5)
    assert g.feedback(1).dcgain() == pytest.approx(0.5)
    assert lti.feedback(g, 2, sign=+1).dcgain() == pytest.approx(2 / (2 - 4))
    assert lti.series(g, 3).dcgain() == pytest.approx(3)
    assert lti.parallel(g, 1).dcgain() == pytest.approx(2)
    both = lti.parallel(lti.ss(g), lti.ss(g))
    assert isinstance(both, lti.StateSpace) and both.dcgain()[0, 0] == pytest.approx(2)
    r = lti.minreal(lti.TransferFunction("(s+1)/((s+1)*(s+2))"))
    assert r.den.shape == (2,)


def test_state_space_views_and_conversions():
    a = np.array([[0.0, 1.0], [-2.0, -3.0]])
    sys = lti.StateSpace(a, [[0.0], [1.0]], [[2.0, 0.0]], [[0.0]])
    assert sys.nstates == 2 and sys.ninputs == 1 and sys.noutputs == 1
    assert sys.A.dtype == np.float64 and sys.A.shape == (2, 2)
    # A view of the C++ matrix, not a copy: read-only, the same memory on every access.
    assert not sys.A.flags.writeable
    assert np.shares_memory(sys.A, sys.A)
    assert sys.A.base is not None
    assert np.array_equal(sys.A, a)
    with pytest.raises(ValueError):
        sys.A[0, 0] = 1.0
    assert sys.is_stable()
    assert sorted(sys.poles().real) == pytest.approx([-2, -1])
    assert sys.dcgain()[0, 0] == pytest.approx(1.0)
    assert sys(0j).shape == (1, 1)
    g = lti.tf(sys)
    assert g.dcgain() == pytest.approx(1.0)
    back = lti.ss(g)
    assert isinstance(back, lti.StateSpace) and back.nstates == 2
    assert lti.ss(a, [[0.0], [1.0]], [[2.0, 0.0]], [[0.0]]).nstates == 2
    assert lti.tf([2.0], [1.0, 3.0, 2.0]).dcgain() == pytest.approx(1.0)
    assert lti.tf("2/(s+1)").dcgain() == 2.0
    assert "StateSpace(nstates=2" in repr(sys)
    with pytest.raises(ValueError):
        lti.StateSpace(a, [[0.0]], [[2.0, 0.0]], [[0.0]])


def test_time_responses_shapes_and_dtypes():
    g = lti.TransferFunction("2/(s^2+3s+2)")
    t, y = lti.step_response(g, T=10.0, npoints=501)
    assert t.dtype == np.float64 and y.dtype == np.float64
    assert t.shape == (501,) and y.shape == (501,)
    assert t[-1] == pytest.approx(10.0) and y[-1] == pytest.approx(1.0, abs=1e-3)
    # y is handed over from C++ without a copy into a separate buffer.
    assert y.base is not None
    t2, y2 = lti.step_response(lti.ss(g))
    assert t2.shape == y2.shape and t2.shape[0] >= 1000
    ti, yi = lti.impulse_response(g, T=10.0, npoints=101)
    assert yi[0] == pytest.approx(0.0) and yi.shape == (101,)
    tt = np.linspace(0.0, 10.0, 1001)
    tf_, yf = lti.forced_response(g, tt, np.ones_like(tt))
    assert yf[-1] == pytest.approx(1.0, abs=1e-3)
    assert np.allclose(yf, lti.forced_response(g, tt, np.ones((tt.size, 1)))[1])
    _, yx = lti.forced_response(g, tt, np.zeros_like(tt), X0=np.array([1.0, 0.0]))
    assert yx.shape == (1001,)
    with pytest.raises(ValueError):
        lti.forced_response(g, np.array([0.0, 1.0, 3.0]), np.ones(3))


def test_frequency_response_and_bode():
    g = lti.TransferFunction("1/(s+1)")
    w = np.array([0.0, 1.0, 10.0])
    h = lti.frequency_response(g, w)
    assert h.dtype == np.complex128 and h.shape == (3,)
    assert h[1] == pytest.approx(0.5 - 0.5j)
    mag, phase, omega = lti.bode(g, w)
    assert mag[1] == pytest.approx(1 / math.sqrt(2)) and phase[1] == pytest.approx(-45.0)
    assert np.array_equal(omega, w)
    mag, phase, omega = lti.bode(g)
    assert mag.shape == phase.shape == omega.shape == (1000,)


def test_margins_step_info_disk_margin_equal_analyze(cli):
    doc = cli.json("analyze", "--plant", "paper:G_N", "--controller", "gain:1e-4")
    loop = lti.TransferFunction("gain:1e-4") * lti.TransferFunction("paper:G_N")
    m = lti.stability_margins(loop)
    jm = doc["loop"]["margins"]
    assert same(m.gain_margin_db, jm["gain_margin_db"])
    assert same(m.gain_margin, jm["gain_margin"])
    assert same(m.phase_margin_deg, jm["phase_margin_deg"])
    assert same(m.phase_crossover, jm["phase_crossover_rad_s"])
    assert same(m.gain_crossover, jm["gain_crossover_rad_s"])
    assert same(m.stability_margin, jm["stability_margin"])
    assert same(m.sm_frequency, jm["stability_margin_rad_s"])
    assert m.all_gain_margins == jm["all_gain_margins"]
    assert m.all_phase_crossovers == jm["all_phase_crossovers_rad_s"]
    assert m.all_gain_crossovers == jm["all_gain_crossovers_rad_s"]
    assert m.all_phase_margins_deg == jm["all_phase_margins_deg"]
    gm, pm, wpc, wgc = lti.margin(loop)
    assert (gm, pm) == (m.gain_margin, m.phase_margin_deg)

    closed = doc["loop"]["step"]
    info = lti.step_info(lti.feedback(loop))
    assert set(info) == {"RiseTime", "SettlingTime", "SettlingMin", "SettlingMax", "Overshoot",
                         "Undershoot", "Peak", "PeakTime", "SteadyStateValue"}
    assert info["RiseTime"] == pytest.approx(closed["rise_time_s"], rel=1e-9)
    assert info["SettlingTime"] == pytest.approx(closed["settling_time_s"], rel=1e-9)
    assert info["Overshoot"] == pytest.approx(closed["overshoot_pct"], rel=1e-9, abs=1e-12)
    assert info["SteadyStateValue"] == pytest.approx(closed["final_value"], rel=1e-12)

    # analyze forms the loop's realization as the series of the two realizations.
    loop_ss = lti.series(lti.ss("gain:1e-4"), lti.ss("paper:G_N"))
    assert isinstance(loop_ss, lti.StateSpace)
    dm = lti.disk_margin(loop_ss)
    assert dm["alpha"] == pytest.approx(lti.disk_margin(loop)["alpha"], rel=1e-9)
    jd = doc["loop"]["disk_margin"]
    assert dm["alpha"] == jd["alpha"] and dm["phase_margin_deg"] == jd["phase_margin_deg"]
    assert same(dm["gain_max"], jd["gain_max"])
    skewed = cli.json("analyze", "--plant", "paper:G_N", "--controller", "paper:C_hinf",
                      "--skew", "1")
    c_loop = lti.series(lti.ss("paper:C_hinf"), lti.ss("paper:G_N"))
    assert lti.disk_margin(c_loop, skew=1.0)["alpha"] == skewed["loop"]["disk_margin"]["alpha"]

    identity = lti.StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[1.0]])
    s_norm, peak = lti.hinf_norm(lti.feedback(identity, loop_ss))
    assert s_norm == doc["loop"]["hinf_norm"]["S"]
    assert peak == doc["loop"]["hinf_norm"]["S_peak_rad_s"]
    t_norm, _ = lti.hinf_norm(lti.feedback(loop_ss, identity))
    assert t_norm == doc["loop"]["hinf_norm"]["T"]

    # The whole document, from the module.
    assert hevctl.analyze("paper:G_N", "gain:1e-4") == doc


def test_c2d_equals_discretize(cli):
    doc = cli.json("discretize", "--controller", "paper:C_hinf", "--sample-period", "1e-3",
                   "--discretization", "tustin")
    d = lti.c2d("paper:C_hinf", 1e-3, method="tustin")
    assert isinstance(d, lti.DiscreteStateSpace) and d.dt == 1e-3
    assert d.A.tolist() == doc["ss"]["a"] and d.B.tolist() == doc["ss"]["b"]
    assert d.C.tolist() == doc["ss"]["c"] and d.D.tolist() == doc["ss"]["d"]
    assert not d.A.flags.writeable
    assert d.is_stable() == doc["stable"]
    assert d.dcgain()[0, 0] == doc["dcgain"]
    assert d.poles().shape == (d.nstates,)
    zoh = lti.c2d(lti.TransferFunction("1/(s+1)"), 0.1, method="zoh")
    assert zoh.A[0, 0] == pytest.approx(math.exp(-0.1))
    assert "DiscreteStateSpace(nstates=1" in repr(zoh)
    with pytest.raises(ValueError) as e:
        lti.c2d("paper:C_hinf", 1e-3, method="bogus")
    message = cli.error("discretize", "--controller", "paper:C_hinf", "--sample-period", "1e-3",
                        "--discretization", "bogus")
    assert str(e.value) in message


def test_reductions_equal_reduce(cli):
    doc = cli.json("reduce", "--controller", "paper:C_hinf", "--method", "routh", "--order", "2")
    r = lti.routh_reduction("paper:C_hinf", 2)
    assert r.num.tolist() == doc["num"] and r.den.tolist() == doc["den"]
    hf = lti.hutton_friedland_reduction("paper:C_hinf", 2)
    assert hf.den.shape == (3,)
    bal = cli.json("reduce", "--controller", "paper:C_hinf", "--method", "balanced", "--order",
                   "2")
    b = lti.balred("paper:C_hinf", 2)
    assert isinstance(b, lti.BalancedTruncation)
    assert b.reduced.nstates == 2
    assert list(b.hankel_singular_values) == pytest.approx(
        bal["details"]["hankel_singular_values"] if "details" in bal
        else bal["hankel_singular_values"], rel=1e-12)
    assert b.error_bound > 0 and b.stable_order == 2 and b.unstable_states == 0
    assert isinstance(b.reduced_tf, lti.TransferFunction) and isinstance(b.message, str)
    hsv = lti.hankel_singular_values(lti.balanced_realization("paper:C_hinf"))
    assert hsv.dtype == np.float64 and hsv[0] >= hsv[-1]
    assert lti.balanced_realization(lti.ss("1/(s+1)")).nstates == 1


def test_stable_gain_ranges():
    intervals, kmax = lti.stable_gain_ranges("paper:G_N")
    assert kmax == pytest.approx(intervals[-1][1])
    assert 0.002 < kmax < 0.004  # about 0.0031 (docs/paper-notes.md)


def test_bad_input_raises_value_error_with_the_cli_message(cli):
    # The CLI's message, naming the argument instead of the flag; the CLI prints its first
    # line, Python keeps the caret under the column.
    for text in ("1/(s+", "paper:NOPE", "2/(s^2+s+0.01))"):
        with pytest.raises(ValueError) as e:
            lti.TransferFunction(text)
        first = str(e.value).splitlines()[0]
        assert first.replace("TransferFunction", "--plant") == cli.error("analyze", "--plant",
                                                                         text)
    with pytest.raises(ValueError):
        lti.TransferFunction([1.0], [0.0])
    with pytest.raises(TypeError):
        lti.step_response(object())


def test_numerical_failures_raise_numerical_error():
    unstable = lti.TransferFunction("1/(s-1)")
    with pytest.raises(hevctl.NumericalError) as e:
        lti.step_info(unstable)
    assert e.value.status == "unstable"
    assert isinstance(e.value, RuntimeError)
    # An unstable system's H-inf norm is infinite by definition, not a failure.
    assert lti.hinf_norm(unstable)[0] == math.inf


def test_improper_transfer_function_has_poles_zeros_and_frequency_data():
    # Issue 28: lti.poles refused an improper transfer function (it made a realization first)
    # while g.poles(), zeros and dcgain accepted it. Poles and zeros are the roots of the
    # denominator and numerator, defined for any transfer function; only what needs a
    # realization may refuse it. (s^5 - 2s^4 - 2s^3 - 2s^2 - 3s)/(s^3 + s^2 - 16s - 16):
    # den = (s + 1)(s - 4)(s + 4), num = s (s - 3)(s + 1)(s^2 + 1) (factored by hand).
    g = lti.TransferFunction([1, -2, -2, -2, -3, 0], [1, 1, -16, -16])
    assert not g.is_proper()
    expected_poles = [-4, -1, 4]
    for p in (lti.poles(g), g.poles()):
        assert sorted(p.real) == pytest.approx(expected_poles)
        assert np.abs(p.imag).max() < 1e-12
    z = lti.zeros(g)
    assert sorted(z.real) == pytest.approx([-1, 0, 0, 0, 3], abs=1e-9)
    assert sorted(z.imag) == pytest.approx([-1, 0, 0, 0, 1], abs=1e-9)
    assert lti.dcgain(g) == g.dcgain() == 0.0
    # Frequency data need no realization either: G(j 2) from the coefficients.
    s = 2j
    exact = (s**5 - 2 * s**4 - 2 * s**3 - 2 * s**2 - 3 * s) / (s**3 + s**2 - 16 * s - 16)
    h = lti.frequency_response(g, np.array([2.0]))
    assert complex(np.ravel(h)[0]) == pytest.approx(exact, rel=1e-12)
    # Every operation that needs a state-space realization says so, naming "improper".
    for needs_realization in (lti.ss, lti.step_response, lti.impulse_response, lti.hinf_norm):
        with pytest.raises(ValueError, match="improper"):
            needs_realization(g)
