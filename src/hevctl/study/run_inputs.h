// SPDX-License-Identifier: GPL-3.0-or-later
// The typed inputs of a run that a person names in text: the speed profile, the road grade and
// the plant's parameters. Each is parsed once, at the edge, from the spelling `--profile`,
// `--grade` and `--params` take; below the parser nothing compares their text.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "hevctl/plant/parameters.h"
#include "hevctl/sim/cycles.h"
#include "hevctl/sim/profiles.h"

namespace hevctl::study {

/// The speed reference of a run (`--profile`).
struct ProfileSpec {
  enum class Kind {
    kPaper,         ///< "paper": the paper's speed profile (Fig. 8)
    kThrottleSine,  ///< "throttle-sine": Fig. 7's throttle-angle reference (throttle only)
    kCycle,         ///< "cycle:NAME": a standard drive cycle
    kFile,          ///< "FILE.csv": t,v_ref
  };
  Kind kind = Kind::kPaper;
  sim::DriveCycle cycle = sim::DriveCycle::kNedc;  ///< kCycle
  std::filesystem::path file;                      ///< kFile

  /// The drive cycle, or nullopt unless kind is kCycle.
  std::optional<sim::DriveCycle> drive_cycle() const {
    return kind == Kind::kCycle ? std::optional(cycle) : std::nullopt;
  }
  /// The spelling parse_profile() reads back to this spec.
  std::string text() const;
  /// The profile itself (a CSV file is read here; its errors name the file).
  sim::ReferenceProfile resolve() const;
  friend bool operator==(const ProfileSpec&, const ProfileSpec&) = default;
};

/// paper | throttle-sine | cycle:NAME | FILE.csv (an existing file). Throws core::OptionError
/// for key "profile" (for cycle:NAME, with the valid names).
ProfileSpec parse_profile(std::string_view text);

/// The road grade of a run (`--grade`).
struct GradeSpec {
  enum class Kind {
    kNone,      ///< "none": level road
    kConstant,  ///< "const:DEG"
    kRandom,    ///< "random:SEED": the paper's random grade (sim::GradeProfile::random)
    kFile,      ///< "FILE.csv": x,beta_deg
  };
  Kind kind = Kind::kConstant;
  double degrees = 10.0;       ///< kConstant, in (-90, 90)
  std::uint64_t seed = 0;      ///< kRandom
  std::filesystem::path file;  ///< kFile

  std::string text() const;
  /// The grade profile; `duration` is the random grade's length, s.
  sim::GradeProfile resolve(double duration) const;
  friend bool operator==(const GradeSpec&, const GradeSpec&) = default;
};

/// none | const:DEG | random:SEED | FILE.csv. Throws core::OptionError for key "grade".
GradeSpec parse_grade(std::string_view text);

/// The plant's parameters of a run (`--params`): where they come from, and their values.
struct ParameterChoice {
  enum class Kind {
    kNominal,  ///< "nominal": Table 1's nominal column
    kLower,    ///< "lower"
    kUpper,    ///< "upper"
    kSample,   ///< "sample:SEED": plant::sample_parameters(seed)
    kFile,     ///< "FILE.toml": plant::read_parameters_toml
    kGiven,    ///< set in memory (Python's dict, a study's own set); text() is "given"
  };
  Kind kind = Kind::kNominal;
  std::uint64_t seed = 0;      ///< kSample
  std::filesystem::path file;  ///< kFile
  plant::Parameters values = plant::nominal_parameters();

  std::string text() const;
  /// Parameters given in memory.
  static ParameterChoice given(const plant::Parameters& values);
};

/// nominal | lower | upper | sample:SEED | FILE.toml (read and validated here). Throws
/// core::OptionError for key "params", or the TOML reader's std::invalid_argument naming the
/// file.
ParameterChoice parse_parameter_choice(std::string_view text);

}  // namespace hevctl::study
