// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/reproduce_report.h"

#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <variant>

#include "hevctl/report/figures.h"
#include "hevctl/report/json_util.h"
#include "hevctl/study/paper_issues.h"

namespace hevctl::report {

namespace {

std::string section_of(const std::string& id) { return id.substr(0, id.find('.')); }

std::string with_unit(const std::string& text, const std::string& unit) {
  if (text.empty() || unit.empty() || unit == "1") return text;
  return text + " " + unit;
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

// (report::html_escape, figures.h.)
std::string html(std::string_view s) { return html_escape(s); }

const std::map<std::string, std::string>& section_titles() {
  static const std::map<std::string, std::string> kTitles = {
      {"eq17", "Eq (17): the throttle (ETCS) transfer function"},
      {"eq27", "Eq (27): the vehicle transfer function"},
      {"eq28", "Eq (28): the overall plant"},
      {"table3", "Table 3: reference models of the SM-MRAS"},
      {"table4", "Table 4: PID and STF-PID under parameter perturbation (Figs 7-10)"},
      {"table5", "Table 5: PID and STF-PID at the nominal parameters"},
      {"table6", "Table 6: SM-MRAS under parameter perturbation (Figs 11-12)"},
      {"table7", "Table 7: P and H-infinity loops, nominal and uncertain (Figs 13-16)"},
      {"montecarlo", "Beyond the paper: Monte Carlo at scale"},
      {"physical_box", "Beyond the paper: the physical parameter box"},
      {"nonlinear", "Beyond the paper: Table 7's controllers on the nonlinear plant"},
      {"cycles", "Beyond the paper: standard cycles"},
      {"kharitonov", "Kharitonov robust stability (Section 5.2, eqs 57-67)"},
      {"hinf", "Mixed-sensitivity H-infinity design (Section 5.1, eqs 52-56; Fig. 6c)"},
      {"routh", "Routh approximation of the H-infinity controller (Appendix; Fig. 17)"},
      {"rootlocus", "Root locus: the marginal gain (Section 5.3)"},
      {"figures", "Other figures"},
  };
  return kTitles;
}

std::string section_title(const std::string& s) {
  const auto& titles = section_titles();
  const auto it = titles.find(s);
  return it == titles.end() ? s : it->second;
}

std::string status_name(study::ComparisonStatus s) { return std::string(study::to_string(s)); }

std::string figure_label(const study::Figure& f) {
  return f.paper_number.empty() ? f.title : "Fig. " + f.paper_number + ": " + f.title;
}

// Sections in report order: those of the entries, then those only figures have.
std::vector<std::string> section_order(const study::ReproduceResult& r, bool with_figures) {
  std::vector<std::string> order;
  std::set<std::string> seen;
  for (const study::ReproduceEntry& e : r.entries) {
    const std::string s = section_of(e.id);
    if (seen.insert(s).second) order.push_back(s);
  }
  if (with_figures) {
    for (const study::Figure& f : r.figures) {
      const std::string s = figure_section(f.id);
      if (seen.insert(s).second) order.push_back(s);
    }
  }
  return order;
}

// How many entries of a result have each status: count(status), 0 for one no entry has.
class StatusCounts {
 public:
  explicit StatusCounts(const study::ReproduceResult& r) {
    for (const study::ReproduceEntry& e : r.entries) ++counts_[e.status];
  }
  int operator()(study::ComparisonStatus s) const {
    const auto it = counts_.find(s);
    return it == counts_.end() ? 0 : it->second;
  }

 private:
  std::map<study::ComparisonStatus, int> counts_;
};

// The issues that bite in a section, including those keyed by one of its figures' ids.
std::vector<study::PaperIssue> issues_in(const std::string& section,
                                         const study::ReproduceResult& r, bool with_figures) {
  std::vector<study::PaperIssue> out = study::paper_issues_for(section);
  if (with_figures) {
    for (const study::Figure& f : r.figures) {
      if (figure_section(f.id) != section) continue;
      for (const study::PaperIssue& i : study::paper_issues_for(f.id)) out.push_back(i);
    }
  }
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::vector<const study::ReproduceEntry*>>> reproduce_sections(
    const study::ReproduceResult& r) {
  std::vector<std::pair<std::string, std::vector<const study::ReproduceEntry*>>> out;
  for (const study::ReproduceEntry& e : r.entries) {
    const std::string s = section_of(e.id);
    if (out.empty() || out.back().first != s) out.push_back({s, {}});
    out.back().second.push_back(&e);
  }
  return out;
}

std::string figure_section(const std::string& id) {
  static const std::pair<std::string_view, std::string_view> kPrefixes[] = {
      {"fig06c", "hinf"},
      {"hinfopt", "hinf"},
      {"fig07", "table4"},
      {"fig08", "table4"},
      {"fig09", "table4"},
      {"fig10", "table4"},
      {"fig11", "table6"},
      {"fig12", "table6"},
      {"fig13", "table7"},
      {"fig14", "table7"},
      {"fig15", "table7"},
      {"fig16", "table7"},
      {"fig17", "routh"},
      {"mc-", "montecarlo"},
      {"physical-box", "physical_box"},
      {"nonlinear-table7", "nonlinear"},
      {"cycles-", "cycles"},
  };
  for (const auto& [prefix, section] : kPrefixes) {
    if (std::string_view(id).substr(0, prefix.size()) == prefix) return std::string(section);
  }
  return "figures";
}

std::string reproduce_markdown(const study::ReproduceResult& r, const std::string& version,
                               bool with_figures) {
  std::ostringstream os;
  const StatusCounts count(r);
  os << "# hevctl reproduce: the paper's numbers beside ours\n\n"
     << r.entries.size() << " entries: " << count(study::ComparisonStatus::kReproduced)
     << " reproduced, " << count(study::ComparisonStatus::kDiffers) << " differs, "
     << count(study::ComparisonStatus::kNotComparable)
     << " not_comparable. Status: `reproduced` agrees to the paper's printed digits, `differs` "
        "does not (the note says why), `not_comparable` has no printed value. The same report "
        "with its figures: report.html.\n";
  const auto grouped = reproduce_sections(r);
  for (const std::string& name : section_order(r, with_figures)) {
    os << "\n## " << section_title(name) << "\n";
    for (const study::PaperIssue& i : issues_in(name, r, with_figures))
      os << "\n> **The paper: " << i.title << ".** " << i.text << "\n";
    for (const auto& [section, entries] : grouped) {
      if (section != name) continue;
      os << "\n| id | paper | ours | status | note |\n|---|---|---|---|---|\n";
      for (const study::ReproduceEntry* e : entries) {
        os << "| " << e->id << " | " << md_cell(with_unit(e->paper, e->unit)) << " | "
           << md_cell(with_unit(study::format_value(e->ours), e->unit)) << " | "
           << status_name(e->status) << " | " << md_cell(e->note) << " |\n";
      }
    }
    if (!with_figures) continue;
    for (const study::Figure& f : r.figures) {
      if (figure_section(f.id) != name) continue;
      os << "\n![" << md_cell(figure_label(f)) << "](figures/" << f.id << ".svg)\n\n*"
         << md_cell(figure_label(f)) << ".* " << f.caption << " Data: [figures/" << f.id
         << ".csv](figures/" << f.id << ".csv).\n";
    }
  }
  os << "\n## Assumptions\n\n";
  for (const auto& [key, text] : r.assumptions) os << "- **" << key << "**: " << text << "\n";
  os << "\nhevctl " << version << "\n";
  return os.str();
}

std::string reproduce_section_csv(const std::vector<const study::ReproduceEntry*>& entries) {
  std::ostringstream os;
  os << "id,paper,ours,unit,status,note\n";
  for (const study::ReproduceEntry* e : entries) {
    os << e->id << "," << csv_cell(e->paper) << "," << csv_cell(study::format_value(e->ours, 10))
       << "," << csv_cell(e->unit) << "," << status_name(e->status) << "," << csv_cell(e->note)
       << "\n";
  }
  return os.str();
}

std::string reproduce_html(const study::ReproduceResult& r, const std::string& version,
                           bool with_figures) {
  std::ostringstream os;
  const StatusCounts count(r);
  os << R"(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>hevctl reproduce: the paper's numbers beside ours</title>
<style>
body { font-family: sans-serif; max-width: 70rem; margin: 1rem auto; padding: 0 1rem;
       color: #222; line-height: 1.4; }
h1 { font-size: 1.5rem; } h2 { font-size: 1.2rem; margin-top: 2rem;
     border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; width: 100%; font-size: 0.85rem; margin: 0.5rem 0; }
th, td { border: 1px solid #ddd; padding: 0.2rem 0.4rem; vertical-align: top; text-align: left; }
th { background: #f3f3f3; }
td.num { font-family: monospace; white-space: nowrap; }
.status { font-weight: bold; white-space: nowrap; }
.reproduced { color: #1a7f37; } .differs { color: #b35900; } .not_comparable { color: #666; }
.issue { background: #fff8e5; border-left: 4px solid #e6a700; padding: 0.4rem 0.6rem;
         margin: 0.5rem 0; font-size: 0.9rem; }
figure { margin: 1rem 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.85rem; color: #444; }
nav ul { columns: 2; font-size: 0.9rem; }
#render-check { font-size: 0.8rem; color: #666; }
</style>
</head>
<body>
<h1>hevctl reproduce: the paper's numbers beside ours</h1>
<p>Yadav &amp; Gaur, robust and adaptive speed control of a hybrid electric vehicle through its
electronic throttle. )"
     << r.entries.size() << " entries: <span class=\"reproduced\">"
     << count(study::ComparisonStatus::kReproduced)
     << " reproduced</span>, <span class=\"differs\">" << count(study::ComparisonStatus::kDiffers)
     << " differs</span>, <span class=\"not_comparable\">"
     << count(study::ComparisonStatus::kNotComparable)
     << " not_comparable</span>. <em>reproduced</em>: agrees to the paper's printed digits; "
        "<em>differs</em>: the note says why; <em>not_comparable</em>: the paper prints no "
        "value.</p>\n<p id=\"render-check\" data-loaded=\"0\" data-total=\"0\">"
     << (with_figures ? "figures: checking ..." : "figures: not rendered (--no-figures)")
     << "</p>\n";
  const std::vector<std::string> order = section_order(r, with_figures);
  os << "<nav><ul>\n";
  for (const std::string& s : order)
    os << "<li><a href=\"#" << html(s) << "\">" << html(section_title(s)) << "</a></li>\n";
  os << "<li><a href=\"#known-issues\">The paper's known inconsistencies</a></li>\n"
     << "<li><a href=\"#assumptions\">Assumptions</a></li>\n</ul></nav>\n";
  const auto grouped = reproduce_sections(r);
  for (const std::string& name : order) {
    os << "<section id=\"" << html(name) << "\">\n<h2>" << html(section_title(name)) << "</h2>\n";
    for (const study::PaperIssue& i : issues_in(name, r, with_figures)) {
      os << "<p class=\"issue\"><strong>The paper: " << html(i.title) << ".</strong> "
         << html(i.text) << "</p>\n";
    }
    for (const auto& [section, entries] : grouped) {
      if (section != name) continue;
      os << "<table>\n<tr><th>id</th><th>paper</th><th>ours</th><th>status</th><th>note</th>"
            "</tr>\n";
      for (const study::ReproduceEntry* e : entries) {
        const std::string status = status_name(e->status);
        os << "<tr><td>" << html(e->id) << "</td><td class=\"num\">"
           << html(with_unit(e->paper, e->unit)) << "</td><td class=\"num\">"
           << html(with_unit(study::format_value(e->ours), e->unit)) << "</td><td class=\"status "
           << status << "\">" << status << "</td><td>" << html(e->note) << "</td></tr>\n";
      }
      os << "</table>\n";
    }
    if (with_figures) {
      for (const study::Figure& f : r.figures) {
        if (figure_section(f.id) != name) continue;
        os << "<figure id=\"" << html(f.id) << "\"><img src=\"figures/" << html(f.id)
           << ".svg\" alt=\"" << html(figure_label(f)) << "\"><figcaption><strong>"
           << html(figure_label(f)) << ".</strong> " << html(f.caption)
           << " Data: <a href=\"figures/" << html(f.id) << ".csv\">" << html(f.id)
           << ".csv</a>, <a href=\"figures/" << html(f.id) << ".png\">PNG</a>."
           << "</figcaption></figure>\n";
      }
    }
    os << "</section>\n";
  }
  os << "<section id=\"known-issues\">\n<h2>The paper's known inconsistencies</h2>\n<ul>\n";
  for (const study::PaperIssue& i : study::paper_known_issues()) {
    os << "<li><strong>" << html(i.title) << "</strong> (" << html(i.section)
       << "): " << html(i.text) << "</li>\n";
  }
  os << "</ul>\n</section>\n<section id=\"assumptions\">\n<h2>Assumptions</h2>\n<ul>\n";
  for (const auto& [key, text] : r.assumptions)
    os << "<li><strong>" << html(key) << "</strong>: " << html(text) << "</li>\n";
  os << "</ul>\n<p>hevctl " << html(version) << "</p>\n</section>\n";
  os << render_check_script("hevctl reproduce") << "</body>\n</html>\n";
  return os.str();
}

namespace {

nlohmann::json ours_json(const study::ReproduceValue& v) {
  if (const auto* x = std::get_if<double>(&v)) return number(*x);
  if (const auto* r = std::get_if<study::ValueRange>(&v)) {
    return nlohmann::json::array({number(r->min), number(r->max)});
  }
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  if (const auto* c = std::get_if<std::vector<double>>(&v)) return number_list(*c);
  return nullptr;
}

}  // namespace

nlohmann::json reproduce_results_json(const study::ReproduceResult& r, const std::string& version) {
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
  return {{"entries", entries}, {"assumptions", assumptions}, {"version", version}};
}

}  // namespace hevctl::report
