// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The paper's known gaps and inconsistencies (../shared/DESIGN.md, docs/paper-notes.md), as
// data keyed by the report section they bite in, so that every report states them where they
// matter.

#include <string>
#include <vector>

namespace hevctl::study {

struct PaperIssue {
  /// The section: the first part of the entry ids ("eq17", "table7", "kharitonov", ...) or a
  /// figure id ("fig07-throttle-tracking").
  std::string section;
  std::string title;
  std::string text;
};

/// Every known issue, in paper order.
const std::vector<PaperIssue>& paper_known_issues();

/// The issues of one section (possibly none).
std::vector<PaperIssue> paper_issues_for(const std::string& section);

}  // namespace hevctl::study
