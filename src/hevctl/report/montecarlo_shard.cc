// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/montecarlo_shard.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/step_info.h"

namespace hevctl::report {

namespace {

// A double exactly: nlohmann writes finite doubles in their shortest round-trip form.
nlohmann::json exact(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

double read_exact(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  throw std::invalid_argument("'" + s + "' is not a number");
}

nlohmann::json vector_json(const std::vector<double>& x) {
  nlohmann::json a = nlohmann::json::array();
  for (const double v : x) a.push_back(exact(v));
  return a;
}

std::vector<double> read_vector(const nlohmann::json& j) {
  std::vector<double> x;
  for (const auto& v : j) x.push_back(read_exact(v));
  return x;
}

nlohmann::json header_json(const ShardHeader& h) {
  return {{"format", "hevctl montecarlo shard 1"},
          {"version", h.version},
          {"command", h.command},
          {"options", nlohmann::json::parse(h.options)},
          {"mode", h.mode},
          {"seed", h.seed},
          {"samples", h.samples},
          {"shards", h.shards},
          {"shard", h.shard},
          {"first", h.first},
          {"last", h.last},
          {"digest", h.digest}};
}

std::string document(const ShardHeader& h, nlohmann::json samples) {
  nlohmann::json j;
  j["header"] = header_json(h);
  j["samples"] = std::move(samples);
  return j.dump(1) + "\n";
}

}  // namespace

std::string fnv1a64_hex(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string shard_file_name(std::size_t shard, std::size_t shards) {
  return "shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".json";
}

std::string lti_shard_text(const ShardHeader& header,
                           const std::vector<study::LtiSample>& samples) {
  nlohmann::json a = nlohmann::json::array();
  for (const study::LtiSample& s : samples) {
    const study::LoopFigures& f = s.figures;
    a.push_back({{"index", s.index},
                 {"x", vector_json(s.x)},
                 {"stable", f.stable},
                 {"spectral_abscissa", exact(f.spectral_abscissa)},
                 {"overshoot_pct", exact(f.overshoot_pct)},
                 {"rise_time_s", exact(f.rise_time_s)},
                 {"settling_time_s", exact(f.settling_time_s)},
                 {"gain_margin_db", exact(f.gain_margin_db)},
                 {"phase_crossover_rad_s", exact(f.phase_crossover_rad_s)},
                 {"phase_margin_deg", exact(f.phase_margin_deg)},
                 {"gain_crossover_rad_s", exact(f.gain_crossover_rad_s)},
                 {"step_status", std::string(lti::to_string(f.step_status))}});
  }
  return document(header, std::move(a));
}

std::string nonlinear_shard_text(const ShardHeader& header,
                                 const std::vector<study::NonlinearSample>& samples) {
  nlohmann::json a = nlohmann::json::array();
  for (const study::NonlinearSample& s : samples) {
    a.push_back({{"index", s.index},
                 {"x", vector_json(s.x)},
                 {"ok", s.ok},
                 {"status", s.status},
                 {"iae", exact(s.iae)},
                 {"ise", exact(s.ise)},
                 {"overshoot_pct", exact(s.overshoot_pct)},
                 {"rise_time_s", exact(s.rise_time_s)},
                 {"settling_time_s", exact(s.settling_time_s)},
                 {"grade_seed", s.grade_seed},
                 {"rmsse_mps", exact(s.rmsse_mps)},
                 {"dr_pct", exact(s.dr_pct)},
                 {"ascr_pct", exact(s.ascr_pct)},
                 {"trace_violations", exact(s.trace_violations)}});
  }
  return document(header, std::move(a));
}

ShardFile read_shard(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("merge: cannot read shard file " + where);
  std::stringstream ss;
  ss << in.rdbuf();
  ShardFile f;
  f.path = path;
  try {
    const nlohmann::json j = nlohmann::json::parse(ss.str());
    const nlohmann::json& h = j.at("header");
    if (h.at("format") != "hevctl montecarlo shard 1") {
      throw std::invalid_argument("not a hevctl montecarlo shard");
    }
    ShardHeader& r = f.header;
    r.version = h.at("version").get<std::string>();
    r.command = h.at("command").get<std::string>();
    r.options = h.at("options").dump();
    r.mode = h.at("mode").get<std::string>();
    r.seed = h.at("seed").get<std::uint64_t>();
    r.samples = h.at("samples").get<std::size_t>();
    r.shards = h.at("shards").get<std::size_t>();
    r.shard = h.at("shard").get<std::size_t>();
    r.first = h.at("first").get<std::size_t>();
    r.last = h.at("last").get<std::size_t>();
    r.digest = h.at("digest").get<std::string>();
    if (r.digest != fnv1a64_hex(r.options)) {
      throw std::invalid_argument("its digest does not match its options (edited?)");
    }
    const nlohmann::json& samples = j.at("samples");
    if (samples.size() != r.last - r.first) {
      throw std::invalid_argument("it holds " + std::to_string(samples.size()) +
                                  " samples, its range [" + std::to_string(r.first) + ", " +
                                  std::to_string(r.last) + ") " + std::to_string(r.last - r.first));
    }
    std::size_t expected = r.first;
    for (const auto& s : samples) {
      const std::size_t index = s.at("index").get<std::size_t>();
      if (index != expected++) throw std::invalid_argument("sample indices out of order");
      if (r.mode == "lti") {
        study::LtiSample x;
        x.index = index;
        x.x = read_vector(s.at("x"));
        study::LoopFigures& fig = x.figures;
        fig.stable = s.at("stable").get<bool>();
        fig.spectral_abscissa = read_exact(s.at("spectral_abscissa"));
        fig.overshoot_pct = read_exact(s.at("overshoot_pct"));
        fig.rise_time_s = read_exact(s.at("rise_time_s"));
        fig.settling_time_s = read_exact(s.at("settling_time_s"));
        fig.gain_margin_db = read_exact(s.at("gain_margin_db"));
        fig.phase_crossover_rad_s = read_exact(s.at("phase_crossover_rad_s"));
        fig.phase_margin_deg = read_exact(s.at("phase_margin_deg"));
        fig.gain_crossover_rad_s = read_exact(s.at("gain_crossover_rad_s"));
        fig.step_status = core::parse_name(lti::kStepStatusNames,
                                           s.at("step_status").get<std::string>(), "step status");
        f.lti.push_back(std::move(x));
      } else if (r.mode == "nonlinear") {
        study::NonlinearSample x;
        x.index = index;
        x.x = read_vector(s.at("x"));
        x.ok = s.at("ok").get<bool>();
        x.status = s.at("status").get<std::string>();
        x.iae = read_exact(s.at("iae"));
        x.ise = read_exact(s.at("ise"));
        x.overshoot_pct = read_exact(s.at("overshoot_pct"));
        x.rise_time_s = read_exact(s.at("rise_time_s"));
        x.settling_time_s = read_exact(s.at("settling_time_s"));
        x.grade_seed = s.at("grade_seed").get<std::uint64_t>();
        x.rmsse_mps = read_exact(s.at("rmsse_mps"));
        x.dr_pct = read_exact(s.at("dr_pct"));
        x.ascr_pct = read_exact(s.at("ascr_pct"));
        x.trace_violations = read_exact(s.at("trace_violations"));
        f.nonlinear.push_back(std::move(x));
      } else {
        throw std::invalid_argument("unknown mode '" + r.mode + "'");
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("merge: " + where + " is not a readable shard file (" +
                                std::string(e.what()) + ")");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("merge: " + where + ": " + e.what());
  }
  return f;
}

}  // namespace hevctl::report
