// SPDX-License-Identifier: GPL-3.0-or-later
// The fuzzylite adapter: the shipped rule base read back (Table 2), FLL/FIS round trips, the
// defined output when no rule fires, and the translation of fuzzylite's errors.
#include "hevctl/control/fuzzy_engine.h"

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/test_support/source_tree.h"

namespace hevctl::control {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::array<const char*, 5> kInputTerms = {"NB", "NS", "ZE", "PS", "PB"};

// Table 2 of the paper as printed (rows e = NB..PB, columns ce = NB..PB), transcribed here
// independently of data/paper.toml and of data/fuzzy/stf_pid.fll.
const std::array<std::array<const char*, 5>, 5> kTable2 = {{
    {"S", "S", "MS", "MS", "M"},
    {"S", "MS", "MS", "M", "MB"},
    {"MS", "MS", "M", "MB", "MB"},
    {"MS", "M", "MB", "MB", "B"},
    {"M", "MB", "MB", "B", "B"},
}};

int term_index(const std::string& term) {
  for (int k = 0; k < 5; ++k) {
    if (term == kInputTerms[static_cast<std::size_t>(k)]) return k;
  }
  return -1;
}

FuzzyInferenceSystem shipped() {
  return FuzzyInferenceSystem::from_file(test_support::source_path("data/fuzzy/stf_pid.fll"));
}

TEST(FuzzyEngine, ShippedRuleBaseHasThePapersVariables) {
  const FuzzyInferenceSystem fis = shipped();
  const auto in = fis.inputs();
  const auto out = fis.outputs();
  ASSERT_EQ(in.size(), 2u);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(in[0].name, "e");
  EXPECT_EQ(in[1].name, "de");
  for (const FuzzyVariable& v : in) {  // Section 3: inputs on [-0.1, 0.1], NB..PB
    EXPECT_DOUBLE_EQ(v.minimum, -0.1);
    EXPECT_DOUBLE_EQ(v.maximum, 0.1);
    EXPECT_EQ(v.terms, (std::vector<std::string>{"NB", "NS", "ZE", "PS", "PB"}));
  }
  const std::array<const char*, 3> names = {"Kp", "Ki", "Kd"};
  for (std::size_t k = 0; k < 3; ++k) {  // outputs on [0, 1], S..B
    EXPECT_EQ(out[k].name, names[k]);
    EXPECT_DOUBLE_EQ(out[k].minimum, 0.0);
    EXPECT_DOUBLE_EQ(out[k].maximum, 1.0);
    EXPECT_EQ(out[k].terms, (std::vector<std::string>{"S", "MS", "M", "MB", "B"}));
    EXPECT_EQ(fis.defuzzifier(k), "Centroid 200");
  }
}

// Table 2 read back from the file, for every output, against the transcription above and
// against data/paper.toml [table2].
TEST(FuzzyEngine, Table2RuleMatrixReadBackFromTheFile) {
  const FuzzyInferenceSystem fis = shipped();
  const std::vector<FuzzyRule> rules = fis.rules();
  ASSERT_EQ(rules.size(), 25u);
  std::map<std::string, std::array<std::array<std::string, 5>, 5>> matrix;
  std::array<std::array<int, 5>, 5> seen{};
  for (const FuzzyRule& rule : rules) {
    ASSERT_EQ(rule.antecedent.size(), 2u) << rule.text;
    ASSERT_EQ(rule.antecedent[0].variable, "e") << rule.text;
    ASSERT_EQ(rule.antecedent[1].variable, "de") << rule.text;
    const int i = term_index(rule.antecedent[0].term);
    const int j = term_index(rule.antecedent[1].term);
    ASSERT_GE(i, 0);
    ASSERT_GE(j, 0);
    ++seen[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    EXPECT_DOUBLE_EQ(rule.weight, 1.0);
    ASSERT_EQ(rule.consequent.size(), 3u) << rule.text;
    for (const FuzzyProposition& c : rule.consequent) {
      matrix[c.variable][static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = c.term;
    }
  }
  ASSERT_EQ(matrix.size(), 3u);
  for (std::size_t i = 0; i < 5; ++i) {
    for (std::size_t j = 0; j < 5; ++j) {
      EXPECT_EQ(seen[i][j], 1) << "rule (" << kInputTerms[i] << ", " << kInputTerms[j] << ")";
      const std::string paper =
          plant::paper_string("table2.rows[" + std::to_string(i) + "][" + std::to_string(j) + "]");
      EXPECT_EQ(paper, kTable2[i][j]);
      for (const char* output : {"Kp", "Ki", "Kd"}) {
        EXPECT_EQ(matrix[output][i][j], kTable2[i][j])
            << output << " at e = " << kInputTerms[i] << ", de = " << kInputTerms[j];
      }
    }
  }
}

double evaluate_kp(FuzzyInferenceSystem& fis, double e, double de) {
  std::array<double, 2> in = {e, de};
  std::array<double, 3> out{};
  fis.evaluate(in, out);
  return out[0];
}

// The shipped data/fuzzy/stf_pid.fis is FisExporter's text of the .fll, and reading it back
// gives the same surface (FIS carries no centroid resolution: fuzzylite's FisImporter uses
// 100, so the resolution is set back to 200 before comparing; then only rounding differs).
TEST(FuzzyEngine, FisExportMatchesTheShippedFisAndRoundTrips) {
  FuzzyInferenceSystem fll = shipped();
  const std::string fis_text = fll.to_text(FuzzyFormat::kFis);
  std::ifstream in(test_support::source_path("data/fuzzy/stf_pid.fis"));
  ASSERT_TRUE(in) << "data/fuzzy/stf_pid.fis missing";
  std::stringstream shipped_fis;
  shipped_fis << in.rdbuf();
  EXPECT_EQ(shipped_fis.str(), fis_text);

  FuzzyInferenceSystem fis = FuzzyInferenceSystem::from_text(fis_text, FuzzyFormat::kFis, "export");
  EXPECT_EQ(fis.rules().size(), 25u);
  EXPECT_EQ(fis.defuzzifier(0), "Centroid 100");
  fis.set_integral_resolution(200);
  for (double e = -0.1; e <= 0.1 + 1e-12; e += 0.0137) {
    for (double de = -0.1; de <= 0.1 + 1e-12; de += 0.0191) {
      EXPECT_NEAR(evaluate_kp(fis, e, de), evaluate_kp(fll, e, de), 1e-12) << e << ", " << de;
    }
  }
  // FLL round trip.
  FuzzyInferenceSystem again = FuzzyInferenceSystem::from_text(fll.to_text(FuzzyFormat::kFll),
                                                               FuzzyFormat::kFll, "roundtrip");
  EXPECT_EQ(evaluate_kp(again, 0.013, -0.041), evaluate_kp(fll, 0.013, -0.041));
}

TEST(FuzzyEngine, CopiesAreIndependentEngines) {
  FuzzyInferenceSystem a = shipped();
  FuzzyInferenceSystem b = a;
  const double before = evaluate_kp(a, 0.02, 0.03);
  EXPECT_DOUBLE_EQ(evaluate_kp(b, -0.07, 0.01), evaluate_kp(a, -0.07, 0.01));
  b.set_integral_resolution(7);
  EXPECT_DOUBLE_EQ(evaluate_kp(a, 0.02, 0.03), before);
  EXPECT_NE(evaluate_kp(b, 0.02, 0.03), before);
}

// A rule base with a gap: e's only term covers [0.5, 1], so at e = 0 no rule fires and the
// output is the file's default; a FIS file has no default, and gets mid-range (MATLAB evalfis).
constexpr const char* kGapFll = R"(Engine: gap
InputVariable: e
  range: 0.000 1.000
  term: HIGH Triangle 0.500 1.000 1.500
OutputVariable: y
  range: 0.000 1.000
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0.125
  term: B Triangle 0.500 1.000 1.500
RuleBlock: rules
  conjunction: Minimum
  implication: Minimum
  activation: General
  rule: if e is HIGH then y is B
)";

TEST(FuzzyEngine, DefinedOutputWhenNoRuleFires) {
  FuzzyInferenceSystem fll = FuzzyInferenceSystem::from_text(kGapFll, FuzzyFormat::kFll, "gap");
  std::array<double, 1> in = {0.0};
  std::array<double, 1> out{};
  fll.evaluate(in, out);
  EXPECT_EQ(out[0], 0.125);
  FuzzyInferenceSystem fis =
      FuzzyInferenceSystem::from_text(fll.to_text(FuzzyFormat::kFis), FuzzyFormat::kFis, "gap.fis");
  fis.evaluate(in, out);
  EXPECT_EQ(out[0], 0.5);
}

TEST(FuzzyEngine, FuzzyliteErrorsBecomeOurs) {
  // Unknown term class.
  EXPECT_THROW(FuzzyInferenceSystem::from_text(
                   "Engine: x\nInputVariable: a\n  range: 0 1\n  term: q Bogus 1 2\n",
                   FuzzyFormat::kFll, "bogus.fll"),
               FuzzyRuleBaseError);
  EXPECT_THAT(
      [] {
        FuzzyInferenceSystem::from_text("Engine: x\nInputVariable: a\n  term: q Bogus 1 2\n",
                                        FuzzyFormat::kFll, "bogus.fll");
      },
      ThrowsMessage<FuzzyRuleBaseError>(HasSubstr("bogus.fll")));
  // No rules.
  EXPECT_THROW(FuzzyInferenceSystem::from_text("Engine: x\n", FuzzyFormat::kFll, "empty"),
               FuzzyRuleBaseError);
  // A rule naming an unknown term.
  std::string bad(kGapFll);
  bad.replace(bad.find("y is B"), 6, "y is Q");
  EXPECT_THROW(FuzzyInferenceSystem::from_text(bad, FuzzyFormat::kFll, "bad-rule"),
               FuzzyRuleBaseError);
  EXPECT_THROW(FuzzyInferenceSystem::from_file("/nonexistent/rules.fll"), FuzzyRuleBaseError);
  EXPECT_THROW(FuzzyInferenceSystem::from_file("rules.txt"), FuzzyRuleBaseError);
  FuzzyInferenceSystem fis = shipped();
  EXPECT_THROW(static_cast<void>(fis.input_index("speed")), FuzzyRuleBaseError);
  EXPECT_EQ(fis.output_index("Kd"), 2u);
  std::array<double, 1> one{};
  std::array<double, 3> three{};
  EXPECT_THROW(fis.evaluate(one, three), std::invalid_argument);
  EXPECT_THROW(fis.set_integral_resolution(0), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::control
