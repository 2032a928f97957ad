// SPDX-License-Identifier: GPL-3.0-or-later
// The test-support library itself: the loader's failure messages name the file, golden text
// compares numbers to the stated digits and nothing else loosely, masks and test names.
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/test_support/files.h"
#include "hevctl/test_support/golden.h"
#include "hevctl/test_support/json_systems.h"
#include "hevctl/test_support/random.h"
#include "hevctl/test_support/source_tree.h"
#include "hevctl/test_support/test_name.h"

namespace hevctl::test_support {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(SourceTree, LoadsAReferenceFileOnceAndKeepsIt) {
  const nlohmann::json& a = reference_json("tools/reference/hinf_reference.json");
  EXPECT_TRUE(a.is_object());
  EXPECT_EQ(&a, &reference_json("tools/reference/hinf_reference.json"));
  EXPECT_TRUE(std::filesystem::exists(source_path("data/paper.toml")));
}

TEST(SourceTree, MissingFileIsNamed) {
  EXPECT_THAT([] { (void)load_json("tools/reference/no_such_file.json"); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("cannot open"), HasSubstr("tools/reference/no_such_file.json"))));
}

TEST(SourceTree, MalformedFileIsNamedWithTheParserPosition) {
  // A file of the source tree that is not JSON: the TOML of the paper's data.
  EXPECT_THAT([] { (void)load_json("data/paper.toml"); },
              ThrowsMessage<std::runtime_error>(AllOf(
                  HasSubstr("data/paper.toml is not valid JSON"), HasSubstr("line 1, column 1"))));
}

TEST(TestName, KeepsAlphanumericsAndJoinsTheRestWithOneUnderscore) {
  EXPECT_EQ(test_name("kharitonov --case paper:4"), "kharitonov_case_paper_4");
  EXPECT_EQ(test_name("G_N*6.82e-5"), "G_N_6_82e_5");
  EXPECT_EQ(test_name("  --rtol 1e-6 "), "rtol_1e_6");
  EXPECT_EQ(test_name("textbook 1/(s(s+1))"), "textbook_1_s_s_1");
  EXPECT_EQ(test_name("--"), "empty");
}

TEST(MaskLines, ReplacesOnlyLinesWithThePrefix) {
  EXPECT_EQ(mask_lines("a 1\ntiming      synthesis 27.7 ms\n  timing 3 s\nb timing\n", "timing"),
            "a 1\ntiming <masked>\n  timing <masked>\nb timing\n");
}

class GoldenText : public ::testing::Test {
 protected:
  void SetUp() override {
    // matches_golden_text resolves its path under source_dir(): point that at a scratch
    // directory for this test only.
    dir_ = std::filesystem::temp_directory_path() / ("hevctl_golden_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    const char* old = std::getenv("HEVCTL_SOURCE_DIR");
    old_ = old != nullptr ? old : "";
    had_old_ = old != nullptr;
    ::setenv("HEVCTL_SOURCE_DIR", dir_.c_str(), 1);
    std::ofstream(dir_ / "g.txt") << "gamma = 1.30612 at iteration 7\nK = 4.4698e+01 (order 8)\n";
  }
  void TearDown() override {
    if (had_old_) {
      ::setenv("HEVCTL_SOURCE_DIR", old_.c_str(), 1);
    } else {
      ::unsetenv("HEVCTL_SOURCE_DIR");
    }
    std::filesystem::remove_all(dir_);
  }
  std::filesystem::path dir_;
  std::string old_;
  bool had_old_ = false;
};

TEST_F(GoldenText, NumbersToTheStatedDigitsTextExactly) {
  const std::string same = "gamma = 1.30612 at iteration 7\nK = 4.4698e+01 (order 8)\n";
  EXPECT_TRUE(matches_golden_text(same, "g.txt"));
  // The 6th significant digit moves by one: equal to 6 digits, not as text.
  const std::string last_digit = "gamma = 1.30613 at iteration 7\nK = 44.698 (order 8)\n";
  EXPECT_FALSE(matches_golden_text(last_digit, "g.txt"));
  EXPECT_TRUE(matches_golden_text(last_digit, "g.txt", {.digits = 6}));
  // The 5th does not pass at 6 digits.
  EXPECT_FALSE(matches_golden_text("gamma = 1.30622 at iteration 7\nK = 44.698 (order 8)\n",
                                   "g.txt", {.digits = 6}));
  // Integers count as numbers, words do not.
  EXPECT_FALSE(matches_golden_text("gamma = 1.30612 at iteration 8\nK = 44.698 (order 8)\n",
                                   "g.txt", {.digits = 6}));
  EXPECT_FALSE(matches_golden_text("gamma = 1.30612 at step 7\nK = 44.698 (order 8)\n", "g.txt",
                                   {.digits = 6}));
  // A missing or an extra line fails.
  EXPECT_FALSE(matches_golden_text("gamma = 1.30612 at iteration 7\n", "g.txt"));
  EXPECT_FALSE(matches_golden_text(same + "more\n", "g.txt"));
}

// Issue 28 item 10: a number the computation determines to fewer digits gets them, and only
// that number (the values are hinf's under the reference BLAS and under OpenBLAS).
TEST_F(GoldenText, FewerDigitsForTheMarkedNumbersOnly) {
  std::ofstream(dir_ / "h.txt") << "stable (spectral abscissa -0.000500308); ||M||inf = 1.3061081\n"
                                   "K(s) = (2.96609e+08s + 148309)/(s + 1.91822e+09)\n";
  const GoldenOptions options{.digits = 6,
                              .fewer_digits = {{.after = "spectral abscissa ", .digits = 4},
                                               {.after = "s + ", .digits = 2, .before = ")/("}}};
  const std::string openblas =
      "stable (spectral abscissa -0.000500299); ||M||inf = 1.3061081\n"
      "K(s) = (2.96609e+08s + 148320)/(s + 1.91822e+09)\n";
  EXPECT_FALSE(matches_golden_text(openblas, "h.txt", {.digits = 6}));
  EXPECT_TRUE(matches_golden_text(openblas, "h.txt", options));
  // The norm after the abscissa, and the denominator's constant (also after "s + ", but not
  // before ")/("), keep their 6 digits.
  EXPECT_FALSE(
      matches_golden_text("stable (spectral abscissa -0.000500299); ||M||inf = 1.3062081\n"
                          "K(s) = (2.96609e+08s + 148320)/(s + 1.91822e+09)\n",
                          "h.txt", options));
  EXPECT_FALSE(
      matches_golden_text("stable (spectral abscissa -0.000500299); ||M||inf = 1.3061081\n"
                          "K(s) = (2.96609e+08s + 148320)/(s + 1.91832e+09)\n",
                          "h.txt", options));
  // And 4 digits are 4: the abscissa 1e-3 off fails.
  EXPECT_FALSE(
      matches_golden_text("stable (spectral abscissa -0.000501308); ||M||inf = 1.3061081\n"
                          "K(s) = (2.96609e+08s + 148320)/(s + 1.91822e+09)\n",
                          "h.txt", options));
}

// results.golden.json keeps values rounded to 7 digits. Rounding ours and comparing for
// equality failed on 1.2e-7 differences that crossed a rounding boundary (800.32487 rounds to
// 800.3249, 800.32481 to 800.3248); the values agree to 7 digits (numbers_agree).
TEST(GoldenJson, NumbersToTheStatedDigitsTheRestExactly) {
  const nlohmann::json golden = {{"ours", {800.3249, 889.5552}}, {"status", "ok"}};
  const nlohmann::json actual = {{"ours", {800.3248050210707, 889.5552183014029}},
                                 {"status", "ok"}};
  EXPECT_TRUE(json_numbers_agree(golden, actual, 7));
  EXPECT_FALSE(json_numbers_agree(golden, {{"ours", {800.3258, 889.5552}}, {"status", "ok"}}, 7));
  const ::testing::AssertionResult r =
      json_numbers_agree(golden, {{"ours", {800.3249, 889.5552}}, {"status", "failed"}}, 7);
  EXPECT_FALSE(r);
  EXPECT_THAT(r.message(), HasSubstr("at '/status'"));
  EXPECT_FALSE(json_numbers_agree(golden, {{"ours", {800.3249}}, {"status", "ok"}}, 7));
  EXPECT_FALSE(json_numbers_agree(nullptr, 0.0, 7));
  EXPECT_TRUE(numbers_agree(-0.000500308, -0.000500299, 5));
  EXPECT_FALSE(numbers_agree(-0.000500308, -0.000500299, 6));
}

TEST_F(GoldenText, FailureNamesTheFileTheLineAndTheRemedy) {
  const ::testing::AssertionResult r = matches_golden_text("gamma = 2\nK = 1\n", "g.txt");
  ASSERT_FALSE(r);
  EXPECT_THAT(r.message(),
              AllOf(HasSubstr("g.txt:1 differs"), HasSubstr("golden: gamma = 1.30612"),
                    HasSubstr("actual: gamma = 2"), HasSubstr("HEVCTL_UPDATE_GOLDEN=1")));
  const ::testing::AssertionResult missing = matches_golden_text("x\n", "none.txt");
  EXPECT_FALSE(missing);
  EXPECT_THAT(missing.message(), HasSubstr("no golden file"));
}

TEST_F(GoldenText, UpdateWritesTheFile) {
  ::setenv("HEVCTL_UPDATE_GOLDEN", "1", 1);
  const bool wrote = static_cast<bool>(matches_golden_text("new text 1\n", "g.txt"));
  ::unsetenv("HEVCTL_UPDATE_GOLDEN");
  EXPECT_TRUE(wrote);
  EXPECT_TRUE(matches_golden_text("new text 1\n", "g.txt"));
}

TEST(Files, ScratchDirIsFreshPerObjectAndGoneAfterwards) {
  std::filesystem::path kept;
  {
    const ScratchDir a("files_test");
    const ScratchDir b("files_test");
    EXPECT_NE(a.path(), b.path());
    EXPECT_TRUE(std::filesystem::is_empty(a.path()));
    std::ofstream(a / "x.txt") << "bytes\r\n";
    EXPECT_EQ(read_file(a / "x.txt"), "bytes\r\n");  // binary: no newline translation
    kept = a.path();
  }
  EXPECT_FALSE(std::filesystem::exists(kept));
  EXPECT_EQ(read_file(kept / "x.txt"), "");
}

TEST(Files, FreshPathIsRemovedAndNotCreated) {
  const std::filesystem::path p = fresh_path("files_test_fresh");
  std::filesystem::create_directories(p / "old");
  EXPECT_EQ(fresh_path("files_test_fresh"), p);
  EXPECT_FALSE(std::filesystem::exists(p));
}

TEST(Random, UniformIsTheTop53BitsOfOneDraw) {
  std::mt19937_64 a(7);
  std::mt19937_64 b(7);
  const double u = uniform(a);
  EXPECT_EQ(u, static_cast<double>(b() >> 11) / 9007199254740992.0);  // 2^53
  for (int i = 0; i < 1000; ++i) {
    const double v = uniform(a);
    EXPECT_TRUE(v >= 0.0 && v < 1.0) << v;
  }
}

TEST(JsonSystems, RealizationAndPolynomialAgreeOnAFirstOrderLag) {
  // 2/(s + 3) as {a, b, c, d} = {-3, 1, 2, 0} and as coefficient lists: at ω = 4 both are
  // 2/(3 + 4j) = (6 − 8j)/25 (by hand).
  const nlohmann::json r = {{"a", {{-3.0}}}, {"b", {{1.0}}}, {"c", {{2.0}}}, {"d", {{0.0}}}};
  const std::complex<double> want(6.0 / 25.0, -8.0 / 25.0);
  EXPECT_LT(std::abs(realization_response(r, 4.0) - want), 1e-15);
  EXPECT_LT(std::abs(polynomial_response({2.0}, {1.0, 3.0}, 4.0) - want), 1e-15);
  EXPECT_EQ(json_matrix(nlohmann::json::array()).size(), 0);
  EXPECT_EQ(realization_response({{"a", nlohmann::json::array()},
                                  {"b", nlohmann::json::array()},
                                  {"c", nlohmann::json::array()},
                                  {"d", {{5.0}}}},
                                 1.0),
            std::complex<double>(5.0));
}

}  // namespace
}  // namespace hevctl::test_support
