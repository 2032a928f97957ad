// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/profiles.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hevctl::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = std::numbers::pi;

// ---- The paper's drive profile -----------------------------------------------------------
// Reference: the paper, Section 6 (text under Fig. 8): 20 m/s for 0–6 s, +6 m/s² to 32 m/s,
// 32 m/s for 8–12 s, −4 m/s² to 24 m/s at 14 s, 24 m/s to 20 s. Exact values of a
// piecewise-linear function: compared with ε-scaled tolerances.

TEST(PaperDriveProfile, ValuesAtAndBetweenBreakpoints) {
  const ReferenceProfile p = paper_drive_profile();
  const struct {
    double t, v, slope;
  } table[] = {{-1.0, 20.0, 0.0},  {0.0, 20.0, 0.0},  {3.0, 20.0, 0.0},  {6.0, 20.0, 6.0},
               {7.0, 26.0, 6.0},   {8.0, 32.0, 0.0},  {10.0, 32.0, 0.0}, {12.0, 32.0, -4.0},
               {13.0, 28.0, -4.0}, {14.0, 24.0, 0.0}, {20.0, 24.0, 0.0}, {25.0, 24.0, 0.0}};
  for (const auto& row : table) {
    EXPECT_NEAR(p.value(row.t), row.v, 1e-14 * row.v) << "t = " << row.t;
    EXPECT_NEAR(p.derivative(row.t), row.slope, 1e-13) << "t = " << row.t;
  }
  // Continuity at the breakpoints (the ramps reach their targets exactly).
  for (const double tb : {6.0, 8.0, 12.0, 14.0}) {
    EXPECT_NEAR(p.value(tb - 1e-9), p.value(tb), 1e-8) << tb;
    EXPECT_NEAR(p.value(tb + 1e-9), p.value(tb), 1e-8) << tb;
  }
  EXPECT_EQ(p.breakpoints(), (std::vector<double>{6.0, 8.0, 12.0, 14.0}));
  EXPECT_EQ(p.next_breakpoint(0.0), 6.0);
  EXPECT_EQ(p.next_breakpoint(6.0), 8.0);  // strictly after
  EXPECT_EQ(p.next_breakpoint(13.0), 14.0);
  EXPECT_TRUE(std::isinf(p.next_breakpoint(14.0)));
}

TEST(PiecewiseLinear, KinksIncludeEndsOnlyWhenTheAdjacentSegmentMoves) {
  const PiecewiseLinear ramp({0.0, 1.0}, {0.0, 2.0});  // held at 0 before, 2 after
  EXPECT_EQ(ramp.kinks(), (std::vector<double>{0.0, 1.0}));
  const PiecewiseLinear flat({0.0, 1.0, 2.0}, {1.0, 1.0, 1.0});
  EXPECT_TRUE(flat.kinks().empty());
  const PiecewiseLinear line({0.0, 1.0, 2.0}, {0.0, 1.0, 2.0});  // knot 1 is not a kink
  EXPECT_EQ(line.kinks(), (std::vector<double>{0.0, 2.0}));
  const PiecewiseLinear single({5.0}, {3.0});
  EXPECT_EQ(single(-1.0), 3.0);
  EXPECT_EQ(single(9.0), 3.0);
  EXPECT_THROW(PiecewiseLinear({0.0, 0.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear({0.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear({}, {}), std::invalid_argument);
}

TEST(PiecewiseLinear, HintedLookupsEqualTheSearchBitForBit) {
  // A long table (searched by upper_bound) and a short one (scanned), walked forward in
  // sample-sized steps, across knots, beyond both ends and backwards: the hinted value,
  // slope and next breakpoint must be those of the calls without a hint, to the bit.
  std::vector<double> xs;
  std::vector<double> ys;
  for (int i = 0; i < 40; ++i) {
    xs.push_back(0.5 * i + (i % 3 == 0 ? 0.0 : 0.1));
    ys.push_back(std::sin(0.7 * i) * 10.0);
  }
  const ReferenceProfile longer(PiecewiseLinear(xs, ys), "long");
  const ReferenceProfile shorter(PiecewiseLinear({0.0, 1.0, 2.5, 3.0}, {0.0, 2.0, 2.0, 1.0}),
                                 "short");
  std::vector<double> ts;
  for (double t = -1.0; t < 22.0; t += 0.0137) ts.push_back(t);
  for (const double t : xs) ts.push_back(t);  // exactly at knots, after the walk
  ts.push_back(3.0);
  ts.push_back(-5.0);
  ts.push_back(1e9);
  for (const ReferenceProfile* r : {&longer, &shorter}) {
    std::size_t value_hint = 0;
    std::size_t breakpoint_hint = 0;
    for (const double t : ts) {
      const double v = r->value(t, value_hint);
      const double d = r->derivative(t, value_hint);
      const double b = r->next_breakpoint(t, breakpoint_hint);
      EXPECT_EQ(v, r->value(t)) << r->name() << " t = " << t;
      EXPECT_EQ(d, r->derivative(t)) << r->name() << " t = " << t;
      EXPECT_EQ(b, r->next_breakpoint(t)) << r->name() << " t = " << t;
    }
  }
}

// ---- Throttle sine (Fig. 7) --------------------------------------------------------------

TEST(ThrottleSine, DefaultsStayInsideTheValveTravelAndStartNearClosed) {
  const ReferenceProfile r = throttle_sine_reference();
  EXPECT_NEAR(r.value(0.0), 0.05, 1e-15);  // offset − amplitude, phase −π/2
  EXPECT_NEAR(r.value(1.0), 1.45, 1e-14);  // half a period (0.5 Hz) later: the maximum
  double lo = 10.0, hi = -10.0;
  for (int k = 0; k <= 4000; ++k) {
    const double v = r.value(k * 0.005);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, kPi / 2);
  EXPECT_TRUE(r.breakpoints().empty());
  // dr/dt against a central difference (error h²/6 |r'''| ≈ 1e-9).
  const double h = 1e-4;
  for (const double t : {0.1, 0.7, 1.9}) {
    EXPECT_NEAR(r.derivative(t), (r.value(t + h) - r.value(t - h)) / (2 * h), 1e-7) << t;
  }
}

TEST(ThrottleSine, RejectsSinesOutsideTheTravel) {
  const auto message = [](const ThrottleSineOptions& o) {
    try {
      throttle_sine_reference(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(
      message({.offset_rad = 0.75, .amplitude_rad = 0.9}).find("outside the throttle's travel"),
      std::string::npos);
  EXPECT_NE(message({.offset_rad = 1.2, .amplitude_rad = 0.5}).find("amplitude 0.5"),
            std::string::npos);
  EXPECT_NE(message({.amplitude_rad = -0.1}).find("amplitude must be >= 0"), std::string::npos);
  EXPECT_NE(message({.frequency_hz = 0.0}).find("frequency must be > 0"), std::string::npos);
  EXPECT_NE(message({.offset_rad = std::nan("")}).find("finite"), std::string::npos);
  EXPECT_EQ(message({.offset_rad = kPi / 4, .amplitude_rad = kPi / 4}),
            "accepted");  // touches both stops
}

// ---- Speed profile CSV -------------------------------------------------------------------

TEST(SpeedProfileCsv, ParsesInterpolatesAndHoldsPastTheEnds) {
  const std::string text = "\xEF\xBB\xBFt, v_ref\r\n0,10\r\n\r\n 2 , +14 \r\n5,14\r\n";
  const ReferenceProfile p = parse_speed_profile_csv(text, "drive.csv");
  EXPECT_EQ(p.value(-3.0), 10.0);
  EXPECT_EQ(p.value(1.0), 12.0);
  EXPECT_EQ(p.value(3.0), 14.0);
  EXPECT_EQ(p.value(100.0), 14.0);
  EXPECT_EQ(p.breakpoints(), (std::vector<double>{0.0, 2.0}));
  EXPECT_NE(p.name().find("drive.csv"), std::string::npos);
  const ReferenceProfile one = parse_speed_profile_csv("t,v_ref\n0,20", "one.csv");  // no final \n
  EXPECT_EQ(one.value(7.0), 20.0);
}

struct BadCsv {
  const char* name;
  const char* text;
  int line;              // expected CsvError::line()
  const char* value;     // expected CsvError::value()
  const char* fragment;  // expected in what()
};

void expect_csv_error(const BadCsv& c, bool grade) {
  try {
    if (grade) {
      parse_grade_csv(c.text, "input.csv");
    } else {
      parse_speed_profile_csv(c.text, "input.csv");
    }
    ADD_FAILURE() << c.name << ": accepted";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.file(), "input.csv") << c.name;
    EXPECT_EQ(e.line(), c.line) << c.name << ": " << e.what();
    EXPECT_EQ(e.value(), c.value) << c.name << ": " << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find(c.fragment), std::string::npos) << c.name << ": " << what;
    EXPECT_EQ(what.rfind("input.csv:" + std::to_string(c.line) + ": ", 0), 0u) << what;
  }
}

TEST(SpeedProfileCsv, RejectsMalformedInputNamingFileLineAndValue) {
  const BadCsv cases[] = {
      {"empty file", "", 0, "", "empty file"},
      {"blank lines only", "\n  \r\n\n", 0, "", "empty file"},
      {"header only", "t,v_ref\n", 1, "", "no data rows"},
      {"wrong header", "time,speed\n0,20\n", 1, "time,speed", "wrong or missing header"},
      {"missing header", "0,20\n1,21\n", 1, "0,20", "wrong or missing header"},
      {"extra header column", "t,v_ref,grade\n0,20,1\n", 1, "t,v_ref,grade", "expected 't,v_ref'"},
      {"semicolons", "t;v_ref\n0;20\n", 1, "t;v_ref", "wrong or missing header"},
      {"short row", "t,v_ref\n0,20\n1\n", 3, "1", "ragged row: 1 cells"},
      {"long row", "t,v_ref\n0,20\n1,21,22\n", 3, "1,21,22", "ragged row: 3 cells"},
      {"non-numeric", "t,v_ref\n0,abc\n", 2, "abc", "non-numeric value in column v_ref"},
      {"trailing garbage", "t,v_ref\n0,20 m/s\n", 2, "20 m/s", "non-numeric value"},
      {"comma decimal", "t,v_ref\n0,20\n1,\"21,5\"\n", 3, "1,\"21,5\"", "ragged row"},
      {"empty cell", "t,v_ref\n0,\n", 2, "", "empty cell in column v_ref"},
      {"NaN", "t,v_ref\n0,nan\n", 2, "nan", "non-finite value"},
      {"infinity", "t,v_ref\n0,20\n1,-inf\n", 3, "-inf", "non-finite value"},
      {"overflow", "t,v_ref\n0,1e999\n", 2, "1e999", "out of double range"},
      {"NaN time", "t,v_ref\nNaN,20\n", 2, "NaN", "column t"},
      {"repeated time", "t,v_ref\n0,20\n1,21\n1,22\n", 4, "1",
       "not strictly increasing: 1 follows 1"},
      {"decreasing time", "t,v_ref\n0,20\n2,21\n1.5,22\n", 4, "1.5", "not strictly increasing"},
      {"negative speed", "t,v_ref\n0,20\n1,-3\n", 3, "-3", "negative speed"},
  };
  for (const BadCsv& c : cases) expect_csv_error(c, false);
}

TEST(SpeedProfileCsv, MissingFileIsACsvErrorAtLineZero) {
  try {
    read_speed_profile_csv("/nonexistent/dir/profile.csv");
    FAIL() << "accepted";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("cannot open file"), std::string::npos);
  }
}

// ---- Bounded reading (issue 28, item 13) ----------------------------------------------------
// Files are streamed in blocks: a line is at most core::kMaxCsvLineBytes = 1024 bytes, so
// /dev/zero (one endless line of NULs) is refused at line 1 instead of filling memory, and a
// directory is refused by name instead of reading as "an empty file".

std::filesystem::path scratch_file(const std::string& name, const std::string& text) {
  std::filesystem::path p = std::filesystem::temp_directory_path() /
                            ("hevctl_profiles_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(CsvFiles, DevZeroIsOneOverlongLine) {
  for (int which = 0; which < 3; ++which) {
    try {
      if (which == 0) (void)read_speed_profile_csv("/dev/zero");
      if (which == 1) (void)read_grade_csv("/dev/zero");
      if (which == 2) (void)read_speed_csv("/dev/zero", "v");
      ADD_FAILURE() << which << ": accepted";
    } catch (const CsvError& e) {
      EXPECT_EQ(e.line(), 1) << e.what();
      EXPECT_THAT(e.what(), HasSubstr("line longer than 1024 bytes")) << which;
    }
  }
}

TEST(CsvFiles, ADirectoryIsNamedAsOne) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  EXPECT_THAT([&] { (void)read_speed_profile_csv(dir); },
              ThrowsMessage<CsvError>(HasSubstr("is a directory")));
  EXPECT_THAT([&] { (void)read_grade_csv(dir); },
              ThrowsMessage<CsvError>(HasSubstr("is a directory")));
}

TEST(CsvFiles, StreamedFileParsesAsTheText) {
  // Lines across the 64 KiB read blocks, CRLF, a byte-order mark, blank lines and no final
  // newline: the streamed reader gives the knots the in-memory parser gives, bit for bit.
  std::string text = "\xEF\xBB\xBFt,v_ref\r\n\n";
  for (int i = 0; i < 20000; ++i) {
    text += std::to_string(i) + ".25, " + std::to_string(i % 37) + ".5\r\n";
  }
  text += "20000.25,3";
  const std::filesystem::path p = scratch_file("stream.csv", text);
  const SpeedKnots streamed = read_speed_csv(p, "v_ref");
  const SpeedKnots parsed = parse_speed_csv(text, p.string(), "v_ref");
  EXPECT_EQ(streamed.t.size(), 20001u);
  EXPECT_EQ(streamed.t, parsed.t);
  EXPECT_EQ(streamed.v, parsed.v);
  EXPECT_EQ(streamed.v.back(), 3.0);
  std::filesystem::remove(p);
}

TEST(CsvFiles, ErrorsQuoteAtMostAHundredCharacters) {
  // A 100 MB header line printed 100 MB to stderr (issue 28). A line within the 1024-byte
  // limit is quoted to core::kMaxQuotedChars = 100 characters and its size; a longer one is
  // refused as such, quoting its first 40; from text or from a file alike.
  const std::string header = "t," + std::string(1000, 'x');
  try {
    (void)parse_speed_profile_csv(header + "\n0,1\n", "big.csv");
    ADD_FAILURE() << "accepted";
  } catch (const CsvError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("wrong or missing header"));
    EXPECT_THAT(e.what(), HasSubstr("xxx... (1002 bytes)'"));
    EXPECT_EQ(e.value(), header);  // value() stays verbatim
  }
  const std::string huge = "t," + std::string(1000000, 'x');
  const std::filesystem::path p = scratch_file("big.csv", huge + "\n0,1\n");
  for (int from_file = 0; from_file < 2; ++from_file) {
    try {
      if (from_file == 1) {
        (void)read_speed_profile_csv(p);
      } else {
        (void)parse_speed_profile_csv(huge + "\n0,1\n", "big.csv");
      }
      ADD_FAILURE() << "accepted";
    } catch (const CsvError& e) {
      EXPECT_LT(std::string(e.what()).size(), 300u + p.string().size()) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(":1: line longer than 1024 bytes"));
    }
  }
  std::filesystem::remove(p);
}

// ---- Grade -------------------------------------------------------------------------------

TEST(GradeCsv, ByTimeAndByDistance) {
  const GradeProfile by_t = parse_grade_csv("t,beta_deg\n0,0\n10,5\n20,-5\n", "g.csv");
  EXPECT_EQ(by_t.domain(), GradeDomain::kTime);
  EXPECT_NEAR(by_t.beta(5.0, 1e6), 2.5 * kPi / 180, 1e-15);
  EXPECT_NEAR(by_t.beta(30.0, 0.0), -5.0 * kPi / 180, 1e-15);
  EXPECT_EQ(by_t.breakpoints(), (std::vector<double>{0.0, 10.0, 20.0}));
  EXPECT_TRUE(by_t.warnings().empty());

  const GradeProfile by_x = parse_grade_csv("x,beta_deg\n0,10\n100,10\n200,35\n", "road.csv");
  EXPECT_EQ(by_x.domain(), GradeDomain::kDistance);
  EXPECT_NEAR(by_x.beta(1e6, 50.0), 10.0 * kPi / 180, 1e-15);
  EXPECT_NEAR(by_x.beta(0.0, 150.0), 22.5 * kPi / 180, 1e-15);
  ASSERT_EQ(by_x.warnings().size(), 1u);  // 35° is beyond Table 1's ±30°
  EXPECT_NE(by_x.warnings()[0].find("road.csv:4"), std::string::npos) << by_x.warnings()[0];
}

// An elevation profile: on a parabolic road h = x²/2000 with equally spaced knots the centred
// chord slope through a knot's neighbours is the exact derivative x/1000, so β_i =
// atan(x_i/1000) at the interior knots; one-sided at the ends; linear in between.
TEST(GradeCsv, FromElevationByDistance) {
  const GradeProfile road =
      parse_grade_csv("x,altitude_m\n0,0\n100,5\n200,20\n300,45\n400,80\n", "route.csv");
  EXPECT_EQ(road.domain(), GradeDomain::kDistance);
  EXPECT_EQ(road.breakpoints(), (std::vector<double>{0.0, 100.0, 200.0, 300.0, 400.0}));
  EXPECT_NEAR(road.beta(0.0, 100.0), std::atan(0.1), 1e-15);
  EXPECT_NEAR(road.beta(0.0, 300.0), std::atan(0.3), 1e-15);
  EXPECT_NEAR(road.beta(0.0, 0.0), std::atan(5.0 / 100.0), 1e-15);     // one-sided
  EXPECT_NEAR(road.beta(0.0, 400.0), std::atan(35.0 / 100.0), 1e-15);  // one-sided
  EXPECT_NEAR(road.beta(0.0, 200.0), std::atan(0.2), 1e-15);
  EXPECT_NEAR(road.beta(0.0, 150.0), 0.5 * (std::atan(0.1) + std::atan(0.2)), 1e-15);
  EXPECT_NE(road.description().find("elevation"), std::string::npos);
  // A constant 10 % road is atan(0.1) everywhere, whatever the spacing.
  const GradeProfile ramp = parse_grade_csv("x,altitude_m\n0,100\n50,105\n250,125\n", "r.csv");
  for (const double x : {0.0, 25.0, 50.0, 200.0, 250.0, 1e4})
    EXPECT_NEAR(ramp.beta(0.0, x), std::atan(0.1), 1e-15) << x;
  const BadCsv cases[] = {
      {"one row", "x,altitude_m\n0,5\n", 2, "", "at least 2 rows"},
      {"nan altitude", "x,altitude_m\n0,0\n1,nan\n", 3, "nan", "non-finite"},
  };
  for (const BadCsv& c : cases) expect_csv_error(c, true);
  try {
    parse_grade_csv("x,altitude_m\n0,0\n1,100\n", "cliff.csv");  // atan(100) = 89.4 deg
    ADD_FAILURE() << "a cliff accepted";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("grade beyond +/-89 deg in column altitude_m"),
              std::string::npos)
        << e.what();
  }
}

TEST(GradeCsv, RejectsMalformedInputAndImpossibleGrades) {
  const BadCsv cases[] = {
      {"grade of 95 deg", "t,beta_deg\n0,95\n", 2, "95", "grade beyond +/-89 deg"},
      {"grade of -90 deg", "t,beta_deg\n0,10\n1,-90\n", 3, "-90", "grade beyond"},
      {"radians header", "t,beta\n0,0.1\n", 1, "t,beta", "expected 't,beta_deg' or 'x,beta_deg'"},
      {"distance not increasing", "x,beta_deg\n0,1\n0,2\n", 3, "0", "column x is not strictly"},
      {"empty", "", 0, "", "empty file"},
      {"ragged", "x,beta_deg\n0\n", 2, "0", "ragged row"},
      {"inf grade", "t,beta_deg\n0,inf\n", 2, "inf", "non-finite"},
  };
  for (const BadCsv& c : cases) expect_csv_error(c, true);
}

TEST(GradeProfile, NoneAndConstant) {
  EXPECT_EQ(GradeProfile::none().beta(3.0, 4.0), 0.0);
  const GradeProfile ten = GradeProfile::constant_deg(10.0);
  EXPECT_NEAR(ten.beta(0.0, 0.0), 0.17453292519943295, 1e-16);  // the paper's 10° = 0.175 rad
  EXPECT_TRUE(ten.warnings().empty());
  EXPECT_EQ(GradeProfile::constant_deg(-35.0).warnings().size(), 1u);
  EXPECT_THROW(GradeProfile::constant_deg(95.0), std::invalid_argument);
  EXPECT_THROW(GradeProfile::constant_deg(std::nan("")), std::invalid_argument);
  EXPECT_THAT([] { (void)GradeProfile::constant_deg(-89.5); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("-89.5")));
}

// ---- Random grade ------------------------------------------------------------------------

TEST(RandomGrade, SameSeedSameBytesOtherSeedOtherRoad) {
  const GradeProfile a = GradeProfile::random(7);
  const GradeProfile b = GradeProfile::random(7);
  const GradeProfile c = GradeProfile::random(8);
  ASSERT_EQ(a.knot_values_rad().size(), 2001u);  // 20 s at 10 ms
  EXPECT_EQ(std::memcmp(a.knot_values_rad().data(), b.knot_values_rad().data(),
                        a.knot_values_rad().size() * sizeof(double)),
            0);
  EXPECT_NE(a.knot_values_rad(), c.knot_values_rad());
  EXPECT_EQ(a.description(), b.description());
  EXPECT_NE(a.description().find("seed=7"), std::string::npos);
  EXPECT_EQ(a.domain(), GradeDomain::kTime);
  EXPECT_TRUE(a.breakpoints().empty());
}

TEST(RandomGrade, VarianceAndCorrelationOfTheUnclippedProcess) {
  // Certificates of the documented spectrum: over a record of 20 000 s (10⁴ correlation
  // times, 2·10⁶ samples) the sample variance of the stationary Gauss–Markov process must be
  // within a few % of σ² = π/10 rad² (for an exponential autocorrelation its relative
  // standard error is about √(2τ/T) = 1.4 % here: 5 % is 3.5 standard errors), and the
  // autocorrelation at lag τ must be e^{−1}.
  const double step = 0.01, tau = 2.0, variance = kPi / 10;
  const std::size_t n = 2'000'000;
  const std::vector<double> x = gauss_markov_samples(n, step, tau, variance, 12345);
  double mean = 0.0;
  for (const double v : x) mean += v;
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (const double v : x) var += (v - mean) * (v - mean);
  var /= static_cast<double>(n - 1);
  EXPECT_NEAR(var, variance, 0.05 * variance);
  EXPECT_NEAR(mean, 0.0, 0.05);  // standard error √(2τσ²/T) ≈ 0.008
  const std::size_t lag = 200;   // τ / Δ
  double acf = 0.0;
  for (std::size_t k = 0; k + lag < n; ++k) acf += (x[k] - mean) * (x[k + lag] - mean);
  acf /= static_cast<double>(n - lag) * var;
  EXPECT_NEAR(acf, std::exp(-1.0), 0.03);
}

TEST(RandomGrade, ClippingAtTable1RangeIsRespected) {
  // With σ = √(π/10) = 0.5605 rad = 32.1° and the clip at 30° = 0.5236 rad, the fraction of
  // time at a clip is P(|Z| > 0.5236/0.5605) = 2 (1 − Φ(0.934)) = 0.350.
  RandomGradeOptions o;
  o.duration_s = 20000.0;
  const GradeProfile g = GradeProfile::random(99, o);
  const double clip = 30.0 * kPi / 180;
  std::size_t at_clip = 0;
  for (const double b : g.knot_values_rad()) {
    EXPECT_LE(std::abs(b), clip);
    if (std::abs(b) == clip) ++at_clip;
  }
  const double fraction =
      static_cast<double>(at_clip) / static_cast<double>(g.knot_values_rad().size());
  EXPECT_NEAR(fraction, 0.350, 0.02);
  // Between grid points the interpolant stays inside the clip too.
  for (int k = 0; k < 10000; ++k) EXPECT_LE(std::abs(g.beta(k * 0.00731, 0.0)), clip);
  ASSERT_FALSE(g.warnings().empty());
  EXPECT_NE(g.warnings()[0].find("clipped"), std::string::npos);
}

TEST(RandomGrade, ByDistanceAndBadOptions) {
  RandomGradeOptions o;
  o.domain = GradeDomain::kDistance;
  const GradeProfile g = GradeProfile::random(3, o);
  EXPECT_EQ(g.domain(), GradeDomain::kDistance);
  EXPECT_EQ(g.knot_values_rad().size(), 4001u);                // 1000 m at 0.25 m
  EXPECT_EQ(g.beta(0.0, 10.0), g.beta(99.0, 10.0));            // depends on x only
  EXPECT_EQ(g.beta(0.0, 5000.0), g.knot_values_rad().back());  // held past the end
  RandomGradeOptions bad;
  bad.variance_rad2 = -1.0;
  EXPECT_THROW(GradeProfile::random(1, bad), std::invalid_argument);
  bad = {};
  bad.clip_deg = 95.0;
  EXPECT_THROW(GradeProfile::random(1, bad), std::invalid_argument);
  bad = {};
  bad.grid_step_s = 0.0;
  EXPECT_THROW(GradeProfile::random(1, bad), std::invalid_argument);
  EXPECT_THROW(gauss_markov_samples(0, 0.1, 1.0, 1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::sim
