// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The one adapter between hevctl and fuzzylite 6 (Rada-Vilela, "The FuzzyLite Libraries for
// Fuzzy Logic Control", 2018, https://fuzzylite.com): a fuzzy inference system read from
// fuzzylite's FLL or MATLAB's FIS text, evaluated on doubles, written back as FLL or FIS.
// No fuzzylite header is included here; every fuzzylite exception is translated into
// FuzzyRuleBaseError (bad input: the text, the file, the rule base) or FuzzyEvaluationError
// (a failure while evaluating), each quoting what was being read or evaluated.

#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hevctl::control {

/// A rule base that cannot be read or is not ready for inference (syntax error, unknown term
/// or operator, missing variable, no rule block, a missing file). The message names the source
/// (file name) and quotes fuzzylite's diagnosis.
class FuzzyRuleBaseError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Inference failed on given inputs (fuzzylite threw, or an output came out NaN although the
/// rule base defines a default). The message quotes the inputs.
class FuzzyEvaluationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An input or output variable of a fuzzy inference system.
struct FuzzyVariable {
  std::string name;
  double minimum = 0.0;  ///< universe of discourse [minimum, maximum]
  double maximum = 0.0;
  std::vector<std::string> terms;  ///< linguistic terms, in file order
};

/// One proposition "variable is term" (hedges are not supported in FuzzyRule; see rules()).
struct FuzzyProposition {
  std::string variable;
  std::string term;
};

/// A rule "if a1 is t1 and a2 is t2 ... then c1 is u1 and c2 is u2 ...".
struct FuzzyRule {
  std::string text;                          ///< as fuzzylite writes it
  std::vector<FuzzyProposition> antecedent;  ///< the conjuncts; empty unless pure "and"
  std::vector<FuzzyProposition> consequent;  ///< the conclusions
  double weight = 1.0;
  std::string rule_block;
};

/// The file formats read and written.
enum class FuzzyFormat {
  kFll,  ///< fuzzylite language (.fll)
  kFis,  ///< MATLAB Fuzzy Logic Toolbox (.fis)
};

/// A fuzzy inference system (fuzzylite::Engine behind a pointer): a regular value type —
/// copying makes an independent engine (fuzzylite's engines keep the last inputs and outputs,
/// so evaluate() is not const and one object must not be shared between threads).
///
/// When no rule fires for an output, fuzzylite returns that output's `default` value; a file
/// that leaves it undefined (NaN, e.g. every FIS file, which has no such field) gets the
/// midpoint of the output's range, which is what MATLAB's evalfis returns in that case.
class FuzzyInferenceSystem {
 public:
  /// Parses `text` (FLL or FIS); `source` names it in error messages. Throws
  /// FuzzyRuleBaseError for a syntax error or a system that is not ready (fuzzylite's
  /// Engine::isReady status is quoted), or with no input, no output or no rule.
  static FuzzyInferenceSystem from_text(std::string_view text, FuzzyFormat format,
                                        std::string_view source = "<text>");
  /// Reads a file, the format chosen by its extension (.fll or .fis, case-insensitive).
  /// Throws FuzzyRuleBaseError for an unreadable file or another extension (quoting the path).
  static FuzzyInferenceSystem from_file(const std::filesystem::path& path);

  FuzzyInferenceSystem(const FuzzyInferenceSystem& other);
  FuzzyInferenceSystem& operator=(const FuzzyInferenceSystem& other);
  FuzzyInferenceSystem(FuzzyInferenceSystem&&) noexcept;
  FuzzyInferenceSystem& operator=(FuzzyInferenceSystem&&) noexcept;
  ~FuzzyInferenceSystem();

  std::string name() const;
  /// Where it was read from (a path, or the `source` given to from_text()).
  const std::string& source() const;
  std::vector<FuzzyVariable> inputs() const;
  std::vector<FuzzyVariable> outputs() const;
  /// Every rule of every enabled rule block, in file order.
  std::vector<FuzzyRule> rules() const;
  /// Index of the input/output called `name`; throws FuzzyRuleBaseError listing the names
  /// there are when there is none.
  std::size_t input_index(std::string_view name) const;
  std::size_t output_index(std::string_view name) const;
  /// The defuzzifier of output `index` as FLL writes it, e.g. "Centroid 200".
  std::string defuzzifier(std::size_t index) const;

  /// Sets the resolution (number of midpoint-rule intervals over the output range) of every
  /// integral defuzzifier (Centroid, Bisector). Throws std::invalid_argument unless >= 1.
  void set_integral_resolution(int resolution);

  /// Evaluates the outputs for `inputs` (one per input variable, in order; values outside an
  /// input's range are clamped to it when the file says lock-range, as fuzzylite does), writing
  /// one value per output variable. Allocates nothing. Throws std::invalid_argument for wrong
  /// span sizes, FuzzyEvaluationError when fuzzylite throws or returns NaN.
  void evaluate(std::span<const double> inputs, std::span<double> outputs);

  /// The system as FLL (fuzzylite's FllExporter) or MATLAB FIS (FisExporter) text.
  std::string to_text(FuzzyFormat format) const;

 private:
  struct Impl;
  explicit FuzzyInferenceSystem(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hevctl::control
