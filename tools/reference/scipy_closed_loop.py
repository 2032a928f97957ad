#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""scipy_closed_loop.py -- an independent Python/scipy reference for hevctl's nonlinear cascade.

The scenario is hevctl's *continuous realization* of the paper's Fig. 3 loop:

    hevctl simulate --controller pid --params nominal --grade const:10 \
                    --realization continuous --rtol 1e-6 --json

i.e. sim::simulate in the continuous realization with the outer PID (Kp 9, Ki 0.1, Kd 0.3,
N = 10, theta_ref in [0, pi/2], clamping) and the inner throttle PI (lambda tuning, +/-12 V,
back-calculation with Tt = Ti) integrated together with the plant, the paper's drive profile,
a constant 10 deg grade, nominal Table 1 parameters, and a steady start at the trim point.

The equations are transcribed by hand from the C++ sources named in each comment; no hevctl
code is called or imported. The model uses the standard library's math (scalar floats) and
numpy only where solve_ivp hands arrays over. Not run in CI: run it by hand when the model,
the controllers or the scenario change, and commit the JSON with the script:

    tools/setup-deps.sh --reference                 # python3-scipy, python3-numpy, ...
    /usr/bin/python3 tools/reference/scipy_closed_loop.py

It writes tools/reference/scipy_closed_loop.json next to itself, atomically (a temporary file,
then a rename). The fields are described in tools/reference/README.md.

What it computes:
  1. solve_ivp(method="LSODA", rtol=1e-6, atol=1e-9): the baseline of issue 3 ("at least 100x
     faster than a plain Python/scipy solve_ivp LSODA implementation of the same equations").
     The integration only (the loop over the profile's segments) is timed: median of 5 runs,
     time.perf_counter.
  2. a tight run, Radau at rtol 1e-10 (atol 1e-12), whose IAE/ISE are the reference values the
     C++ test src/hevctl/sim/test/scipy_reference_test.cc compares with; LSODA at the same
     tolerances is run as a cross-check of the tight values.

As hevctl does (continuous_loop.cc, the continuous realization), the integration is split at the
reference profile's breakpoints (6, 8, 12, 14 s), where dr/dt jumps, and each segment starts a
fresh solve_ivp (a restart, as hevctl's integrator.restart()). hevctl additionally stops (without
restarting) every 10 ms to log; this script does not log, so it has no such stops.
"""

import json
import math
import os
import statistics
import sys
import tempfile
import time
import tomllib
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import scipy
from scipy.integrate import solve_ivp

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
OUT = HERE / "scipy_closed_loop.json"

# ---------------------------------------------------------------------------------------------
# Parameters. Table 1 nominal values as data/paper.toml [table1.*].nominal stores them (SI
# units, r_tire in m); checked against that file at start-up (check_against_paper_toml).
# ---------------------------------------------------------------------------------------------
R_A = 2.0          # ohm
L_A = 0.003        # H
K_B = 0.11         # V s/rad
N_GEAR = 4.0       # 1
K_T = 0.1          # N m/A
K_SP = 0.4         # N m/rad
R_AF = 0.002       # m
THETA_0 = math.pi / 2.0  # rad (printed "pi/2")
R_P = 0.0015       # m
B_M = 0.03         # N m s/rad
B_T = 0.002        # N m s/rad
J_M = 0.001        # kg m^2
J_G = 0.005        # kg m^2
MASS = 1000.0      # kg
ALPHA = 0.48       # N/(m/s)^2
GAMMA = 12500.0    # N/sqrt(rad)
F_I = 6400.0       # N
TAU_E = 0.5        # s
B_W = 0.035        # N s
R_TIRE = 0.07      # m
MU = 0.011         # 1
G = 9.8            # m/s^2

# Eq (6), plant/parameters.h Parameters::J(), ::B(): J = N^2 J_m + J_g = 0.021 kg m^2,
# B = N^2 B_m + B_t = 0.482 N m s/rad (the derived values; ThrottleOptions::lumped is unset).
J = N_GEAR**2 * J_M + J_G
B = N_GEAR**2 * B_M + B_T

# ThrottleOptions defaults (plant/throttle_model.h): sine-ratio manifold model with P_atm =
# 101325 Pa and idle ratio r0 = 0.3; stops with stiffness 1e4 N m/rad and damping ratio 1.
P_ATM = 101325.0
IDLE_RATIO = 0.3
STOP_K = 1.0e4
STOP_C = 2.0 * 1.0 * math.sqrt(STOP_K * J)  # c = 2 zeta sqrt(k J) (throttle_model.cc)
AIRFLOW_GAIN = R_AF * math.pi * R_P * R_P * P_ATM * (1.0 - IDLE_RATIO)  # N m
OPEN_ANGLE = math.pi / 2.0  # ThrottleModel::kOpenAngle; the closed stop is at 0

# VehicleOptions defaults (plant/vehicle_model.h): engine map idle-as-braking, smooth rolling
# resistance, fade s(V) = tanh(V/v_eps)^3 with v_eps = 0.25 m/s.
V_EPS = 0.25
DAMP = B_W / R_TIRE  # eq (25): F_damp = b_w V / r_tire

# ---------------------------------------------------------------------------------------------
# Controllers.
# Outer PID: control/tuning.cc paper_pid_parameters(): Kp 9, Ki 0.1, Kd 0.3 (data/paper.toml
# [pid]), limits [0, pi/2], N = 10 so Tf = Kd/(Kp N) = 1/300 s (pid.cc
# effective_filter_time_constant), derivative on error, clamping anti-windup.
# ---------------------------------------------------------------------------------------------
OUTER_KP, OUTER_KI, OUTER_KD = 9.0, 0.1, 0.3
OUTER_TF = OUTER_KD / (OUTER_KP * 10.0)
OUTER_LO, OUTER_HI = 0.0, math.pi / 2.0

# Inner PI: control::tune_throttle_pi(nominal) (lambda rule, PM 70 deg), as printed by
# `hevctl simulate ... --json` under "assumptions.inner_pi" (full double precision).
# pi_parameters() gives it limits [-12, 12] V (kAutomotiveSupplyVoltage) and back-calculation
# with Tt = Ti = Kp/Ki, never below h = 1e-3 s (pid.cc effective_tracking_time_constant).
INNER_KP = 25.713541650923204
INNER_KI = 38.162743750274885
INNER_LIMIT = 12.0
INNER_TT = max(INNER_KP / INNER_KI, 1e-3)

# ---------------------------------------------------------------------------------------------
# Scenario: sim/profiles.cc paper_drive_profile() knots; constant 10 deg grade
# (GradeProfile::constant_deg, deg / (180/pi)); t_final 20 s (cli/simulate.cc defaults).
# ---------------------------------------------------------------------------------------------
KNOTS_T = (0.0, 6.0, 8.0, 12.0, 14.0, 20.0)
KNOTS_V = (20.0, 20.0, 32.0, 32.0, 24.0, 24.0)
BREAKPOINTS = (6.0, 8.0, 12.0, 14.0)  # where dr/dt jumps (PiecewiseLinear::kinks)
T_FINAL = 20.0
BETA = 10.0 / (180.0 / math.pi)
SIN_B, COS_B = math.sin(BETA), math.cos(BETA)

# CVODE's absolute tolerance in hevctl: CvodeOptions::atol = 1e-9 for every component
# (sim/ode/ode.h); neither the closed loop nor the CLI sets atol_per_state.
ATOL = 1e-9
RTOL = 1e-6
TIGHT_RTOL = 1e-10
TIGHT_ATOL = 1e-12


def check_against_paper_toml():
    """Fails loudly if data/paper.toml no longer holds the nominal values used above."""
    path = REPO / "data" / "paper.toml"
    with open(path, "rb") as f:
        table1 = tomllib.load(f)["table1"]
    ours = {"R_a": R_A, "L_a": L_A, "K_b": K_B, "N": N_GEAR, "K_t": K_T, "K_sp": K_SP,
            "R_af": R_AF, "theta_0": THETA_0, "R_p": R_P, "B_m": B_M, "B_t": B_T, "J_m": J_M,
            "J_g": J_G, "m": MASS, "alpha": ALPHA, "gamma": GAMMA, "F_i": F_I, "tau_e": TAU_E,
            "b_w": B_W, "r_tire": R_TIRE, "mu": MU, "g": G}
    for name, value in ours.items():
        if table1[name]["nominal"] != value:
            sys.exit(f"{path}: table1.{name}.nominal = {table1[name]['nominal']}, "
                     f"this script uses {value}; update the script")


def fade(v):
    """s(V) = tanh(V/v_eps)^3 (VehicleModel::fade)."""
    t = math.tanh(v / V_EPS)
    return t * t * t


def trim(speed, beta):
    """plant/trim.cc trim(): the steady state at (V*, beta) in closed form.

    F* = resistance(V*, beta); theta* = ((F* - F_e1(0, V*))/gamma)^2; the throttle's static
    balance i_a* = (T_sp + T_a)/(N K_t), e_a* = R_a i_a*; F_e = F_e1(theta*, V*).
    """
    s = fade(speed)
    resistance = (MU * MASS * G * math.cos(beta) * s + ALPHA * speed * abs(speed)
                  + DAMP * speed + MASS * G * math.sin(beta))
    offset = -F_I * s  # idle-as-braking
    theta = ((resistance - offset) / GAMMA) ** 2
    assert 0.0 <= theta <= OPEN_ANGLE, theta
    c = math.cos(theta)
    airflow = AIRFLOW_GAIN * (1.0 - math.sin(theta)) * c * c
    i_a = (K_SP * (theta + THETA_0) + airflow) / (N_GEAR * K_T)
    f_e = offset + GAMMA * math.sqrt(theta)
    return {"i_a": i_a, "theta": theta, "omega": 0.0, "V": speed, "F_e": f_e, "e_a": R_A * i_a}


def closed_loop_rates(r, i_a, theta, omega, v, f_e, i_o, x_f, i_i):
    """The loop's rates at reference r (m/s): (di_a, domega, dV, dF_e, dI_o, dx_f, dI_i) and the
    speed error e_o = r - V and armature voltage e_a the metrics integrate."""
    # Outer PID (closed_loop.cc ContinuousPid::evaluate, clamping):
    # v_o = Kp e + I + (Kd/Tf)(e - x_f), theta_ref = sat(v_o); dI/dt = 0 while v_o is beyond a
    # limit and e drives it further out, else Ki e; Tf dx_f/dt = e - x_f.
    e_o = r - v
    v_o = OUTER_KP * e_o + i_o + OUTER_KD / OUTER_TF * (e_o - x_f)
    theta_ref = min(max(v_o, OUTER_LO), OUTER_HI)
    pushing_out = (v_o > OUTER_HI and e_o > 0.0) or (v_o < OUTER_LO and e_o < 0.0)
    d_i_o = 0.0 if pushing_out else OUTER_KI * e_o
    d_x_f = (e_o - x_f) / OUTER_TF

    # Inner PI (the same law with no D term; back-calculation dI/dt = Ki e + (u - v)/Tt).
    e_i = theta_ref - theta
    v_i = INNER_KP * e_i + i_i
    e_a = min(max(v_i, -INNER_LIMIT), INNER_LIMIT)
    d_i_i = INNER_KI * e_i + (e_a - v_i) / INNER_TT

    # Throttle, eqs (5)-(10) (throttle_model.cc ThrottleModel::derivatives, ::stop_torque):
    # spring K_sp (theta + theta_0), airflow R_af pi R_p^2 P_atm (1 - r0)(1 - sin theta) cos^2
    # theta, one-sided Kelvin-Voigt stops at 0 and pi/2.
    if theta < 0.0:
        t_stop = max(0.0, STOP_K * (0.0 - theta) - STOP_C * omega)
    elif theta > OPEN_ANGLE:
        t_stop = -max(0.0, STOP_K * (theta - OPEN_ANGLE) + STOP_C * omega)
    else:
        t_stop = 0.0
    c = math.cos(theta)
    t_air = AIRFLOW_GAIN * (1.0 - math.sin(theta)) * c * c
    d_i_a = (-R_A * i_a - K_B * N_GEAR * omega + e_a) / L_A
    d_omega = (-B * omega + N_GEAR * K_T * i_a - K_SP * (theta + THETA_0) - t_air + t_stop) / J

    # Vehicle, eqs (18)-(26) (vehicle_model.cc VehicleModel::derivatives): smooth rolling
    # resistance mu m g cos(beta) s(V), drag alpha V|V|, bearing damping b_w V / r_tire, grade
    # m g sin(beta); engine map idle-as-braking F_e1 = -F_i s(V) + gamma sqrt(max(theta, 0)).
    s = fade(v)
    resist = MU * MASS * G * COS_B * s + ALPHA * v * abs(v) + DAMP * v + MASS * G * SIN_B
    f_e1 = -F_I * s + GAMMA * math.sqrt(theta if theta > 0.0 else 0.0)
    d_v = (f_e - resist) / MASS
    d_f_e = (f_e1 - f_e) / TAU_E
    return d_i_a, d_omega, d_v, d_f_e, d_i_o, d_x_f, d_i_i, e_o, e_a


def make_rhs(t0, r0, slope):
    """The right-hand side on one segment, where r(t) = r0 + slope (t - t0).

    State y = (i_a, theta, omega, V, F_e, I_o, x_f, I_i, IAE, ISE): the plant, the controllers'
    integrators and filter, and the two metric quadratures q' = (|e|, e^2).
    """
    def rhs(t, y):
        i_a, theta, omega, v, f_e, i_o, x_f, i_i, _, _ = y.tolist()
        d_i_a, d_omega, d_v, d_f_e, d_i_o, d_x_f, d_i_i, e, _ = closed_loop_rates(
            r0 + slope * (t - t0), i_a, theta, omega, v, f_e, i_o, x_f, i_i)
        return [d_i_a, omega, d_omega, d_v, d_f_e, d_i_o, d_x_f, d_i_i, abs(e), e * e]

    return rhs


def make_rhs_hevctl_states(t0, r0, slope):
    """The same loop with hevctl's full state vector, in its order (closed_loop.cc): the plant,
    the six MetricQuadrature states (|e|, e^2, t|e|, |e_a|, e_a^2, |omega|), the distance, and
    the controller states. For the timing comparison only: the extra quadratures (with kinks
    where e_a or omega cross zero) enter the error test as they do in CVODE."""
    def rhs(t, y):
        i_a, theta, omega, v, f_e, _, _, _, _, _, _, _, i_o, x_f, i_i = y.tolist()
        d_i_a, d_omega, d_v, d_f_e, d_i_o, d_x_f, d_i_i, e, e_a = closed_loop_rates(
            r0 + slope * (t - t0), i_a, theta, omega, v, f_e, i_o, x_f, i_i)
        abs_e = abs(e)
        return [d_i_a, omega, d_omega, d_v, d_f_e, abs_e, e * e, t * abs_e, abs(e_a), e_a * e_a,
                abs(omega), v, d_i_o, d_x_f, d_i_i]

    return rhs


def initial_state(hevctl_states=False):
    """closed_loop.cc initial_state() for a steady start: the trim at r(0) = 20 m/s and the
    grade; the outer integrator holds theta* (e_o = 0, x_f = 0), the inner one e_a*; the
    quadratures (and the distance) start at 0."""
    tr = trim(KNOTS_V[0], BETA)
    plant = [tr["i_a"], tr["theta"], 0.0, tr["V"], tr["F_e"]]
    controllers = [tr["theta"], 0.0, tr["e_a"]]
    if hevctl_states:
        return np.array(plant + [0.0] * 7 + controllers), tr
    return np.array(plant + controllers + [0.0, 0.0]), tr


def segments():
    """[t_a, t_b] between the breakpoints, with r(t) linear on each."""
    edges = [0.0] + [b for b in BREAKPOINTS if b < T_FINAL] + [T_FINAL]
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        r_a = float(np.interp(a, KNOTS_T, KNOTS_V))
        r_b = float(np.interp(b, KNOTS_T, KNOTS_V))
        out.append((a, b, r_a, (r_b - r_a) / (b - a)))
    return out


def run(method, rtol, atol, hevctl_states=False):
    """Integrates the scenario segment by segment, a fresh solve_ivp on each (hevctl restarts
    CVODE at every breakpoint). Returns IAE, ISE, nfev, steps and the wall time of the
    integration loop alone."""
    y, _ = initial_state(hevctl_states)
    make = make_rhs_hevctl_states if hevctl_states else make_rhs
    iae_index, ise_index = (5, 6) if hevctl_states else (8, 9)
    segs = segments()
    nfev = 0
    steps = 0
    start = time.perf_counter()
    for a, b, r_a, slope in segs:
        sol = solve_ivp(make(a, r_a, slope), (a, b), y, method=method, rtol=rtol, atol=atol)
        if sol.status != 0:
            raise RuntimeError(f"{method} failed on [{a}, {b}]: {sol.message}")
        nfev += sol.nfev
        steps += sol.t.size - 1
        y = sol.y[:, -1]
    elapsed = time.perf_counter() - start
    return {"iae": float(y[iae_index]), "ise": float(y[ise_index]), "nfev": int(nfev),
            "steps": int(steps), "elapsed_s": elapsed}


def timed(method, rtol, atol, repeats, hevctl_states=False):
    """`repeats` identical runs; the median of their times."""
    runs = [run(method, rtol, atol, hevctl_states) for _ in range(repeats)]
    for r in runs[1:]:
        assert (r["iae"], r["ise"], r["nfev"]) == (runs[0]["iae"], runs[0]["ise"],
                                                   runs[0]["nfev"]), "the runs differ"
    times = [r["elapsed_s"] for r in runs]
    out = {k: runs[0][k] for k in ("iae", "ise", "nfev", "steps")}
    out["elapsed_s_median"] = statistics.median(times)
    out["elapsed_s_runs"] = times
    return out


def report(label, r):
    extra = f", median {r['elapsed_s_median']:.3f} s" if "elapsed_s_median" in r else (
        f", {r['elapsed_s']:.1f} s")
    print(f"{label}: IAE = {r['iae']:.15g}, ISE = {r['ise']:.15g}, nfev = {r['nfev']}, "
          f"steps = {r['steps']}{extra}")


def main():
    check_against_paper_toml()
    _, tr = initial_state()
    print(f"trim at 20 m/s, 10 deg: theta = {tr['theta']:.16g} rad, e_a = {tr['e_a']:.16g} V, "
          f"F_e = {tr['F_e']:.16g} N")

    load_before = os.getloadavg()[0]
    baseline = timed("LSODA", RTOL, ATOL, 5)
    report(f"LSODA rtol {RTOL:g} atol {ATOL:g}", baseline)
    full = timed("LSODA", RTOL, ATOL, 5, hevctl_states=True)
    report(f"LSODA rtol {RTOL:g} atol {ATOL:g}, hevctl's 15 states", full)
    # Radau's finite-difference Jacobian keeps enlarging the increments of the quadrature
    # columns, on which f does not depend, until they overflow (scipy _ivp/common.py num_jac):
    # harmless (those columns are zero either way), so the warnings are silenced.
    with np.errstate(over="ignore", invalid="ignore"):
        tight = run("Radau", TIGHT_RTOL, TIGHT_ATOL)
    report(f"Radau rtol {TIGHT_RTOL:g} atol {TIGHT_ATOL:g}", tight)
    check = run("LSODA", TIGHT_RTOL, TIGHT_ATOL)
    report(f"LSODA rtol {TIGHT_RTOL:g} atol {TIGHT_ATOL:g}", check)
    for key in ("iae", "ise"):
        print(f"  tight {key}: Radau vs LSODA relative difference "
              f"{abs(check[key] - tight[key]) / tight[key]:.2e}")

    doc = {
        "scenario": {
            "hevctl_command": "hevctl simulate --controller pid --params nominal --grade const:10 "
                              "--realization continuous --rtol 1e-6 --json",
            "function": "sim::simulate (continuous realization)",
            "t_final_s": T_FINAL,
            "profile_knots_t_s": list(KNOTS_T),
            "profile_knots_v_mps": list(KNOTS_V),
            "segments_split_at_s": list(BREAKPOINTS),
            "grade_rad": BETA,
            "params": "nominal (Table 1)",
            "engine_map": "idle-as-braking",
            "rolling_resistance": "smooth, v_eps 0.25 m/s",
            "manifold_pressure": "sine-ratio, P_atm 101325 Pa, r0 0.3",
            "stops": "k 1e4 N m/rad, zeta 1",
            "lumped_J_kg_m2": J,
            "lumped_B_N_m_s_per_rad": B,
            "start": "steady (trim at 20 m/s, 10 deg)",
            "trim_state": {k: tr[k] for k in ("i_a", "theta", "omega", "V", "F_e")},
            "trim_e_a_V": tr["e_a"],
            "outer_pid": {"kp": OUTER_KP, "ki": OUTER_KI, "kd": OUTER_KD, "tf_s": OUTER_TF,
                          "limits_rad": [OUTER_LO, OUTER_HI], "anti_windup": "clamping"},
            "inner_pi": {"kp": INNER_KP, "ki": INNER_KI, "tt_s": INNER_TT,
                         "limits_V": [-INNER_LIMIT, INNER_LIMIT],
                         "anti_windup": "back-calculation"},
            "atol": ATOL,
            "states": ["i_a", "theta", "omega", "V", "F_e", "I_outer", "x_filter", "I_inner",
                       "IAE", "ISE"],
        },
        "lsoda_rtol_1e-6": dict(baseline, rtol=RTOL, atol=ATOL,
                                load_average_1min_before=load_before),
        "lsoda_rtol_1e-6_hevctl_states": dict(full, rtol=RTOL, atol=ATOL),
        "tight": {"iae": tight["iae"], "ise": tight["ise"], "method": "Radau",
                  "rtol": TIGHT_RTOL, "atol": TIGHT_ATOL, "nfev": tight["nfev"],
                  "steps": tight["steps"]},
        "tight_check": {"iae": check["iae"], "ise": check["ise"], "method": "LSODA",
                        "rtol": TIGHT_RTOL, "atol": TIGHT_ATOL, "nfev": check["nfev"],
                        "steps": check["steps"]},
        "generated_by": "tools/reference/scipy_closed_loop.py",
        "generated": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "python_version": sys.version.split()[0],
        "numpy_version": np.__version__,
        "scipy_version": scipy.__version__,
    }
    fd, tmp = tempfile.mkstemp(prefix=".scipy_closed_loop.", suffix=".json", dir=HERE)
    with os.fdopen(fd, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual mode of a new file
    os.replace(tmp, OUT)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
