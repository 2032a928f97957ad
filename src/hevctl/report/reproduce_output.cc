// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/reproduce_output.h"

#include <chrono>
#include <exception>
#include <vector>

#include <nlohmann/json.hpp>

#include "hevctl/report/atomic_file.h"
#include "hevctl/report/figures.h"
#include "hevctl/report/json_util.h"
#include "hevctl/report/reproduce_report.h"

namespace hevctl::report {

ReproduceOutput write_reproduce_output(const std::filesystem::path& dir,
                                       const study::ReproduceOptions& options,
                                       const std::string& version,
                                       const study::ReproduceProgress& progress,
                                       const std::function<void(std::size_t)>& rendering) {
  try {
    study::check_reproduce_selection(options.only);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--only: ") + e.what());
  }
  prepare_output_directory(dir);
  prepare_output_directory(dir / "tables");
  if (options.figures) prepare_output_directory(dir / "figures");
  ReproduceOutput out;
  try {
    out.result = study::reproduce(options, progress);
  } catch (const std::exception& e) {
    throw ReproduceFailure(e.what());
  }
  const study::ReproduceResult& r = out.result;
  if (options.figures && !r.figures.empty()) {
    if (rendering) rendering(r.figures.size());
    const auto start = std::chrono::steady_clock::now();
    try {
      render_figures(r.figures, dir / "figures");
    } catch (const RenderError& e) {
      throw ReproduceFailure(std::string("figures: ") + e.what());
    }
    out.figures_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const nlohmann::json results = reproduce_results_json(r, version);
  std::vector<StageTime> timings;
  for (const study::StageTiming& t : r.timings) timings.push_back({t.name, t.elapsed_s});
  if (options.figures) timings.push_back({"figures (gnuplot)", out.figures_s});
  FileBatch batch;
  batch.add(dir / "results.json", results.dump(2) + "\n");
  batch.add(dir / "timings.json", timings_json(timings));
  batch.add(dir / "report.md", reproduce_markdown(r, version, options.figures));
  batch.add(dir / "report.html", reproduce_html(r, version, options.figures));
  for (const auto& [name, entries] : reproduce_sections(r))
    batch.add(dir / "tables" / (name + ".csv"), reproduce_section_csv(entries));
  batch.commit();
  return out;
}

}  // namespace hevctl::report
