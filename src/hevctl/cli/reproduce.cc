// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl reproduce`: every number of the paper that hevctl computes, the paper's value beside
// ours with a status (study::reproduce), as a summary table on stdout and, under --out,
// results.json, report.md and tables/*.csv written atomically (report::FileBatch).
#include "hevctl/study/reproduce.h"

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/json_util.h"
#include "hevctl/report/atomic_file.h"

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
};

std::string section_of(const std::string& id) { return id.substr(0, id.find('.')); }

nlohmann::json ours_json(const study::ReproduceValue& v) {
  if (const auto* x = std::get_if<double>(&v)) return number(*x);
  if (const auto* r = std::get_if<study::ValueRange>(&v)) {
    return nlohmann::json::array({number(r->min), number(r->max)});
  }
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  if (const auto* c = std::get_if<std::vector<double>>(&v)) return number_list(*c);
  return nullptr;
}

nlohmann::json results_json(const study::ReproduceResult& r) {
  nlohmann::json entries = nlohmann::json::array();
  for (const study::ReproduceEntry& e : r.entries) {
    entries.push_back(
        {{"id", e.id},
         {"paper", e.paper.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.paper)},
         {"ours", ours_json(e.ours)},
         {"unit", e.unit},
         {"status", std::string(study::to_string(e.status))},
         {"note", e.note}});
  }
  nlohmann::json assumptions = nlohmann::json::object();
  for (const auto& [key, text] : r.assumptions) assumptions[key] = text;
  return {{"entries", entries}, {"assumptions", assumptions}, {"version", HEVCTL_VERSION_TEXT}};
}

// Markdown cells: no raw '|' or newlines.
std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string csv_cell(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string with_unit(const std::string& text, const std::string& unit) {
  if (text.empty() || unit.empty() || unit == "1") return text;
  return text + " " + unit;
}

// Entries grouped by section, in first-appearance order.
std::vector<std::pair<std::string, std::vector<const study::ReproduceEntry*>>> sections(
    const study::ReproduceResult& r) {
  std::vector<std::pair<std::string, std::vector<const study::ReproduceEntry*>>> out;
  for (const study::ReproduceEntry& e : r.entries) {
    const std::string s = section_of(e.id);
    if (out.empty() || out.back().first != s) out.push_back({s, {}});
    out.back().second.push_back(&e);
  }
  return out;
}

std::string report_md(const study::ReproduceResult& r) {
  std::ostringstream os;
  os << "# hevctl reproduce: the paper's numbers beside ours\n\n"
     << "Status: `reproduced` agrees to the paper's printed digits, `differs` does not (the note "
        "says why), `not-comparable` has no printed value.\n";
  for (const auto& [name, entries] : sections(r)) {
    os << "\n## " << name << "\n\n| id | paper | ours | status | note |\n|---|---|---|---|---|\n";
    for (const study::ReproduceEntry* e : entries) {
      os << "| " << e->id << " | " << md_cell(with_unit(e->paper, e->unit)) << " | "
         << md_cell(with_unit(study::format_value(e->ours), e->unit)) << " | "
         << study::to_string(e->status) << " | " << md_cell(e->note) << " |\n";
    }
  }
  os << "\n## Assumptions\n\n";
  for (const auto& [key, text] : r.assumptions) os << "- **" << key << "**: " << text << "\n";
  os << "\nhevctl " << HEVCTL_VERSION_TEXT << "\n";
  return os.str();
}

std::string section_csv(const std::vector<const study::ReproduceEntry*>& entries) {
  std::ostringstream os;
  os << "id,paper,ours,unit,status,note\n";
  for (const study::ReproduceEntry* e : entries) {
    os << e->id << "," << csv_cell(e->paper) << "," << csv_cell(study::format_value(e->ours, 10))
       << "," << csv_cell(e->unit) << "," << study::to_string(e->status) << "," << csv_cell(e->note)
       << "\n";
  }
  return os.str();
}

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
     << counts[study::ComparisonStatus::kNotComparable] << " not-comparable\n";
}

int run_reproduce(const ReproduceCliOptions& o) {
  try {
    study::check_reproduce_selection(o.only);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--only: ") + e.what());
  }
  const std::filesystem::path dir(o.out);
  report::prepare_output_directory(dir);
  report::prepare_output_directory(dir / "tables");
  study::ReproduceOptions options;
  options.only = o.only;
  study::ReproduceResult r;
  try {
    r = study::reproduce(options, [](std::size_t i, std::size_t n, std::string_view name) {
      std::cerr << "reproduce: [" << i << "/" << n << "] " << name << " ...\n";
    });
  } catch (const std::exception& e) {
    throw NumericalFailure(e.what());
  }
  for (const study::StageTiming& t : r.timings) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "reproduce: %-32s %8.3f s\n", t.name.c_str(), t.elapsed_s);
    std::cerr << buf;
  }
  const nlohmann::json j = results_json(r);
  nlohmann::json timings = nlohmann::json::array();
  for (const study::StageTiming& t : r.timings)
    timings.push_back({{"stage", t.name}, {"elapsed_s", t.elapsed_s}});
  report::FileBatch batch;
  batch.add(dir / "results.json", j.dump(2) + "\n");
  batch.add(dir / "timings.json", nlohmann::json{{"stages", timings}}.dump(2) + "\n");
  batch.add(dir / "report.md", report_md(r));
  for (const auto& [name, entries] : sections(r))
    batch.add(dir / "tables" / (name + ".csv"), section_csv(entries));
  batch.commit();
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_summary(std::cout, r);
    std::cout << "report: " << (dir / "report.md").string() << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_reproduce(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<ReproduceCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Regenerate the paper's tables: the paper's value beside ours with a status "
      "(reproduced / differs / not-comparable) and the reason where they differ; writes "
      "results.json, report.md and tables/*.csv under --out");
  cmd->add_option("--out", options->out, "output directory (created if needed)")
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "print results.json to stdout instead of the summary");
  cmd->add_option("--only", options->only,
                  "only the entries whose id starts with this prefix (e.g. table7, hinf.)");
  cmd->callback([options, &run] { run = [options] { return run_reproduce(*options); }; });
}

}  // namespace hevctl::cli
