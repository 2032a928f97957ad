// SPDX-License-Identifier: GPL-3.0-or-later
// Numerical honesty, end to end (../shared/DESIGN.md, "Errors": numerical outcomes such as an
// unstable loop, a solver that cannot proceed or a failed gamma-iteration come back as a status
// in the result, never as a silent NaN; the CLI turns them into one clear line and exit 1).
// Every row of the table must give exit status 1, one line on stderr with the expected words, a
// JSON document with the expected status (and not one NaN: non-finite numbers are null), and a
// human summary without "nan".
#include <algorithm>
#include <cctype>
#include <ostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;

struct NumericalCase {
  const char* name;
  const char* args;         // without --json
  const char* status_path;  // JSON pointer to the status
  const char* status;       // its expected value
  const char* error;        // a substring of the error line
};

// What GoogleTest prints for the parameter (ctest -N, failure messages) instead of its bytes.
void PrintTo(const NumericalCase& c, std::ostream* os) { *os << "hevctl " << c.args; }

// clang-format off
const NumericalCase kCases[] = {
    // The largest stable gain on eq (28) is about 0.0031 (docs/paper-notes.md): 0.01 is unstable.
    {"UnstableLoop", "analyze --plant paper:G_N --controller gain:1e-2", "/loop/step/status",
     "unstable", "unstable"},
    // Closed-loop poles -1e-13 +/- 1.0000000000005j: stable, but the envelope exp(-1e-13 t)
    // stays outside the 2 % band for any horizon step_info can afford (lti/step_info.h).
    {"UnsettledStepResponse", "analyze --plant '1/(s^2+2e-13s+1)' --controller gain:1e-12",
     "/loop/step/status", "not_settled", "not settled"},
    // The map as written cannot hold 20 m/s on a 10 deg grade (README, "hevctl simulate").
    {"InfeasibleStart", "simulate --engine-map as-written --grade const:10", "/status",
     "infeasible_start", "6400"},
    // RK4 at h = 0.1 s is far outside its stability region for the throttle's stop-contact
    // mode near 1270 rad/s (hevctl simulate's --rk4-step note): the state blows up.
    {"DivergedIntegration", "simulate --solver rk4 --sample-period 0.1 --rk4-step 0.1", "/status",
     "diverged", "diverged"},
    // gamma_opt of the paper's problem is about 1.6 (docs/hinf.md): [0.1, 0.5] has no solution.
    {"GammaRangeTooLow", "hinf --method bisection --gamma-min 0.1 --gamma-max 0.5", "/status",
     "no_solution", "up to gamma = 0.5"},
    {"HinfoptRangeTooLow", "hinf --method hinfopt --gamma-min 0.1 --gamma-max 0.5", "/status",
     "no_solution", "vartheta in (2, 10]"},
};
// clang-format on

bool mentions_nan(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text.find("nan") != std::string::npos;
}

class NumericalStatusTest : public ::testing::TestWithParam<NumericalCase> {};

TEST_P(NumericalStatusTest, ExitsOneWithAStatusAndNoNaN) {
  const NumericalCase& c = GetParam();
  const CommandResult j = run(std::string(c.args) + " --json");
  SCOPED_TRACE(std::string("hevctl ") + c.args);
  EXPECT_EQ(j.status, 1) << j.err;
  EXPECT_EQ(lines(j.err), 1) << j.err;
  EXPECT_NE(j.err.find(c.error), std::string::npos) << j.err;
  EXPECT_EQ(j.out.find("NaN"), std::string::npos) << j.out;
  const json doc = json::parse(j.out, nullptr, false);
  ASSERT_FALSE(doc.is_discarded()) << j.out;
  const json::json_pointer status(c.status_path);
  ASSERT_TRUE(doc.contains(status)) << c.status_path;
  EXPECT_EQ(doc.at(status), c.status);

  const CommandResult h = run(c.args);
  EXPECT_EQ(h.status, 1) << h.err;
  EXPECT_EQ(h.err, j.err);
  EXPECT_FALSE(h.out.empty());
  EXPECT_FALSE(mentions_nan(h.out)) << h.out;
}

INSTANTIATE_TEST_SUITE_P(Table, NumericalStatusTest, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<NumericalCase>& p) {
                           return std::string(p.param.name);
                         });

// A simulated step that does not rise or settle inside its window is a status of the step
// metrics, with a message, not a failed run: the run still exits 0 (the paper's scenario itself
// does not settle in the 2 % band by 12 s). The first step of the paper's profile is the ramp
// from 20 to 32 m/s over 6-8 s (sim::first_step_window; profiles.h lists the knots): a run
// that stops at 7 s ends before the speed reaches 90 % of the step, one that stops at 9 s
// before it settles.
TEST(SimulatedStepStatus, IsReportedWithAMessageAndNoNaN) {
  const struct {
    const char* t_final;
    const char* status;
    const char* message;
  } cases[] = {{"7", "not_risen", "never reached"}, {"9", "not_settled", "outside the 2 % band"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string("--t-final ") + c.t_final);
    const CommandResult j = run(std::string("simulate --t-final ") + c.t_final + " --json");
    EXPECT_EQ(j.status, 0) << j.err;
    EXPECT_EQ(j.out.find("NaN"), std::string::npos);
    const json doc = json::parse(j.out);
    EXPECT_EQ(doc.at("status"), "ok");
    EXPECT_EQ(doc.at("metrics").at("step_status"), c.status);
    EXPECT_NE(doc.at("metrics").at("step_message").get<std::string>().find(c.message),
              std::string::npos);
    EXPECT_TRUE(doc.at("metrics").at("settling_time_s").is_null());
    const CommandResult h = run(std::string("simulate --t-final ") + c.t_final);
    EXPECT_EQ(h.status, 0) << h.err;
    EXPECT_NE(h.out.find(std::string("first step        ") + c.status), std::string::npos) << h.out;
    EXPECT_FALSE(mentions_nan(h.out)) << h.out;
  }
}

}  // namespace
