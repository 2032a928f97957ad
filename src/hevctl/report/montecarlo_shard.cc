// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/montecarlo_shard.h"

#include <dlfcn.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/step_info.h"

namespace hevctl::report {

namespace {

constexpr const char* kFormat = "hevctl montecarlo shard 2";
// The longest string a shard file holds (the scenario's TOML is a few kB).
constexpr std::size_t kMaxShardString = std::size_t{1} << 20;

// A double exactly: nlohmann writes finite doubles in their shortest round-trip form.
nlohmann::json exact(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

std::invalid_argument bad(const std::string& what) { return std::invalid_argument(what); }

double read_exact(const nlohmann::json& j, const char* key) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw bad(std::string(key) + " " + clipped(j.dump()) + " is not a number");
}

const nlohmann::json& field(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) throw bad(std::string("no \"") + key + "\"");
  return *it;
}

double number_field(const nlohmann::json& j, const char* key) {
  return read_exact(field(j, key), key);
}

std::uint64_t unsigned_field(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = field(j, key);
  if (!v.is_number_unsigned()) {
    throw bad(std::string(key) + " " + clipped(v.dump()) + ": expected a non-negative integer");
  }
  return v.get<std::uint64_t>();
}

std::string string_field(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = field(j, key);
  if (!v.is_string()) throw bad(std::string(key) + " " + clipped(v.dump()) + ": expected a string");
  return v.get<std::string>();
}

bool bool_field(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = field(j, key);
  if (!v.is_boolean())
    throw bad(std::string(key) + " " + clipped(v.dump()) + ": expected true or false");
  return v.get<bool>();
}

nlohmann::json vector_json(const std::vector<double>& x) {
  nlohmann::json a = nlohmann::json::array();
  for (const double v : x) a.push_back(exact(v));
  return a;
}

std::vector<double> read_vector(const nlohmann::json& j, const char* key) {
  const nlohmann::json& a = field(j, key);
  if (!a.is_array()) throw bad(std::string(key) + ": expected an array");
  std::vector<double> x;
  x.reserve(a.size());
  for (const auto& v : a) x.push_back(read_exact(v, key));
  return x;
}

nlohmann::json header_json(const ShardHeader& h, const std::string& checksum) {
  return {{"format", kFormat},
          {"version", h.version},
          {"command", h.command},
          {"options", nlohmann::json::parse(h.options)},
          {"mode", std::string(study::to_string(h.mode))},
          {"seed", h.seed},
          {"samples", h.samples},
          {"shards", h.shards},
          {"shard", h.shard},
          {"first", h.first},
          {"last", h.last},
          {"inputs", h.inputs},
          {"numerics", h.numerics},
          {"digest", h.digest},
          {"samples_checksum", checksum}};
}

// The samples' checksum: FNV-1a-64 over the header's digest, the shard's place and each
// sample's compact JSON in order (what the reader re-dumps from the values it parsed).
class SampleChecksum {
 public:
  explicit SampleChecksum(const ShardHeader& h) {
    fnv_.update(h.digest + " " + std::to_string(h.shard) + " " + std::to_string(h.first) + " " +
                std::to_string(h.last) + "\n");
  }
  void add(const nlohmann::json& sample) {
    fnv_.update(sample.dump());
    fnv_.update("\n");
  }
  std::string hex() const { return fnv_.hex(); }

 private:
  Fnv1a64 fnv_;
};

std::string document(const ShardHeader& h, nlohmann::json samples, const std::string& checksum) {
  nlohmann::json j;
  j["header"] = header_json(h, checksum);
  j["samples"] = std::move(samples);
  return j.dump(1) + "\n";
}

// The nonlinear samples' doubles, in the order they are read (kLoopFigureFields: the LTI ones).
constexpr std::pair<const char*, double study::NonlinearSample::*> kNonlinearFields[] = {
    {"iae", &study::NonlinearSample::iae},
    {"ise", &study::NonlinearSample::ise},
    {"overshoot_pct", &study::NonlinearSample::overshoot_pct},
    {"rise_time_s", &study::NonlinearSample::rise_time_s},
    {"settling_time_s", &study::NonlinearSample::settling_time_s},
    {"rmsse_mps", &study::NonlinearSample::rmsse_mps},
    {"dr_pct", &study::NonlinearSample::dr_pct},
    {"ascr_pct", &study::NonlinearSample::ascr_pct},
    {"trace_violations", &study::NonlinearSample::trace_violations}};

// Each of `fields` (key, member) of `figures` into j, exactly.
template <class Figures, class Fields>
void put_exact(nlohmann::json& j, const Figures& figures, const Fields& fields) {
  for (const auto& [key, member] : fields) j[key] = exact(figures.*member);
}

template <class Figures, class Fields>
void read_exact_fields(const nlohmann::json& j, Figures& figures, const Fields& fields) {
  for (const auto& [key, member] : fields) figures.*member = number_field(j, key);
}

nlohmann::json lti_sample_json(const study::LtiSample& s) {
  nlohmann::json j = {{"index", s.index},
                      {"x", vector_json(s.x)},
                      {"stable", s.figures.stable},
                      {"step_status", std::string(lti::to_string(s.figures.step_status))}};
  put_exact(j, s.figures, kLoopFigureFields);
  return j;
}

nlohmann::json nonlinear_sample_json(const study::NonlinearSample& s) {
  nlohmann::json j = {
      {"index", s.index},   {"x", vector_json(s.x)},      {"ok", s.ok},
      {"status", s.status}, {"grade_seed", s.grade_seed}, {"speed", vector_json(s.speed)}};
  put_exact(j, s, kNonlinearFields);
  return j;
}

template <class Sample>
std::string shard_text(const ShardHeader& header, const std::vector<Sample>& samples,
                       nlohmann::json (*sample_json)(const Sample&)) {
  nlohmann::json a = nlohmann::json::array();
  SampleChecksum sum(header);
  for (const Sample& s : samples) {
    a.push_back(sample_json(s));
    sum.add(a.back());
  }
  return document(header, std::move(a), sum.hex());
}

// The library that defines `symbol` in this process, by its real path.
std::string library_of(const char* symbol) {
  void* address = ::dlsym(RTLD_DEFAULT, symbol);
  if (address == nullptr) return "(no " + std::string(symbol) + ")";
  Dl_info info{};
  if (::dladdr(address, &info) == 0 || info.dli_fname == nullptr) return "(unknown)";
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? std::string(info.dli_fname) : real.string();
}

}  // namespace

void Fnv1a64::update(std::string_view text) {
  for (const char c : text) {
    h_ ^= static_cast<unsigned char>(c);
    h_ *= 0x100000001b3ULL;
  }
}

std::string Fnv1a64::hex() const {
  std::array<char, 17> buf{};
  std::snprintf(buf.data(), buf.size(), "%016llx", static_cast<unsigned long long>(h_));
  return buf.data();
}

std::string fnv1a64_hex(std::string_view text) {
  Fnv1a64 f;
  f.update(text);
  return f.hex();
}

std::string fnv1a64_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument("'" + clipped(path.string()) + "' is not a readable regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read '" + clipped(path.string()) + "'");
  Fnv1a64 f;
  std::array<char, 65536> block{};
  while (in) {
    in.read(block.data(), block.size());
    f.update(std::string_view(block.data(), static_cast<std::size_t>(in.gcount())));
  }
  return f.hex();
}

std::string shard_digest(const ShardHeader& h) {
  const nlohmann::json shared = {
      {"version", h.version},  {"options", h.options},
      {"command", h.command},  {"mode", std::string(study::to_string(h.mode))},
      {"seed", h.seed},        {"samples", h.samples},
      {"shards", h.shards},    {"inputs", h.inputs},
      {"numerics", h.numerics}};
  return fnv1a64_hex(shared.dump());
}

std::string numerical_libraries() {
  std::string s = "BLAS " + library_of("dgemm_") + "; LAPACK " + library_of("dgeev_");
  using Config = char* (*)();
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): dlsym's documented use
  const auto config = reinterpret_cast<Config>(::dlsym(RTLD_DEFAULT, "openblas_get_config"));
  if (config != nullptr) s += "; " + std::string(config());
  return s;
}

std::string clipped(std::string_view text, std::size_t max) {
  return study::clipped_text(text, max);
}

void check_inputs_unchanged(const ShardHeader& h, const std::string& source) {
  for (const auto& [name, digest] : h.inputs) {
    std::string now;
    try {
      now = fnv1a64_file(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("merge: the shards' input file '" + clipped(name) + "' (" +
                                  clipped(source) + ") cannot be read here (" + e.what() +
                                  "): merge where the shards ran, or give them absolute paths");
    }
    if (now != digest) {
      std::string message = "merge: '" + clipped(name);
      message += "' has changed since the shards ran (FNV-1a-64 " + digest;
      message += " in " + clipped(source);
      message += ", " + now + " now)";
      throw std::invalid_argument(message);
    }
  }
}

std::string shard_file_name(std::size_t shard, std::size_t shards) {
  return "shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".json";
}

std::string lti_shard_text(const ShardHeader& header,
                           const std::vector<study::LtiSample>& samples) {
  return shard_text(header, samples, &lti_sample_json);
}

std::string nonlinear_shard_text(const ShardHeader& header,
                                 const std::vector<study::NonlinearSample>& samples) {
  return shard_text(header, samples, &nonlinear_sample_json);
}

namespace {

ShardHeader parse_header(const nlohmann::json& h, const ShardLimits& limits) {
  if (!h.is_object()) throw bad("its header is not an object");
  const nlohmann::json& format = field(h, "format");
  if (format != kFormat) {
    throw bad("not a shard of this hevctl (format " + clipped(format.dump()) + ", expected \"" +
              kFormat + "\": re-run the shard)");
  }
  ShardHeader r;
  r.version = string_field(h, "version");
  r.command = string_field(h, "command");
  const nlohmann::json& options = field(h, "options");
  if (!options.is_object()) throw bad("its options are not an object");
  r.options = options.dump();
  const std::string mode = string_field(h, "mode");
  if (!core::is_name(study::kMonteCarloModeNames, mode)) {
    throw bad("mode '" + clipped(mode) + "': expected lti or nonlinear");
  }
  r.mode = core::parse_name(study::kMonteCarloModeNames, mode, "mode");
  r.seed = unsigned_field(h, "seed");
  r.samples = unsigned_field(h, "samples");
  r.shards = unsigned_field(h, "shards");
  r.shard = unsigned_field(h, "shard");
  r.first = unsigned_field(h, "first");
  r.last = unsigned_field(h, "last");
  if (r.samples == 0 || r.samples > kMaxCampaignSamples) {
    throw bad("samples " + std::to_string(r.samples) + ": expected 1 to " +
              std::to_string(kMaxCampaignSamples));
  }
  if (r.shards == 0 || r.shards > kMaxShards || r.shards > r.samples) {
    throw bad("shards " + std::to_string(r.shards) + ": expected 1 to min(samples, " +
              std::to_string(kMaxShards) + ")");
  }
  if (r.shard >= r.shards) {
    throw bad("shard " + std::to_string(r.shard) + " of " + std::to_string(r.shards) +
              ": expected 0 <= shard < shards");
  }
  const auto [first, last] = study::shard_range(r.samples, r.shard, r.shards);
  if (r.first != first || r.last != last) {
    throw bad("range [" + std::to_string(r.first) + ", " + std::to_string(r.last) +
              ") is not shard " + std::to_string(r.shard) + "/" + std::to_string(r.shards) +
              "'s [" + std::to_string(first) + ", " + std::to_string(last) + ") of " +
              std::to_string(r.samples) + " samples");
  }
  if (last - first > limits.max_samples) {
    throw bad("its " + std::to_string(last - first) + " samples exceed the limit of " +
              std::to_string(limits.max_samples) + " (--max-mc-samples)");
  }
  if (field(options, "mode") != std::string(study::to_string(r.mode)) ||
      field(options, "seed") != std::to_string(r.seed) ||
      field(options, "samples") != std::to_string(r.samples)) {
    throw bad("its mode, seed or samples disagree with its options");
  }
  const nlohmann::json& inputs = field(h, "inputs");
  if (!inputs.is_object()) throw bad("its inputs are not an object");
  for (const auto& [name, digest] : inputs.items()) {
    if (!digest.is_string()) throw bad("input '" + clipped(name) + "': expected a digest");
    r.inputs.emplace(name, digest.get<std::string>());
  }
  r.numerics = string_field(h, "numerics");
  r.digest = string_field(h, "digest");
  if (r.digest != shard_digest(r)) {
    throw bad("its digest does not match its header (edited?)");
  }
  return r;
}

// A sample's index and point x (with `dimension` parameters).
template <class Sample>
Sample read_point(const nlohmann::json& s, std::size_t index, std::size_t dimension) {
  Sample x;
  x.index = index;
  x.x = read_vector(s, "x");
  if (x.x.size() != dimension) {
    throw bad("sample " + std::to_string(index) + " has " + std::to_string(x.x.size()) +
              " parameters, expected " + std::to_string(dimension));
  }
  return x;
}

study::LtiSample lti_sample(const nlohmann::json& s, std::size_t index, std::size_t dimension) {
  auto x = read_point<study::LtiSample>(s, index, dimension);
  study::LoopFigures& fig = x.figures;
  fig.stable = bool_field(s, "stable");
  read_exact_fields(s, fig, kLoopFigureFields);
  const std::string status = string_field(s, "step_status");
  if (!core::is_name(lti::kStepStatusNames, status)) {
    throw bad("step_status '" + clipped(status) + "': expected " +
              core::joined_names(lti::kStepStatusNames));
  }
  fig.step_status = core::parse_name(lti::kStepStatusNames, status, "step status");
  return x;
}

study::NonlinearSample nonlinear_sample(const nlohmann::json& s, std::size_t index,
                                        std::size_t dimension) {
  auto x = read_point<study::NonlinearSample>(s, index, dimension);
  x.ok = bool_field(s, "ok");
  x.status = string_field(s, "status");
  if (x.status.empty() || x.status.size() > 64 ||
      x.status.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") != std::string::npos) {
    throw bad("status '" + clipped(x.status) + "': expected a status name");
  }
  read_exact_fields(s, x, kNonlinearFields);
  x.grade_seed = unsigned_field(s, "grade_seed");
  x.speed = read_vector(s, "speed");
  return x;
}

}  // namespace

ShardFile read_shard(const std::filesystem::path& path, const ShardLimits& limits) {
  const std::string where = clipped(path.string(), 200);
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) {
    throw std::invalid_argument("merge: cannot read shard file " + where);
  }
  if (!std::filesystem::is_regular_file(st)) {
    throw std::invalid_argument("merge: " + where + " is not a regular file (a shard file is)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("merge: cannot read shard file " + where);
  ShardFile f = read_shard(in, where, limits);
  f.source = path.string();
  return f;
}

ShardFile read_shard(std::istream& in, const std::string& where, const ShardLimits& limits) {
  ShardFile f;
  f.source = where;
  using Event = nlohmann::json::parse_event_t;
  bool have_header = false;
  bool have_samples = false;
  std::string top_key;
  std::optional<SampleChecksum> sum;
  std::string recorded;
  std::size_t count = 0;
  const auto callback = [&](int depth, Event e, nlohmann::json& parsed) -> bool {
    if ((e == Event::object_start || e == Event::array_start) && depth > kMaxShardDepth) {
      throw bad("nested deeper than " + std::to_string(kMaxShardDepth) + " levels");
    }
    if (e == Event::value && parsed.is_string() &&
        parsed.get_ref<const std::string&>().size() > kMaxShardString) {
      throw bad("a string of " + std::to_string(parsed.get_ref<const std::string&>().size()) +
                " bytes (at most " + std::to_string(kMaxShardString) + ")");
    }
    if (depth == 1 && e == Event::key) {
      top_key = parsed.get<std::string>();
      if (top_key == "header" && have_header) throw bad("two headers");
      if (top_key == "samples") {
        if (!have_header) throw bad("its samples come before its header");
        if (have_samples) throw bad("two sample lists");
        have_samples = true;
      }
      return true;
    }
    if (top_key == "samples" && depth == 1 && (e == Event::object_start || e == Event::value)) {
      throw bad("its samples are not a list");
    }
    if (depth == 1 && e == Event::object_end && top_key == "header") {
      f.header = parse_header(parsed, limits);
      recorded = string_field(parsed, "samples_checksum");
      sum.emplace(f.header);
      have_header = true;
      return true;
    }
    if (top_key == "samples" && depth == 2) {
      if (e == Event::value || e == Event::array_start) throw bad("a sample is not an object");
      if (e == Event::object_end) {
        const ShardHeader& h = f.header;
        if (count >= h.last - h.first) {
          throw bad("more samples than its range [" + std::to_string(h.first) + ", " +
                    std::to_string(h.last) + ")");
        }
        const std::size_t index = h.first + count;
        if (unsigned_field(parsed, "index") != index) {
          throw bad("sample " + std::to_string(count) + " has index " +
                    clipped(field(parsed, "index").dump()) + ", expected " + std::to_string(index));
        }
        if (h.mode == study::MonteCarloMode::kLti) {
          f.lti.push_back(lti_sample(parsed, index, limits.dimension));
        } else {
          f.nonlinear.push_back(nonlinear_sample(parsed, index, limits.dimension));
        }
        sum->add(parsed);
        ++count;
        return false;  // converted: not kept in the document
      }
    }
    return true;
  };
  try {
    const nlohmann::json j = nlohmann::json::parse(in, callback);
    if (!j.is_object() || !have_header) throw bad("not a hevctl montecarlo shard (no header)");
    if (!have_samples) throw bad("no samples");
    const ShardHeader& h = f.header;
    if (count != h.last - h.first) {
      throw bad("it holds " + std::to_string(count) + " samples, its range [" +
                std::to_string(h.first) + ", " + std::to_string(h.last) + ") " +
                std::to_string(h.last - h.first));
    }
    if (sum->hex() != recorded) {
      throw bad("its samples do not match their checksum (edited or damaged)");
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("merge: " + where + " is not a readable shard file (" +
                                clipped(e.what(), 160) + ")");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("merge: " + where + ": " + clipped(e.what(), 200));
  }
  return f;
}

}  // namespace hevctl::report
