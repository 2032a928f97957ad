// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/run_inputs.h"

#include <cmath>
#include <system_error>

#include "hevctl/core/fields.h"
#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/core/name_table.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::study {

namespace {

// Whether `spec` names an existing file system entry; false, not an exception, for a name
// the file system refuses (ENAMETOOLONG was exit 1, "filesystem error").
bool path_exists(std::string_view spec) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::path(spec), ec);
}

std::string quoted(std::string_view text) { return "'" + core::excerpt(text) + "'"; }

// The keyword spellings; anything else is a prefix form or a file.
constexpr core::NameTable<ProfileSpec::Kind, 2> kProfileKeywords = {{
    {ProfileSpec::Kind::kPaper, "paper"},
    {ProfileSpec::Kind::kThrottleSine, "throttle-sine"},
}};
constexpr core::NameTable<GradeSpec::Kind, 1> kGradeKeywords = {{{GradeSpec::Kind::kNone, "none"}}};
constexpr core::NameTable<ParameterChoice::Kind, 3> kParameterKeywords = {{
    {ParameterChoice::Kind::kNominal, "nominal"},
    {ParameterChoice::Kind::kLower, "lower"},
    {ParameterChoice::Kind::kUpper, "upper"},
}};

}  // namespace

// --- profile --------------------------------------------------------------------------------

std::string ProfileSpec::text() const {
  switch (kind) {
    case Kind::kPaper:
    case Kind::kThrottleSine:
      return std::string(core::name_of(kProfileKeywords, kind));
    case Kind::kCycle:
      return "cycle:" + std::string(sim::to_string(cycle));
    case Kind::kFile:
      return file.string();
  }
  return {};
}

sim::ReferenceProfile ProfileSpec::resolve() const {
  switch (kind) {
    case Kind::kPaper:
      return sim::paper_drive_profile();
    case Kind::kThrottleSine:
      return sim::throttle_sine_reference();
    case Kind::kCycle:
      return sim::drive_cycle(cycle);
    case Kind::kFile:
      return sim::read_speed_profile_csv(file);
  }
  return sim::paper_drive_profile();
}

ProfileSpec parse_profile(std::string_view text) {
  ProfileSpec p;
  constexpr std::string_view kCycle = "cycle:";
  if (const auto keyword = core::lookup_name(kProfileKeywords, text)) {
    p.kind = *keyword;
    return p;
  }
  if (text.starts_with(kCycle)) {
    p.kind = ProfileSpec::Kind::kCycle;
    try {
      p.cycle = sim::parse_drive_cycle(text.substr(kCycle.size()));
    } catch (const std::invalid_argument& e) {
      throw core::OptionError("profile", quoted(text) + ": " + e.what());
    }
    return p;
  }
  if (!path_exists(text)) {
    throw core::OptionError(
        "profile", quoted(text) + ": expected paper, throttle-sine, cycle:NAME (" +
                       core::joined_names(sim::kDriveCycleNames) + ") or a CSV file (t,v_ref)");
  }
  p.kind = ProfileSpec::Kind::kFile;
  p.file = std::filesystem::path(std::string(text));
  return p;
}

// --- grade ----------------------------------------------------------------------------------

std::string GradeSpec::text() const {
  switch (kind) {
    case Kind::kNone:
      return std::string(core::name_of(kGradeKeywords, kind));
    case Kind::kConstant:
      return "const:" + core::format_value(degrees);
    case Kind::kRandom:
      return "random:" + std::to_string(seed);
    case Kind::kFile:
      return file.string();
  }
  return {};
}

sim::GradeProfile GradeSpec::resolve(double duration) const {
  switch (kind) {
    case Kind::kNone:
      return sim::GradeProfile::none();
    case Kind::kConstant:
      return sim::GradeProfile::constant_deg(degrees);
    case Kind::kRandom: {
      sim::RandomGradeOptions o;
      o.duration_s = duration;
      return sim::GradeProfile::random(seed, o);
    }
    case Kind::kFile:
      return sim::read_grade_csv(file);
  }
  return sim::GradeProfile::none();
}

GradeSpec parse_grade(std::string_view text) {
  GradeSpec g;
  if (core::lookup_name(kGradeKeywords, text)) {
    g.kind = GradeSpec::Kind::kNone;
    return g;
  }
  if (text.starts_with("const:")) {
    const std::optional<double> deg = core::parse_double(text.substr(6));
    if (!deg || !std::isfinite(*deg)) {
      throw core::OptionError("grade",
                              "const:DEG: " + quoted(text.substr(6)) + " is not a finite number");
    }
    if (!(std::abs(*deg) < 90.0)) {
      throw core::OptionError(
          "grade", quoted(text) + ": a grade must lie strictly between -90 and 90 degrees");
    }
    g.kind = GradeSpec::Kind::kConstant;
    g.degrees = *deg;
    return g;
  }
  if (text.starts_with("random:")) {
    const std::optional<std::uint64_t> seed = unsigned_number(text.substr(7));
    if (!seed) {
      throw core::OptionError(
          "grade", quoted(text) + ": expected random:SEED with SEED a non-negative integer");
    }
    g.kind = GradeSpec::Kind::kRandom;
    g.seed = *seed;
    return g;
  }
  if (!path_exists(text)) {
    throw core::OptionError("grade",
                            quoted(text) + ": expected none, const:DEG, random:SEED or a CSV file");
  }
  g.kind = GradeSpec::Kind::kFile;
  g.file = std::filesystem::path(std::string(text));
  return g;
}

// --- parameters -----------------------------------------------------------------------------

std::string ParameterChoice::text() const {
  switch (kind) {
    case Kind::kNominal:
    case Kind::kLower:
    case Kind::kUpper:
      return std::string(core::name_of(kParameterKeywords, kind));
    case Kind::kSample:
      return "sample:" + std::to_string(seed);
    case Kind::kFile:
      return file.string();
    case Kind::kGiven:
      return "given";
  }
  return {};
}

ParameterChoice ParameterChoice::given(const plant::Parameters& values) {
  ParameterChoice c;
  c.kind = Kind::kGiven;
  c.values = values;
  return c;
}

ParameterChoice parse_parameter_choice(std::string_view text) {
  ParameterChoice c;
  if (const auto keyword = core::lookup_name(kParameterKeywords, text)) {
    c.kind = *keyword;
    c.values = c.kind == ParameterChoice::Kind::kLower   ? plant::lower_parameters()
               : c.kind == ParameterChoice::Kind::kUpper ? plant::upper_parameters()
                                                         : plant::nominal_parameters();
    return c;
  }
  if (text.starts_with("sample:")) {
    const std::optional<std::uint64_t> seed = unsigned_number(text.substr(7));
    if (!seed) {
      throw core::OptionError(
          "params", quoted(text) + ": expected sample:SEED with SEED a non-negative integer");
    }
    c.kind = ParameterChoice::Kind::kSample;
    c.seed = *seed;
    c.values = plant::sample_parameters(*seed);
    return c;
  }
  if (text.empty()) throw core::OptionError("params", ": empty value");
  if (!path_exists(text)) {
    throw core::OptionError(
        "params", quoted(text) + ": expected nominal, lower, upper, sample:SEED or a TOML file");
  }
  c.kind = ParameterChoice::Kind::kFile;
  c.file = std::filesystem::path(std::string(text));
  c.values = plant::read_parameters_toml(c.file);
  return c;
}

}  // namespace hevctl::study
