#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""work_precision.py -- the work-precision study of hevctl's integrators against scipy.

On the paper's 20-s scenario (PID cascade, nominal Table 1, 10 deg grade, steady start) it
measures, in one run on one machine, for each method and a ladder of tolerances, the relative
error of the IAE against a tight reference and the in-process time of the integration:

  continuous realization (the PID laws integrated with the plant, no hold):
    scipy solve_ivp LSODA, RK45, DOP853, Radau on tools/reference/scipy_closed_loop.py's
    equations (median of 5 runs, time.perf_counter around the integration loop), and
    hevctl simulate --realization continuous with dopri5, bs32 and cvode (--repeat 21: the
    median of 21 runs in one process of the integration loop alone, solver.elapsed_s). Reference: scipy's Radau at
    rtol 1e-10 (an independent implementation of the equations).
  sampled realization (the default: controllers every 1 ms, zero-order hold):
    hevctl simulate with bs32, dopri5 and cvode over the tolerances and rk4 over the steps.
    Reference: the same sampled loop with dopri5 at rtol 1e-12 (scipy has no sampled loop).

Not run in CI (a timing study). Run it by hand after `cmake --build --preset default` when the
integrators or the loop change, and commit what it writes:

    tools/setup-deps.sh --reference      # python3-scipy, python3-numpy
    /usr/bin/python3 tools/reference/work_precision.py [build/bin/hevctl]
    /usr/bin/python3 tools/reference/work_precision.py --render-only   # the figure from the CSV

It writes docs/work-precision.csv (columns realization, tool, method, tolerance, time_s, iae,
relative_error, rhs_evals, steps) and renders docs/work-precision.svg and .png with gnuplot,
each atomically (a temporary file, then a rename).
"""

import csv
import io
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import scipy_closed_loop as ref  # noqa: E402  (the equations, transcribed independently)

ARGS = [a for a in sys.argv[1:] if a != "--render-only"]
HEVCTL = ARGS[0] if ARGS else os.path.join(ROOT, "build", "bin", "hevctl")
CONTINUOUS_RTOLS = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
SAMPLED_RTOLS = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
RK4_STEPS = [1e-3, 5e-4, 2.5e-4, 1.25e-4]


def hevctl(*args, repeats=21):
    """hevctl simulate --repeat: the IAE, counters and the median in-process integration time
    of `repeats` identical runs in one process (as scipy's runs are timed)."""
    p = subprocess.run([HEVCTL, "simulate", "--controller", "pid", "--json", "--repeat",
                        str(repeats), *args], check=True, capture_output=True, text=True)
    j = json.loads(p.stdout)
    if j["status"] != "ok":
        raise RuntimeError(f"hevctl simulate {' '.join(args)}: {j['status']}")
    return {"iae": float(j["metrics"]["iae"]), "rhs_evals": j["solver"]["rhs_evals"],
            "steps": j["solver"]["steps"], "time_s": j["solver"]["elapsed_s"]}


def atomic_write(path, data, mode="w"):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".tmp-")
    with os.fdopen(fd, mode) as f:
        f.write(data)
    os.chmod(tmp, 0o644)  # mkstemp's 0600 is not a committed file's mode
    os.replace(tmp, path)


def main():
    rows = []
    print("tight references ...", flush=True)
    tight_continuous = ref.run("Radau", 1e-10, 1e-12)["iae"]
    tight_sampled = hevctl("--solver", "dopri5", "--rtol", "1e-12", repeats=1)["iae"]
    print(f"  continuous: scipy Radau rtol 1e-10: IAE = {tight_continuous:.12g}")
    print(f"  sampled: hevctl dopri5 rtol 1e-12: IAE = {tight_sampled:.12g}")

    def add(realization, tool, method, tol, r, reference):
        rows.append({"realization": realization, "tool": tool, "method": method,
                     "tolerance": tol, "time_s": r["time_s"], "iae": r["iae"],
                     "relative_error": abs(r["iae"] / reference - 1.0),
                     "rhs_evals": r["rhs_evals"], "steps": r["steps"]})
        x = rows[-1]
        print(f"  {realization:10s} {tool:6s} {method:7s} {tol:9.3g}  {x['time_s'] * 1e3:9.3f} ms"
              f"  error {x['relative_error']:.2e}  evals {x['rhs_evals']}", flush=True)

    print("continuous realization ...", flush=True)
    for method in ("LSODA", "RK45", "DOP853", "Radau"):
        for rtol in CONTINUOUS_RTOLS:
            if method == "Radau" and rtol < 1e-7:
                continue  # seconds a run; the trend is clear by then
            r = ref.timed(method, rtol, rtol * 1e-3, 5)
            add("continuous", "scipy", method, rtol,
                {"iae": r["iae"], "time_s": r["elapsed_s_median"], "rhs_evals": r["nfev"],
                 "steps": r["steps"]}, tight_continuous)
    for method in ("dopri5", "bs32", "cvode"):
        for rtol in CONTINUOUS_RTOLS:
            r = hevctl("--realization", "continuous", "--solver", method, "--rtol", f"{rtol:g}")
            add("continuous", "hevctl", method, rtol, r, tight_continuous)

    print("sampled realization ...", flush=True)
    for method in ("bs32", "dopri5", "cvode"):
        for rtol in SAMPLED_RTOLS:
            if method == "cvode" and rtol < 1e-7:
                continue
            r = hevctl("--solver", method, "--rtol", f"{rtol:g}")
            add("sampled", "hevctl", method, rtol, r, tight_sampled)
    for step in RK4_STEPS:
        r = hevctl("--solver", "rk4", "--rk4-step", f"{step:g}")
        add("sampled", "hevctl", "rk4", step, r, tight_sampled)

    docs = os.path.join(ROOT, "docs")
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0].keys()), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.9g}" if isinstance(v, float) else v) for k, v in r.items()})
    atomic_write(os.path.join(docs, "work-precision.csv"), buf.getvalue())
    render(rows, docs)


def render(rows, docs):
    """Two panels, error against time on log axes: continuous and sampled."""
    blocks = []
    series = []
    for realization in ("continuous", "sampled"):
        for tool, method in sorted({(r["tool"], r["method"]) for r in rows
                                    if r["realization"] == realization}):
            pts = [r for r in rows if r["realization"] == realization and r["tool"] == tool
                   and r["method"] == method]
            lines = "\n".join(f"{r['time_s']:.9g} {max(r['relative_error'], 1e-13):.9g}"
                              for r in pts)
            blocks.append(lines)
            series.append((realization, f"{tool} {method}", len(blocks) - 1))
    data = "\n\n\n".join(blocks) + "\n"
    fd, data_path = tempfile.mkstemp(suffix=".dat")
    with os.fdopen(fd, "w") as f:
        f.write(data)
    lsoda = next(r for r in rows if r["method"] == "LSODA" and r["tolerance"] == 1e-6)
    t_lsoda = lsoda["time_s"]
    plot = []
    for i, realization in enumerate(("continuous", "sampled")):
        title = ("continuous realization (reference: scipy Radau rtol 1e-10)" if i == 0 else
                 "sampled 1-ms ZOH, the default (reference: dopri5 rtol 1e-12)")
        cmds = [f"set title '{title}'",
                f"set arrow 1 from {t_lsoda / 100:.6g}, graph 0 to {t_lsoda / 100:.6g}, graph 1 "
                f"nohead dt 2 lc rgb '#888888'" if i == 0 else
                f"set arrow 1 from {t_lsoda / 30:.6g}, graph 0 to {t_lsoda / 30:.6g}, graph 1 "
                f"nohead dt 2 lc rgb '#888888'",
                "set label 1 '" + ("LSODA/100" if i == 0 else "LSODA/30") +
                "' at first " + f"{(t_lsoda / 100 if i == 0 else t_lsoda / 30) * 1.1:.6g}" +
                ", graph 0.95 tc rgb '#555555'",
                "set arrow 2 from graph 0, first 1e-6 to graph 1, first 1e-6 nohead dt 3 "
                "lc rgb '#888888'"]
        parts = [f"'{data_path}' index {k} using 1:2 with linespoints pt 7 ps 0.6 "
                 f"title '{label}'" for (r, label, k) in series if r == realization]
        plot.append("\n".join(cmds) + "\nplot " + ", \\\n  ".join(parts))
    script = f"""
set logscale xy
set format x '10^{{%L}}'
set format y '10^{{%L}}'
set xlabel 'in-process time of one 20-s run [s]'
set ylabel '|IAE / IAE_{{ref}} - 1|'
set xrange [5e-4:3]
set key outside right top
set grid
set multiplot layout 2,1
{plot[0]}
unset arrow
unset label
{plot[1]}
unset multiplot
"""
    for term, ext in (("svg size 900,900 dynamic font 'sans,11'", "svg"),
                      ("pngcairo size 900,900 font 'sans,10'", "png")):
        fd, tmp = tempfile.mkstemp(dir=docs, prefix=".tmp-", suffix="." + ext)
        os.close(fd)
        subprocess.run(["gnuplot"], input=f"set terminal {term}\nset output '{tmp}'\n{script}",
                       check=True, text=True)
        os.chmod(tmp, 0o644)
        os.replace(tmp, os.path.join(docs, f"work-precision.{ext}"))
    os.unlink(data_path)


def render_only():
    """--render-only: the figure again from the committed CSV, without measuring."""
    docs = os.path.join(ROOT, "docs")
    with open(os.path.join(docs, "work-precision.csv"), newline="") as f:
        rows = [{k: (float(v) if k in ("tolerance", "time_s", "iae", "relative_error") else
                     int(v) if k in ("rhs_evals", "steps") else v) for k, v in r.items()}
                for r in csv.DictReader(f)]
    render(rows, docs)


if __name__ == "__main__":
    render_only() if "--render-only" in sys.argv[1:] else main()
