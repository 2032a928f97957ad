// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl reproduce`: every number of the paper that hevctl computes, the paper's value beside
// ours with a status (study::reproduce), as a summary table on stdout and, under --out,
// results.json, report.html, report.md, tables/*.csv and figures/ written atomically
// (report::write_reproduce_output).
#include "hevctl/study/reproduce.h"

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/report/reproduce_output.h"
#include "hevctl/report/reproduce_report.h"

// The version is defined for the hevctl target only (src/hevctl/cli/CMakeLists.txt).
#ifdef HEVCTL_VERSION
#define HEVCTL_VERSION_TEXT HEVCTL_VERSION
#else
#define HEVCTL_VERSION_TEXT "unknown"
#endif

namespace hevctl::cli {

namespace {

struct ReproduceCliOptions {
  std::string out = "hevctl-out";
  bool json = false;
  std::string only;
  bool full = false;
  bool no_figures = false;
  unsigned threads = 0;
};

void print_summary(std::ostream& os, const study::ReproduceResult& r) {
  std::map<study::ComparisonStatus, int> counts;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-34s  %-28s  %-28s  %s\n", "id", "paper", "ours", "status");
  os << buf;
  for (const study::ReproduceEntry& e : r.entries) {
    ++counts[e.status];
    std::snprintf(buf, sizeof buf, "%-34s  %-28s  %-28s  %s\n", e.id.c_str(), e.paper.c_str(),
                  study::format_value(e.ours).c_str(),
                  std::string(study::to_string(e.status)).c_str());
    os << buf;
  }
  os << r.entries.size() << " entries: " << counts[study::ComparisonStatus::kReproduced]
     << " reproduced, " << counts[study::ComparisonStatus::kDiffers] << " differs, "
     << counts[study::ComparisonStatus::kNotComparable] << " not_comparable\n";
}

int run_reproduce(const ReproduceCliOptions& o) {
  const std::filesystem::path dir(o.out);
  study::ReproduceOptions options;
  options.only = o.only;
  options.threads = o.threads;
  options.figures = !o.no_figures;
  if (o.full) {
    options.large_monte_carlo_samples = 10000;
    options.nonlinear_monte_carlo_samples = 1000;
  }
  report::ReproduceOutput out;
  try {
    out = report::write_reproduce_output(
        dir, options, HEVCTL_VERSION_TEXT,
        [](std::size_t i, std::size_t n, std::string_view name) {
          std::cerr << "reproduce: [" << i << "/" << n << "] " << name << " ...\n";
        },
        [](std::size_t figures) {
          std::cerr << "reproduce: rendering " << figures << " figures (gnuplot) ...\n";
        });
  } catch (const report::ReproduceFailure& e) {
    throw NumericalFailure(e.what());
  }
  const study::ReproduceResult& r = out.result;
  for (const study::StageTiming& t : r.timings) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "reproduce: %-40s %8.3f s\n", t.name.c_str(), t.elapsed_s);
    std::cerr << buf;
  }
  if (!o.no_figures) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "reproduce: %-40s %8.3f s\n", "figures (gnuplot)",
                  out.figures_s);
    std::cerr << buf;
  }
  if (o.json) {
    std::cout << report::reproduce_results_json(r, HEVCTL_VERSION_TEXT).dump(2) << "\n";
  } else {
    print_summary(std::cout, r);
    std::cout << "report: " << (dir / "report.html").string() << " (and report.md, results.json";
    if (!o.no_figures) std::cout << ", " << r.figures.size() << " figures in figures/";
    std::cout << ")\n";
  }
  return kExitOk;
}

}  // namespace

void register_reproduce(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, options] = add_command<ReproduceCliOptions>(
      app, run, "reproduce",
      "Regenerate the paper's tables and figures: the paper's value beside ours with a status "
      "(reproduced / differs / not_comparable) and the reason where they differ; writes "
      "results.json, report.html, report.md, tables/*.csv and figures/ under --out",
      run_reproduce);
  add_out_option(cmd, options.out,
                 "results.json, report.html, report.md, tables/*.csv, figures/ and timings.json")
      ->capture_default_str();
  add_json_flag(cmd, options.json);
  cmd.add_option("--only", options.only,
                 "only the entries and figures whose id starts with this prefix (e.g. table7, "
                 "hinf., fig13)");
  cmd.add_flag("--full", options.full,
               "the Monte Carlo beyond the paper with 10,000 samples instead of 1,000");
  cmd.add_flag("--no-figures", options.no_figures,
               "skip the figures (no gnuplot needed): tables, results.json and reports only");
  add_threads_option(cmd, options.threads);
}

}  // namespace hevctl::cli
