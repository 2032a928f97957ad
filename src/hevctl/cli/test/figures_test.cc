// SPDX-License-Identifier: GPL-3.0-or-later
// The figures of the commands that make data (issue 20), end to end: each command's figures
// rendered for real by gnuplot under --out, the data behind each (its long-form CSV) equal to
// what the command writes in its own CSV and JSON files, and figures.html loaded in headless
// Chromium with every image loaded. Identical bytes on a rerun are checked, figures included,
// by reproducible_outputs_test. A missing gnuplot is exit 1 naming it, with nothing written.
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/lti/polynomial.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/study/kharitonov_study.h"
#include "hevctl/study/paper_figures.h"
#include "hevctl/test_support/files.h"

#include "cli_runner.h"
#include "render_check.h"

namespace hevctl::cli {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::images_loaded_in_chromium;
using testing::run;

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

fs::path fresh_dir(const std::string& name) {
  return hevctl::test_support::fresh_path("figures_" + name);
}

using Points = std::vector<std::pair<double, double>>;
// A figure's long-form CSV (panel,series,x,y) by (panel, series label).
using FigureData = std::map<std::pair<int, std::string>, Points>;
using test_support::read_file;

FigureData figure_data(const fs::path& csv) {
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "panel,series,x,y") << csv;
  FigureData data;
  while (std::getline(in, line)) {
    const std::size_t c1 = line.find(',');
    const int panel = std::stoi(line.substr(0, c1));
    // The label is quoted, "" for a quote inside.
    std::string label;
    std::size_t i = c1 + 2;
    for (; i < line.size(); ++i) {
      if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        label += '"';
        ++i;
      } else if (line[i] == '"') {
        break;
      } else {
        label += line[i];
      }
    }
    const std::string rest = line.substr(i + 2);
    const std::size_t c = rest.find(',');
    data[{panel, label}].emplace_back(std::stod(rest.substr(0, c)), std::stod(rest.substr(c + 1)));
  }
  return data;
}

const Points& series(const FigureData& d, int panel, const std::string& label) {
  static const Points kNone;
  const auto it = d.find({panel, label});
  if (it == d.end()) {
    std::string labels;
    for (const auto& [key, points] : d)
      labels += " [" + std::to_string(key.first) + "] " + key.second;
    ADD_FAILURE() << "no series '" << label << "' in panel " << panel << "; the figure has"
                  << labels;
    return kNone;
  }
  return it->second;
}

// The first series of `panel` whose label starts with `prefix`.
const Points& series_starting(const FigureData& d, int panel, const std::string& prefix) {
  for (const auto& [key, points] : d)
    if (key.first == panel && key.second.rfind(prefix, 0) == 0) return points;
  return series(d, panel, prefix);
}

// A numeric CSV with a header: column name -> values (non-numbers as NaN).
std::map<std::string, std::vector<double>> csv_columns(const fs::path& path) {
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t k = 0;
    for (std::string cell; std::getline(row, cell, ',') && k < names.size(); ++k) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      columns[names[k]].push_back(end != cell.c_str() ? x : std::nan(""));
    }
  }
  return columns;
}

bool close(double a, double b, double rel = 1e-9) {
  return std::abs(a - b) <= rel * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

// Every figure the command wrote (fig-*.svg) has its PNG and CSV, and figures.html shows them
// all in Chromium. Returns the figure ids.
std::vector<std::string> expect_figures_render(const fs::path& dir, std::size_t expected) {
  std::vector<std::string> ids;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("fig-", 0) == 0 && name.ends_with(".svg")) {
      const std::string id = name.substr(0, name.size() - 4);
      ids.push_back(id);
      EXPECT_GT(fs::file_size(dir / (id + ".png")), 1000U) << id;
      EXPECT_TRUE(fs::exists(dir / (id + ".csv"))) << id;
      EXPECT_NE(read_file(dir / "figures.html").find("src=\"" + id + ".svg\""), std::string::npos);
    }
  }
  EXPECT_EQ(ids.size(), expected) << dir;
  const fs::path profile = dir.string() + "_chromium";
  fs::create_directories(profile);
  const auto [loaded, total] = images_loaded_in_chromium(dir / "figures.html", profile);
  EXPECT_EQ(total, static_cast<int>(expected));
  EXPECT_EQ(loaded, total);
  fs::remove_all(profile);
  return ids;
}

TEST(CliFigures, SimulateDrawsTheTrajectoryCsvRows) {
  const test_support::ScratchDir scratch("figures_simulate");  // removed also on a failure
  const fs::path dir = scratch / "out";
  const CommandResult r = run("simulate --t-final 8 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_figures_render(dir, 4);
  auto tr = csv_columns(dir / "trajectory.csv");
  const struct {
    const char* figure;
    const char* label;
    const char* column;
    double scale;
  } checks[] = {{"fig-speed", "speed V", "v", 1.0},
                {"fig-speed", "reference v_ref", "v_ref", 1.0},
                {"fig-throttle", "throttle angle theta", "theta", kDegPerRad},
                {"fig-throttle", "reference theta_ref", "theta_ref", kDegPerRad},
                {"fig-armature-voltage", "armature voltage e_a", "e_a", 1.0},
                {"fig-grade", "road grade beta", "beta", kDegPerRad}};
  for (const auto& c : checks) {
    const FigureData data = figure_data(dir / (std::string(c.figure) + ".csv"));
    const Points& p = series(data, 1, c.label);
    // 801 rows (8 s logged every 10 ms): every one drawn.
    ASSERT_EQ(p.size(), tr["t"].size()) << c.figure << " " << c.label;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(p[i].first, tr["t"][i]) << c.figure << " row " << i;
      ASSERT_TRUE(close(p[i].second, c.scale * tr[c.column][i], 1e-15)) << c.figure << " row " << i;
    }
  }
  // The paper's profile with the PID: Fig. 8.
  EXPECT_NE(read_file(dir / "figures.html").find("Fig. 8: Vehicle speed"), std::string::npos);
}

TEST(CliFigures, SimulateDrawsTheCycleBandAndTheGradeByDistance) {
  const test_support::ScratchDir scratch("figures_cycle");  // removed also on a failure
  const fs::path dir = scratch / "out";
  const fs::path grade = scratch / "grade.csv";
  { std::ofstream(grade) << "x,beta_deg\n0,0\n50,2\n150,-1\n400,1\n"; }
  const CommandResult r = run("simulate --profile cycle:nedc --t-final 60 --grade " +
                              grade.string() + " --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_figures_render(dir, 5);
  auto tr = csv_columns(dir / "trajectory.csv");
  // (a) of the cycle figure: V at the trajectory's rows at whole seconds.
  const FigureData cycle = figure_data(dir / "fig-cycle-nedc.csv");
  const Points& v = series(cycle, 1, "speed V (pid)");
  ASSERT_EQ(v.size(), 61U);
  std::size_t row = 0;
  for (const auto& [t, y] : v) {
    while (row < tr["t"].size() && std::abs(tr["t"][row] - t) > 1e-6) ++row;
    ASSERT_LT(row, tr["t"].size()) << t;
    EXPECT_EQ(y, tr["v"][row]) << t;
  }
  // The grade by the distance travelled: the trapezoidal integral of trajectory.csv's v, at
  // every 4th of its 6001 rows (at most study::kMaxFigureRows are drawn).
  const FigureData grade_data = figure_data(dir / "fig-grade.csv");
  const Points& g = series(grade_data, 1, "road grade beta");
  const std::size_t n = tr["t"].size();
  const std::size_t stride = (n + study::kMaxFigureRows - 1) / study::kMaxFigureRows;
  ASSERT_EQ(n, 6001U);
  ASSERT_EQ(g.size(), (n - 1) / stride + 1);
  double x = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) x += 0.5 * (tr["v"][i] + tr["v"][i - 1]) * (tr["t"][i] - tr["t"][i - 1]);
    if (i % stride != 0) continue;
    ASSERT_TRUE(close(g[i / stride].first, x, 1e-12)) << i;
    ASSERT_TRUE(close(g[i / stride].second, kDegPerRad * tr["beta"][i], 1e-15)) << i;
  }
  EXPECT_GT(x, 50.0);  // the grade's first knots are passed
}

TEST(CliFigures, AnalyzeDrawsStepCsvAndBodeCsvWithTheMargins) {
  const test_support::ScratchDir scratch("figures_analyze");  // removed also on a failure
  const fs::path dir = scratch / "out";
  const CommandResult r =
      run("analyze --plant paper:G_N --controller paper:C_hinf --json --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_figures_render(dir, 3);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& m = j["loop"]["margins"];
  const nlohmann::json& s = j["loop"]["step"];

  auto step = csv_columns(dir / "step.csv");
  const FigureData sf = figure_data(dir / "fig-step.csv");
  const Points& y = series(sf, 1, "step response y");
  ASSERT_GT(y.size(), 20U);
  for (std::size_t i = 0; i < y.size(); ++i) {  // step.csv's first rows (10 digits)
    ASSERT_TRUE(close(y[i].first, step["t_s"][i], 1e-9)) << i;
    ASSERT_TRUE(close(y[i].second, step["y"][i], 1e-9)) << i;
  }
  EXPECT_GE(y.back().first, 3.0 * s["settling_time_s"].get<double>() - 0.2);
  EXPECT_EQ(series_starting(sf, 1, "settling (2 %)").front().first,
            s["settling_time_s"].get<double>());
  EXPECT_EQ(series_starting(sf, 1, "peak").front().second, s["peak"].get<double>());

  auto bode = csv_columns(dir / "bode.csv");
  const FigureData bf = figure_data(dir / "fig-bode.csv");
  const Points& mag = series(bf, 1, "|L|");
  const Points& phase = series(bf, 2, "arg L");
  ASSERT_EQ(mag.size(), bode["omega_rad_s"].size());
  const FigureData nf = figure_data(dir / "fig-nyquist.csv");
  const Points& nyq = series(nf, 1, "L(j omega), omega > 0");
  ASSERT_EQ(nyq.size(), mag.size());
  for (std::size_t i = 0; i < mag.size(); ++i) {
    ASSERT_TRUE(close(mag[i].first, bode["omega_rad_s"][i])) << i;
    ASSERT_TRUE(close(mag[i].second, bode["magnitude_db"][i])) << i;
    ASSERT_TRUE(close(phase[i].second, bode["phase_deg"][i])) << i;
    const std::complex<double> l = std::polar(std::pow(10.0, bode["magnitude_db"][i] / 20.0),
                                              bode["phase_deg"][i] / kDegPerRad);
    ASSERT_TRUE(close(nyq[i].first, l.real(), 1e-8 * std::max(1.0, std::abs(l)))) << i;
    ASSERT_TRUE(close(nyq[i].second, l.imag(), 1e-8 * std::max(1.0, std::abs(l)))) << i;
  }
  // GM from |L| at the phase crossover to 0 dB; PM from -180 deg at the gain crossover.
  const Points& gm = series_starting(bf, 1, "GM = ");
  EXPECT_EQ(gm[0].first, m["phase_crossover_rad_s"].get<double>());
  EXPECT_NEAR(-gm[0].second, m["gain_margin_db"].get<double>(), 1e-6);
  const Points& pm = series_starting(bf, 2, "PM = ");
  EXPECT_EQ(pm[0].first, m["gain_crossover_rad_s"].get<double>());
  EXPECT_NEAR(pm[1].second - pm[0].second, m["phase_margin_deg"].get<double>(), 1e-6);
}

TEST(CliFigures, MonteCarloHistogramsAreSamplesCsvWithTheNominal) {
  const test_support::ScratchDir scratch("figures_mc");  // removed also on a failure
  const fs::path dir = scratch / "out";
  const CommandResult r =
      run("montecarlo --controller paper:C_hinf -n 20 --threads 2 --json --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_figures_render(dir, 1);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  auto samples = csv_columns(dir / "samples.csv");
  const FigureData h = figure_data(dir / "fig-mc-histograms.csv");
  const char* columns[] = {"overshoot_pct", "rise_time_s", "settling_time_s", "gain_margin_db",
                           "phase_margin_deg"};
  for (int panel = 1; panel <= 5; ++panel) {
    const char* column = columns[panel - 1];
    std::vector<double> values;
    for (std::size_t i = 0; i < samples["stable"].size(); ++i) {
      if (samples["stable"][i] == 1.0) values.push_back(samples[column][i]);
    }
    const Points& bars = series(h, panel, "series 1");
    const study::FigureSeries expected =
        study::histogram_series(values, static_cast<int>(bars.size()), "");
    ASSERT_EQ(expected.x.size(), bars.size()) << column;
    for (std::size_t k = 0; k < bars.size(); ++k) {
      EXPECT_TRUE(close(bars[k].first, expected.x[k], 1e-12)) << column << " bin " << k;
      EXPECT_EQ(bars[k].second, expected.y[k]) << column << " bin " << k;
    }
    EXPECT_EQ(series_starting(h, panel, "nominal ").front().first,
              j["nominal"][column].get<double>())
        << column;
  }
}

TEST(CliFigures, NonlinearMonteCarloDrawsHistogramsAndTheSpeedEnvelope) {
  const test_support::ScratchDir scratch("figures_mcn");  // removed also on a failure
  const fs::path dir = scratch / "out";
  const fs::path sim = scratch / "nominal";
  const CommandResult r = run(
      "montecarlo --controller pid --mode nonlinear -n 3 --t-final 8 --threads 2 --json --out " +
      dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_figures_render(dir, 2);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  auto samples = csv_columns(dir / "samples.csv");
  const FigureData h = figure_data(dir / "fig-mc-histograms.csv");
  for (const auto& [panel, column] : {std::pair{1, "iae"}, std::pair{2, "ise"}}) {
    const Points& bars = series(h, panel, "series 1");
    const study::FigureSeries expected =
        study::histogram_series(samples[column], static_cast<int>(bars.size()), "");
    for (std::size_t k = 0; k < bars.size(); ++k) EXPECT_EQ(bars[k].second, expected.y[k]);
    EXPECT_EQ(series_starting(h, panel, "nominal ").front().first,
              j["nominal"][column].get<double>());
  }
  // The envelope's nominal trace is simulate's run of the same scenario, interpolated.
  ASSERT_EQ(run("simulate --t-final 8 --no-figures --out " + sim.string()).status, 0);
  auto tr = csv_columns(sim / "trajectory.csv");
  const FigureData e = figure_data(dir / "fig-mc-speed-envelope.csv");
  const Points& nominal = series(e, 1, "nominal");
  const Points& lo = series(e, 1, "envelope of the samples (min, max)");
  const Points& hi = series(e, 1, "series 3");
  ASSERT_EQ(nominal.size(), 401U);
  std::size_t row = 0;
  for (std::size_t k = 0; k < nominal.size(); ++k) {
    const double t = nominal[k].first;
    while (row + 1 < tr["t"].size() && tr["t"][row + 1] <= t) ++row;
    const std::size_t next = std::min(row + 1, tr["t"].size() - 1);
    const double w = next == row ? 0.0 : (t - tr["t"][row]) / (tr["t"][next] - tr["t"][row]);
    EXPECT_TRUE(close(nominal[k].second, tr["v"][row] + w * (tr["v"][next] - tr["v"][row]), 1e-12))
        << t;
    EXPECT_LE(lo[k].second, hi[k].second) << t;
  }
}

TEST(CliFigures, HinfDrawsTheCertifiedChannelsAndIterationsCsv) {
  const test_support::ScratchDir scratch("figures_hinf");  // removed also on a failure
  const fs::path dir = scratch / "out";
  const CommandResult r = run("hinf --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_figures_render(dir, 2);
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "controller.json"));
  const FigureData sigma = figure_data(dir / "fig-hinf-sigma.csv");
  const double gamma = j["gamma"].get<double>();
  EXPECT_NEAR(series_starting(sigma, 1, "gamma = ").front().second, 20.0 * std::log10(gamma),
              1e-12);
  // Each channel's peak on the 401-point grid is its certified norm (to the grid's resolution).
  for (const auto& [label, key] :
       {std::pair{"sigma(W1 S)", "W1S"}, std::pair{"sigma(W2 K S)", "W2KS"},
        std::pair{"sigma(W3 T)", "W3T"}}) {
    double peak = -1e300;
    for (const auto& [w, db] : series(sigma, 1, label)) peak = std::max(peak, db);
    const double norm_db = 20.0 * std::log10(j["channel_norms"][key].get<double>());
    EXPECT_LE(peak, norm_db + 1e-6) << label;
    EXPECT_GE(peak, norm_db - 0.1) << label;
  }
  auto it = csv_columns(dir / "iterations.csv");
  const FigureData iterations = figure_data(dir / "fig-hinf-iterations.csv");
  const Points& trial = series(iterations, 1, "trial");
  ASSERT_EQ(trial.size(), it["gamma"].size());
  for (std::size_t k = 0; k < trial.size(); ++k) {
    EXPECT_EQ(trial[k].first, it["iteration"][k]);
    EXPECT_TRUE(close(trial[k].second, it["gamma"][k], 1e-15)) << k;
  }
}

TEST(CliFigures, ReduceDrawsTheControllersOfControllerJson) {
  const test_support::ScratchDir scratch("figures_reduce");  // removed also on a failure
  const fs::path dir = scratch / "out";
  const CommandResult r = run("reduce --order 2 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_figures_render(dir, 2);
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "controller.json"));
  const lti::Polynomial num_full(j["controller"]["num"].get<std::vector<double>>());
  const lti::Polynomial den_full(j["controller"]["den"].get<std::vector<double>>());
  const lti::Polynomial num(j["num"].get<std::vector<double>>());
  const lti::Polynomial den(j["den"].get<std::vector<double>>());
  const FigureData b = figure_data(dir / "fig-reduce-bode.csv");
  for (const auto& [label, n, d] : {std::tuple{"full C (order 7)", &num_full, &den_full},
                                    std::tuple{"reduced C_r (order 2)", &num, &den}}) {
    const Points& mag = series(b, 1, label);
    ASSERT_GT(mag.size(), 100U);
    for (const auto& [w, db] : mag) {
      const std::complex<double> s(0.0, w);
      EXPECT_NEAR(db, 20.0 * std::log10(std::abs((*n)(s) / (*d)(s))), 1e-9) << label << " " << w;
    }
  }
  // The steps' peaks are the overshoots controller.json reports.
  const FigureData st = figure_data(dir / "fig-reduce-step.csv");
  for (const auto& [prefix, key] : {std::pair{"reduced C_r", "closed_loop"},
                                    std::pair{"full C", "closed_loop_full_controller"}}) {
    // The peak on the drawn grid against stepinfo's refined overshoot (final value: the loop's
    // DC gain, num(0)/(num(0) + den(0)) of C P).
    const Points& y = series_starting(st, 1, prefix);
    double peak = 0.0;
    for (const auto& point : y) peak = std::max(peak, point.second);
    const double y_final = y.back().second;
    EXPECT_NEAR(100.0 * (peak / y_final - 1.0), j[key]["overshoot_pct"].get<double>(), 2.0)
        << prefix;
    EXPECT_TRUE(j[key]["stable"].get<bool>()) << key;
  }
}

TEST(CliFigures, KharitonovDrawsTheValueSetsOfTheJsonPolynomials) {
  const test_support::ScratchDir scratch("figures_kharitonov");  // removed also on a failure
  const fs::path dir = scratch / "out";
  const CommandResult r = run("kharitonov --case paper:2 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_figures_render(dir, 1);
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "kharitonov.json"));
  study::KharitonovQuery q;
  q.paper_case = 2;  // --case paper:2
  const std::vector<double> freqs = study::value_set_frequencies(study::kharitonov_study(q));
  ASSERT_GE(freqs.size(), 2U);
  const FigureData d = figure_data(dir / "fig-value-sets.csv");
  for (std::size_t k = 0; k < freqs.size(); ++k) {
    const int panel = static_cast<int>(k) + 1;
    const Points& vertices = series(d, panel, "p1..p4 (eq 58)");
    ASSERT_EQ(vertices.size(), 4U);
    int i = 0;
    for (const char* name : {"p1", "p2", "p3", "p4"}) {
      const std::complex<double> v =
          lti::Polynomial(j["polynomials"][name].get<std::vector<double>>()).at_jw(freqs[k]);
      EXPECT_TRUE(close(vertices[i].first, v.real(), 1e-12)) << name << " panel " << panel;
      EXPECT_TRUE(close(vertices[i].second, v.imag(), 1e-12)) << name << " panel " << panel;
      ++i;
    }
    // The value set is Kharitonov's rectangle, closed: 5 points, each a vertex.
    EXPECT_EQ(series(d, panel, "value set").size(), 5U);
    EXPECT_EQ(series(d, panel, "origin"), (Points{{0.0, 0.0}}));
  }
  EXPECT_TRUE(j["robustly_stable"].get<bool>());
}

// Without gnuplot every drawing command fails with exit 1 naming it, before --out exists.
TEST(CliFigures, MissingGnuplotIsExitOneAndWritesNothing) {
  const fs::path empty = fresh_dir("no_path");
  fs::create_directories(empty);
  const std::string saved = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  const fs::path out = fresh_dir("no_gnuplot");
  ::setenv("PATH", empty.c_str(), 1);
  for (const char* args :
       {"simulate --t-final 1", "analyze --plant paper:G_N --controller gain:1e-4",
        "montecarlo --controller gain:1e-4 -n 2", "hinf", "reduce --order 2",
        "kharitonov --case paper:2"}) {
    const CommandResult r = run(std::string(args) + " --out " + out.string());
    EXPECT_EQ(r.status, 1) << args << ": " << r.err;
    EXPECT_EQ(testing::lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("cannot run 'gnuplot'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--no-figures"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // --no-figures needs no gnuplot, and writes no figure.
  const CommandResult r =
      run("analyze --plant paper:G_N --controller gain:1e-4 --no-figures --out " + out.string());
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "step.csv"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string().rfind("fig", 0), 0U) << e.path();
  fs::remove_all(out);
  fs::remove_all(empty);
}

}  // namespace
}  // namespace hevctl::cli
