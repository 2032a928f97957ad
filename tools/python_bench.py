#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Times the Python module's calls against the same C++ calls (docs/python.md, "Cost").

    PYTHONPATH=build/python /usr/bin/python3 tools/python_bench.py [build/bin/hevctl_python_bench]

- stability_margins on G_N * 1e-4 through hevctl.lti (best of 15 timeit repeats), against
  bm_stability_margins_gn of hevctl_python_bench (best of 10 repetitions): the binding's
  overhead in microseconds;
- hevctl.simulate() of the paper's 20 s scenario (min and median of 40 runs), against
  bm_simulate_scenario_in_process (what `hevctl simulate --json` does in process: prepare the
  scenario, run it, build the JSON document; min and median of 10 repetitions).

With the benchmark program's path, it runs it and prints the differences. A benchmark, not a
test: nothing here asserts on wall-clock time.
"""

import json
import statistics
import subprocess
import sys
import time
import timeit

import hevctl
from hevctl import lti

G_N = "5e7/(s^5+691.7s^4+1.95e4s^3+6.17e4s^2+5.08e4s+25.4)"


def python_margins_us():
    """Best of 15 timeit repeats, in microseconds per call."""
    loop = lti.TransferFunction(G_N) * 1e-4
    timer = timeit.Timer(lambda: lti.stability_margins(loop), timer=time.process_time)
    n, _ = timer.autorange()
    return min(timer.repeat(repeat=15, number=n)) / n * 1e6


def python_simulate_ms(runs=40):
    """(min, median) CPU time of hevctl.simulate() in ms, and the median integration time."""
    hevctl.simulate()  # warm up (first-touch allocations, page faults)
    times, integration = [], []
    for _ in range(runs):
        start = time.process_time()
        run = hevctl.simulate()
        times.append(time.process_time() - start)
        integration.append(run.elapsed_s)
    return min(times) * 1e3, statistics.median(times) * 1e3, statistics.median(integration) * 1e3


def cpp_times(binary):
    """{benchmark: (min, median) CPU time over 10 repetitions} in us (margins) or ms."""
    out = subprocess.run([binary, "--benchmark_format=json", "--benchmark_repetitions=10"],
                         capture_output=True, text=True, check=True).stdout
    runs = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") == "iteration":
            runs.setdefault(b["run_name"].split("/")[0], []).append(b["cpu_time"])
    return {name: (min(t), statistics.median(t)) for name, t in runs.items()}


def main():
    # Machines shared with builds are noisy: CPU times (time.process_time, Google Benchmark's
    # cpu_time) and their minima are the comparable figures.
    margins_us = python_margins_us()
    sim_min, sim_median, integration = python_simulate_ms()
    print(f"python  stability_margins(G_N*1e-4)  {margins_us:10.3f} us (best)")
    print(f"python  simulate() paper scenario     {sim_min:10.3f} ms (min), {sim_median:.3f} "
          f"ms (median); integration {integration:.3f} ms (median solver.elapsed_s)")
    if len(sys.argv) > 1:
        cpp = cpp_times(sys.argv[1])
        c_margins = cpp["bm_stability_margins_gn"]
        c_sim = cpp["bm_simulate_scenario_in_process"]
        print(f"c++     stability_margins(G_N*1e-4)  {c_margins[0]:10.3f} us (best)")
        print(f"c++     simulate in process           {c_sim[0]:10.3f} ms (min), "
              f"{c_sim[1]:.3f} ms (median)")
        print(f"binding overhead                      {margins_us - c_margins[0]:10.3f} us")
        print(f"simulate python / in-process          {sim_min / c_sim[0]:10.4f} (min), "
              f"{sim_median / c_sim[1]:.4f} (median)")


if __name__ == "__main__":
    main()
