// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The documents of `hevctl reproduce`, as text: report.md, tables/<section>.csv and the
// self-contained report.html (figures referenced relatively as figures/<id>.svg, no network).

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hevctl/study/reproduce.h"

namespace hevctl::report {

/// The entries grouped by section (the id's first dotted part), in first-appearance order.
std::vector<std::pair<std::string, std::vector<const study::ReproduceEntry*>>> reproduce_sections(
    const study::ReproduceResult& result);

/// The section a figure belongs to ("table7" for Figs 13-16, ...); "figures" when none.
std::string figure_section(const std::string& figure_id);

/// report.md: a table per section (paper, ours, status, note), the paper's issues where they
/// bite, the figures (when `with_figures`), the assumptions.
std::string reproduce_markdown(const study::ReproduceResult& result, const std::string& version,
                               bool with_figures);

/// tables/<section>.csv: `id,paper,ours,unit,status,note`, ours to 10 significant digits.
std::string reproduce_section_csv(const std::vector<const study::ReproduceEntry*>& entries);

/// report.html: one page, inline CSS, figures as <img src="figures/<id>.svg"> (when
/// `with_figures`), a script that reports in #render-check how many images loaded
/// (data-loaded, data-total), no external reference.
std::string reproduce_html(const study::ReproduceResult& result, const std::string& version,
                           bool with_figures);

/// results.json of `hevctl reproduce`: {"entries": [{"id", "paper", "ours", "unit", "status",
/// "note"}], "assumptions", "version"}; numbers null when not finite.
nlohmann::json reproduce_results_json(const study::ReproduceResult& result,
                                      const std::string& version);

}  // namespace hevctl::report
