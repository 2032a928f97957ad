// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/controller_file.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hevctl/core/limits.h"
#include "hevctl/study/controller_spec.h"

namespace hevctl::study {

namespace {

Eigen::MatrixXd matrix_from_json(const nlohmann::json& j, const std::string& path,
                                 const char* name) {
  if (!j.contains(name) || !j.at(name).is_array()) {
    throw std::invalid_argument("controller file '" + core::excerpt(path) + "': realization." +
                                name + " must be an array of rows");
  }
  const nlohmann::json& rows = j.at(name);
  const auto n_rows = static_cast<Eigen::Index>(rows.size());
  Eigen::Index n_cols = -1;
  Eigen::MatrixXd m;
  for (Eigen::Index i = 0; i < n_rows; ++i) {
    const nlohmann::json& row = rows.at(static_cast<std::size_t>(i));
    if (!row.is_array()) {
      throw std::invalid_argument("controller file '" + core::excerpt(path) + "': realization." +
                                  name + " row " + std::to_string(i) + " is not an array");
    }
    if (n_cols < 0) {
      n_cols = static_cast<Eigen::Index>(row.size());
      m.resize(n_rows, n_cols);
    } else if (static_cast<Eigen::Index>(row.size()) != n_cols) {
      throw std::invalid_argument("controller file '" + core::excerpt(path) + "': realization." +
                                  name + " has rows of different lengths");
    }
    for (Eigen::Index k = 0; k < n_cols; ++k) {
      const nlohmann::json& x = row.at(static_cast<std::size_t>(k));
      if (!x.is_number()) {
        throw std::invalid_argument("controller file '" + core::excerpt(path) + "': realization." +
                                    name + " has a non-numeric entry");
      }
      m(i, k) = x.get<double>();
    }
  }
  return m;
}

// nlohmann's message without its "[json.exception.NAME.ID] " prefix.
std::string without_id(const char* what) {
  std::string_view w(what);
  if (w.starts_with("[json.exception.")) {
    const std::size_t end = w.find("] ");
    if (end != std::string_view::npos) w.remove_prefix(end + 2);
  }
  return std::string(w);
}

}  // namespace

lti::StateSpace controller_from_json(std::string_view text, const std::string& path) {
  const std::string where = "controller file '" + core::excerpt(path) + "'";
  nlohmann::json doc;
  // The parser's callback keeps the path of keys to the value being read (for a number out
  // of double range, which nlohmann reports without it) and bounds the nesting depth.
  std::vector<std::string> keys;
  const auto track = [&](int d, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start || event == Event::array_start) {
      if (d >= core::kMaxJsonDepth) {
        throw std::invalid_argument(where + ": nested deeper than " +
                                    std::to_string(core::kMaxJsonDepth) +
                                    " levels (core::kMaxJsonDepth); a controller file has 4");
      }
      if (event == Event::object_start) keys.emplace_back();
    } else if (event == Event::object_end) {
      if (!keys.empty()) keys.pop_back();
    } else if (event == Event::key && !keys.empty()) {
      keys.back() = parsed.get<std::string>();
    }
    return true;
  };
  // The whole path is excerpted, not each key: 16 levels of 100-character keys would make a
  // 1600-character line (the controller_file fuzzer found one).
  const auto key_path = [&] {
    std::string p;
    for (const std::string& k : keys) {
      if (!k.empty()) p += (p.empty() ? "" : ".") + k;
    }
    return p.empty() ? std::string("the document") : core::excerpt(p);
  };
  try {
    doc = nlohmann::json::parse(text.begin(), text.end(), track);
  } catch (const nlohmann::json::out_of_range& e) {
    // 406: a number beyond double range (1e999), the only out_of_range the parser throws.
    throw std::invalid_argument(where + ": " + key_path() + ": a number beyond double range (" +
                                core::excerpt(without_id(e.what())) + ")");
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(where + ": not JSON (" + core::excerpt(without_id(e.what())) + ")");
  }
  if (!doc.is_object() || !doc.contains("realization") || !doc.at("realization").is_object()) {
    throw std::invalid_argument("controller file '" + core::excerpt(path) +
                                "': no \"realization\" object (write it with hevctl hinf --out "
                                "or hevctl reduce --out)");
  }
  const nlohmann::json& r = doc.at("realization");
  Eigen::MatrixXd a = matrix_from_json(r, path, "a");
  Eigen::MatrixXd b = matrix_from_json(r, path, "b");
  Eigen::MatrixXd c = matrix_from_json(r, path, "c");
  Eigen::MatrixXd d = matrix_from_json(r, path, "d");
  // A static gain has no states: a, b, c may be empty arrays.
  const Eigen::Index n = a.rows();
  if (n == 0) {
    a.resize(0, 0);
    b.resize(0, d.cols());
    c.resize(d.rows(), 0);
  }
  try {
    return lti::StateSpace(a, b, c, d);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("controller file '" + core::excerpt(path) + "': " + e.what());
  }
}

lti::StateSpace read_controller_file(const std::string& path) {
  return controller_from_json(core::read_text_file(path, "controller file"), path);
}

}  // namespace hevctl::study
