// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/profiles.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <system_error>

#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/plant/paper_data.h"

namespace hevctl::sim {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

std::string_view trim(std::string_view s) {
  const auto space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

// Two numeric columns under a fixed header.
struct CsvColumns {
  std::string header;       // the matched header, e.g. "t,v_ref"
  std::string first_name;   // "t"
  std::string second_name;  // "v_ref"
  std::vector<double> first;
  std::vector<double> second;
  std::vector<int> lines;  // 1-based line of each row
};

// Splits `line` at commas into trimmed cells.
std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim(line.substr(start)));
      break;
    }
    cells.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
  return cells;
}

double parse_cell(std::string_view cell, std::string_view source, int line,
                  std::string_view column) {
  std::string_view digits = cell;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (cell.empty() || digits.empty() || ptr != end ||
      (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    throw CsvError(std::string(source), line, std::string(cell),
                   cell.empty() ? "empty cell in column " + std::string(column)
                                : "non-numeric value in column " + std::string(column));
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
    throw CsvError(
        std::string(source), line, std::string(cell),
        "non-finite value (NaN, infinity or out of double range) in column " + std::string(column));
  }
  return value;
}

// The lines of a CSV input, from text in memory or streamed from a file in blocks, each at
// most core::kMaxCsvLineBytes long and at most INT_MAX of them (a longer line is CsvError:
// /dev/zero is one endless line, and it is refused after its first kilobyte).
class CsvLines {
 public:
  CsvLines(std::string_view text, std::string_view source) : text_(text), source_(source) {}
  CsvLines(std::istream& in, std::string_view source) : in_(&in), source_(source) {}

  // The next line, without its '\n', in `line` (valid until the next call); false after the
  // last. A final line without '\n' counts; the text after a final '\n' is an empty line.
  bool next(std::string_view& line) {
    if (done_) return false;
    if (number_ == std::numeric_limits<int>::max()) {
      throw CsvError(std::string(source_), number_, "",
                     "more than " + std::to_string(number_) + " lines");
    }
    ++number_;
    if (in_ == nullptr) {
      const std::size_t nl = text_.find('\n', pos_);
      const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
      if (end - pos_ > core::kMaxCsvLineBytes) too_long(text_.substr(pos_, end - pos_));
      line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      done_ = nl == std::string_view::npos;
      return true;
    }
    line_.clear();
    while (true) {
      if (block_pos_ == block_.size()) {
        block_.resize(kBlockBytes);
        in_->read(block_.data(), static_cast<std::streamsize>(block_.size()));
        block_.resize(static_cast<std::size_t>(in_->gcount()));
        block_pos_ = 0;
        if (block_.empty()) {
          if (in_->bad()) throw CsvError(std::string(source_), 0, "", "cannot read the file");
          done_ = true;
          line = line_;
          return true;
        }
      }
      const std::size_t nl = block_.find('\n', block_pos_);
      const std::size_t end = nl == std::string::npos ? block_.size() : nl;
      line_.append(block_, block_pos_, end - block_pos_);
      if (line_.size() > core::kMaxCsvLineBytes) too_long(line_);
      block_pos_ = nl == std::string::npos ? block_.size() : nl + 1;
      if (nl != std::string::npos) {
        line = line_;
        return true;
      }
    }
  }
  int number() const { return number_; }

 private:
  static constexpr std::size_t kBlockBytes = 1 << 16;
  [[noreturn]] void too_long(std::string_view line) const {
    throw CsvError(std::string(source_), number_, std::string(line.substr(0, 40)),
                   "line longer than " + std::to_string(core::kMaxCsvLineBytes) +
                       " bytes (core::kMaxCsvLineBytes): not a two-column CSV; it begins");
  }
  std::string_view text_;
  std::istream* in_ = nullptr;
  std::string_view source_;
  std::size_t pos_ = 0;
  std::string block_;
  std::size_t block_pos_ = 0;
  std::string line_;
  int number_ = 0;
  bool done_ = false;
};

// Parses a two-column CSV whose header is one of `headers` ("a,b").
CsvColumns parse_two_columns(CsvLines& lines, std::string_view source,
                             const std::vector<std::string_view>& headers) {
  CsvColumns out;
  bool have_header = false;
  int header_line = 0;
  std::string expected;
  for (std::size_t i = 0; i < headers.size(); ++i) {
    expected += (i ? "' or '" : "'") + std::string(headers[i]);
  }
  expected += "'";
  std::string_view raw;
  while (lines.next(raw)) {
    const int line_number = lines.number();
    if (line_number == 1 && raw.starts_with("\xEF\xBB\xBF")) raw.remove_prefix(3);
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    const std::vector<std::string_view> cells = split_cells(line);
    if (!have_header) {
      std::string normalized;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        normalized += (i ? "," : "") + std::string(cells[i]);
      }
      const auto match = std::find(headers.begin(), headers.end(), normalized);
      if (match == headers.end()) {
        throw CsvError(std::string(source), line_number, std::string(line),
                       "wrong or missing header: expected " + expected + ", got");
      }
      out.header = normalized;
      out.first_name = std::string(cells[0]);
      out.second_name = std::string(cells[1]);
      have_header = true;
      header_line = line_number;
      continue;
    }
    if (cells.size() != 2) {
      throw CsvError(std::string(source), line_number, std::string(line),
                     "ragged row: " + std::to_string(cells.size()) + " cells, expected 2 (" +
                         out.header + ")");
    }
    const double a = parse_cell(cells[0], source, line_number, out.first_name);
    const double b = parse_cell(cells[1], source, line_number, out.second_name);
    if (!out.first.empty() && !(a > out.first.back())) {
      throw CsvError(std::string(source), line_number, std::string(cells[0]),
                     "column " + out.first_name +
                         " is not strictly increasing: " + core::format_value(a) + " follows " +
                         core::format_value(out.first.back()) + " (line " +
                         std::to_string(out.lines.back()) + ");");
    }
    if (out.first.size() == core::kMaxCsvRows) {
      throw CsvError(
          std::string(source), line_number, "",
          "more than " + std::to_string(core::kMaxCsvRows) + " data rows (core::kMaxCsvRows)");
    }
    out.first.push_back(a);
    out.second.push_back(b);
    out.lines.push_back(line_number);
  }
  if (!have_header) {
    throw CsvError(std::string(source), 0, "", "empty file: expected the header " + expected);
  }
  if (out.first.empty()) {
    throw CsvError(std::string(source), header_line, "", "no data rows after the header");
  }
  return out;
}

CsvColumns parse_two_columns(std::string_view text, std::string_view source,
                             const std::vector<std::string_view>& headers) {
  CsvLines lines(text, source);
  return parse_two_columns(lines, source, headers);
}

// Streams `path` (core::open_input_file's checks: a missing file, a directory).
CsvColumns read_two_columns(const std::filesystem::path& path,
                            const std::vector<std::string_view>& headers) {
  const std::string source = path.string();
  std::ifstream in;
  try {
    in = core::open_input_file(path, "file");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw CsvError(source, 0, "", what.substr(what.find("': ") + 3));
  }
  CsvLines lines(in, source);
  return parse_two_columns(lines, source, headers);
}

// A speed column under the header t,NAME: non-negative.
void check_speeds(const CsvColumns& c, std::string_view source) {
  for (std::size_t i = 0; i < c.second.size(); ++i) {
    if (c.second[i] < 0.0) {
      throw CsvError(
          std::string(source), c.lines[i], core::format_value(c.second[i]),
          "negative speed in column " + c.second_name + " (m/s; the vehicle has no reverse)");
    }
  }
}

// A standard normal pair from two 64-bit words: Box–Muller on 53-bit uniforms.
struct NormalSource {
  explicit NormalSource(std::uint64_t seed) : engine(seed) {}
  double next() {
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    constexpr double kTwoPow53 = 9007199254740992.0;
    const double u1 = (static_cast<double>(engine() >> 11) + 1.0) / kTwoPow53;  // (0, 1]
    const double u2 = static_cast<double>(engine() >> 11) / kTwoPow53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare = r * std::sin(a);
    has_spare = true;
    return r * std::cos(a);
  }
  std::mt19937_64 engine;
  double spare = 0.0;
  bool has_spare = false;
};

void require_positive(std::string_view who, std::string_view name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(who) + ": " + std::string(name) + " = " +
                                core::format_value(v) + " must be finite and > 0");
  }
}

std::string grade_range_warning(double deg, const std::string& where) {
  return "grade " + core::format_value(deg) + " deg" + where + " is beyond Table 1's range of +/-" +
         core::format_value(kTable1GradeDeg) + " deg";
}

}  // namespace

// ---- CsvError -----------------------------------------------------------------------------

CsvError::CsvError(std::string file, int line, std::string value, const std::string& reason)
    : std::invalid_argument(core::excerpt(file) + ":" + std::to_string(line) + ": " + reason +
                            (value.empty() ? std::string() : " '" + core::excerpt(value) + "'")),
      file_(std::move(file)),
      line_(line),
      value_(std::move(value)) {}

// ---- PiecewiseLinear ----------------------------------------------------------------------

PiecewiseLinear::PiecewiseLinear(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  if (x_.empty()) throw std::invalid_argument("PiecewiseLinear: no knots");
  if (x_.size() != y_.size()) {
    throw std::invalid_argument("PiecewiseLinear: " + std::to_string(x_.size()) +
                                " abscissae but " + std::to_string(y_.size()) + " values");
  }
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i])) {
      throw std::invalid_argument("PiecewiseLinear: knot " + std::to_string(i) + " (" +
                                  core::format_value(x_[i]) + ", " + core::format_value(y_[i]) +
                                  ") is not finite");
    }
    if (i > 0 && !(x_[i] > x_[i - 1])) {
      throw std::invalid_argument("PiecewiseLinear: abscissae not strictly increasing: x[" +
                                  std::to_string(i) + "] = " + core::format_value(x_[i]) +
                                  " after x[" + std::to_string(i - 1) +
                                  "] = " + core::format_value(x_[i - 1]));
    }
  }
  slopes_.reserve(x_.size() - 1);
  for (std::size_t i = 0; i + 1 < x_.size(); ++i) {
    slopes_.push_back((y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]));
  }
}

double PiecewiseLinear::derivative(double x) const {
  if (x_.size() == 1 || x < x_.front() || x >= x_.back()) return 0.0;
  return slope(segment(x));
}

std::vector<double> PiecewiseLinear::kinks() const {
  std::vector<double> out;
  const std::size_t n = x_.size();
  if (n < 2) return out;
  double left = 0.0;  // held before x_0
  for (std::size_t i = 0; i < n; ++i) {
    const double right = i + 1 < n ? slopes_[i] : 0.0;  // held after x_{n-1}
    if (right != left) out.push_back(x_[i]);
    left = right;
  }
  return out;
}

// ---- ReferenceProfile ---------------------------------------------------------------------

ReferenceProfile::ReferenceProfile(PiecewiseLinear shape, std::string name)
    : shape_(std::move(shape)), name_(std::move(name)) {
  breakpoints_ = std::get<PiecewiseLinear>(shape_).kinks();
}

ReferenceProfile::ReferenceProfile(const SineReference& shape, std::string name)
    : shape_(shape), name_(std::move(name)) {
  if (!std::isfinite(shape.offset) || !std::isfinite(shape.amplitude) ||
      !std::isfinite(shape.frequency_hz) || !std::isfinite(shape.phase_rad)) {
    throw std::invalid_argument("ReferenceProfile: sine parameters must be finite (offset " +
                                core::format_value(shape.offset) + ", amplitude " +
                                core::format_value(shape.amplitude) + ", frequency " +
                                core::format_value(shape.frequency_hz) + " Hz, phase " +
                                core::format_value(shape.phase_rad) + " rad)");
  }
}

double ReferenceProfile::derivative(double t) const {
  if (const auto* p = std::get_if<PiecewiseLinear>(&shape_)) return p->derivative(t);
  const auto& s = std::get<SineReference>(shape_);
  const double w = 2.0 * std::numbers::pi * s.frequency_hz;
  return s.amplitude * w * std::cos(w * t + s.phase_rad);
}

double ReferenceProfile::next_breakpoint(double t) const {
  const auto it = std::upper_bound(breakpoints_.begin(), breakpoints_.end(), t);
  return it == breakpoints_.end() ? std::numeric_limits<double>::infinity() : *it;
}

ReferenceProfile paper_drive_profile() {
  return {PiecewiseLinear(plant::paper_array("drive_profile.times"),
                          plant::paper_array("drive_profile.speeds")),
          "paper drive profile (Section 6)"};
}

ReferenceProfile throttle_sine_reference(const ThrottleSineOptions& o) {
  const auto bad = [&](const std::string& why) {
    throw std::invalid_argument("throttle_sine_reference: " + why + " (offset " +
                                core::format_value(o.offset_rad) + " rad, amplitude " +
                                core::format_value(o.amplitude_rad) + " rad, frequency " +
                                core::format_value(o.frequency_hz) + " Hz, phase " +
                                core::format_value(o.phase_rad) + " rad)");
  };
  if (!std::isfinite(o.offset_rad) || !std::isfinite(o.amplitude_rad) ||
      !std::isfinite(o.frequency_hz) || !std::isfinite(o.phase_rad)) {
    bad("parameters must be finite");
  }
  if (o.amplitude_rad < 0.0) bad("amplitude must be >= 0");
  if (!(o.frequency_hz > 0.0)) bad("frequency must be > 0");
  if (o.offset_rad - o.amplitude_rad < 0.0 ||
      o.offset_rad + o.amplitude_rad > std::numbers::pi / 2.0) {
    bad("the sine spans [" + core::format_value(o.offset_rad - o.amplitude_rad) + ", " +
        core::format_value(o.offset_rad + o.amplitude_rad) +
        "] rad, outside the throttle's travel [0, pi/2]");
  }
  return {SineReference{o.offset_rad, o.amplitude_rad, o.frequency_hz, o.phase_rad},
          "throttle sine reference (Fig. 7)"};
}

ReferenceProfile parse_speed_profile_csv(std::string_view text, std::string_view source) {
  SpeedKnots k = parse_speed_csv(text, source, "v_ref");
  return {PiecewiseLinear(std::move(k.t), std::move(k.v)), "speed profile " + std::string(source)};
}

ReferenceProfile read_speed_profile_csv(const std::filesystem::path& path) {
  SpeedKnots k = read_speed_csv(path, "v_ref");
  return {PiecewiseLinear(std::move(k.t), std::move(k.v)), "speed profile " + path.string()};
}

SpeedKnots parse_speed_csv(std::string_view text, std::string_view source,
                           std::string_view speed_column) {
  const std::string header = "t," + std::string(speed_column);
  CsvColumns c = parse_two_columns(text, source, {header});
  check_speeds(c, source);
  return {std::move(c.first), std::move(c.second)};
}

SpeedKnots read_speed_csv(const std::filesystem::path& path, std::string_view speed_column) {
  const std::string header = "t," + std::string(speed_column);
  CsvColumns c = read_two_columns(path, {header});
  check_speeds(c, path.string());
  return {std::move(c.first), std::move(c.second)};
}

// ---- Random grade -------------------------------------------------------------------------

std::vector<double> gauss_markov_samples(std::size_t count, double step, double correlation,
                                         double variance, std::uint64_t seed) {
  if (count == 0) throw std::invalid_argument("gauss_markov_samples: count = 0");
  require_positive("gauss_markov_samples", "step", step);
  require_positive("gauss_markov_samples", "correlation", correlation);
  require_positive("gauss_markov_samples", "variance", variance);
  NormalSource normal(seed);
  const double sigma = std::sqrt(variance);
  const double phi = std::exp(-step / correlation);
  const double drive = sigma * std::sqrt(1.0 - phi * phi);  // -expm1 would not matter here
  std::vector<double> out(count);
  out[0] = sigma * normal.next();
  for (std::size_t k = 1; k < count; ++k) out[k] = phi * out[k - 1] + drive * normal.next();
  return out;
}

// ---- GradeProfile -------------------------------------------------------------------------

GradeProfile::GradeProfile(GradeDomain domain, PiecewiseLinear shape, std::string description)
    : domain_(domain), shape_(std::move(shape)), description_(std::move(description)) {}

GradeProfile GradeProfile::none() {
  return {GradeDomain::kTime, PiecewiseLinear({0.0}, {0.0}), "none"};
}

GradeProfile GradeProfile::constant_deg(double deg) {
  if (!std::isfinite(deg) || std::abs(deg) > kMaxGradeDeg) {
    throw std::invalid_argument("GradeProfile::constant_deg: grade " + core::format_value(deg) +
                                " deg is outside +/-" + core::format_value(kMaxGradeDeg) + " deg");
  }
  GradeProfile g(GradeDomain::kTime, PiecewiseLinear({0.0}, {deg / kDegPerRad}),
                 "constant " + core::format_value(deg) + " deg");
  if (std::abs(deg) > kTable1GradeDeg) g.warnings_.push_back(grade_range_warning(deg, ""));
  return g;
}

GradeProfile GradeProfile::random(std::uint64_t seed, const RandomGradeOptions& o) {
  const char* who = "GradeProfile::random";
  require_positive(who, "variance_rad2", o.variance_rad2);
  if (!std::isfinite(o.mean_rad)) {
    throw std::invalid_argument(
        std::string(who) + ": mean_rad = " + core::format_value(o.mean_rad) + " is not finite");
  }
  if (!(o.clip_deg > 0.0) || o.clip_deg > kMaxGradeDeg) {
    throw std::invalid_argument(std::string(who) +
                                ": clip_deg = " + core::format_value(o.clip_deg) +
                                " must be in (0, " + core::format_value(kMaxGradeDeg) + "]");
  }
  const bool by_time = o.domain == GradeDomain::kTime;
  const double correlation = by_time ? o.correlation_time_s : o.correlation_length_m;
  const double step = by_time ? o.grid_step_s : o.grid_step_m;
  const double length = by_time ? o.duration_s : o.distance_m;
  require_positive(who, by_time ? "correlation_time_s" : "correlation_length_m", correlation);
  require_positive(who, by_time ? "grid_step_s" : "grid_step_m", step);
  require_positive(who, by_time ? "duration_s" : "distance_m", length);
  const double intervals = std::ceil(length / step - 1e-9);
  if (intervals > 1e8) {
    throw std::invalid_argument(std::string(who) + ": " + core::format_value(intervals) +
                                " grid points requested (length / step), more than 1e8");
  }
  const std::size_t count = static_cast<std::size_t>(intervals) + 1;
  std::vector<double> beta = gauss_markov_samples(count, step, correlation, o.variance_rad2, seed);
  const double clip = o.clip_deg / kDegPerRad;
  std::size_t clipped = 0;
  std::vector<double> x(count);
  for (std::size_t k = 0; k < count; ++k) {
    x[k] = static_cast<double>(k) * step;
    const double b = o.mean_rad + beta[k];
    beta[k] = std::clamp(b, -clip, clip);
    if (beta[k] != b) ++clipped;
  }
  std::ostringstream d;
  d << "random seed=" << seed << " (Gauss-Markov by " << (by_time ? "time" : "distance")
    << ", variance " << core::format_value(o.variance_rad2) << " rad^2, mean "
    << core::format_value(o.mean_rad) << " rad, correlation " << core::format_value(correlation)
    << (by_time ? " s" : " m") << ", grid " << core::format_value(step) << (by_time ? " s" : " m")
    << " over " << core::format_value(length) << (by_time ? " s" : " m") << ", clipped to +/-"
    << core::format_value(o.clip_deg) << " deg)";
  GradeProfile g(o.domain, PiecewiseLinear(std::move(x), std::move(beta)), d.str());
  std::ostringstream w;
  w.precision(3);
  w << "random grade: " << 100.0 * static_cast<double>(clipped) / static_cast<double>(count)
    << " % of the grid points clipped at +/-" << o.clip_deg << " deg";
  g.warnings_.push_back(w.str());
  return g;
}

GradeProfile GradeProfile::piecewise_linear(GradeDomain domain, PiecewiseLinear beta_rad,
                                            std::string description,
                                            std::vector<std::string> warnings) {
  for (std::size_t i = 0; i < beta_rad.y().size(); ++i) {
    const double deg = beta_rad.y()[i] * kDegPerRad;
    if (std::abs(deg) > kMaxGradeDeg) {
      throw std::invalid_argument("GradeProfile::piecewise_linear: knot " + std::to_string(i) +
                                  " has grade " + core::format_value(deg) + " deg, outside +/-" +
                                  core::format_value(kMaxGradeDeg) + " deg");
    }
  }
  GradeProfile g(domain, std::move(beta_rad), std::move(description));
  g.breakpoints_ = g.shape_.kinks();
  g.warnings_ = std::move(warnings);
  return g;
}

namespace {
const std::vector<std::string_view> kGradeHeaders = {"t,beta_deg", "x,beta_deg", "x,altitude_m"};
GradeProfile grade_from_columns(CsvColumns c, std::string_view source);
}  // namespace

GradeProfile parse_grade_csv(std::string_view text, std::string_view source) {
  return grade_from_columns(parse_two_columns(text, source, kGradeHeaders), source);
}

GradeProfile read_grade_csv(const std::filesystem::path& path) {
  return grade_from_columns(read_two_columns(path, kGradeHeaders), path.string());
}

namespace {
GradeProfile grade_from_columns(CsvColumns c, std::string_view source) {
  const bool elevation = c.second_name == "altitude_m";
  if (elevation) {
    // A route's elevation: the grade at each knot is atan of the chord slope through its
    // neighbours (the centred difference (h[i+1] − h[i−1])/(x[i+1] − x[i−1]), one-sided at the
    // ends; exact for a parabolic road with equally spaced knots), linear between the knots:
    // continuous, where the raw atan(Δh/Δx) of each segment would jump at every knot. Degrees from
    // here on, as beta_deg.
    const std::size_t n = c.first.size();
    if (n < 2) {
      throw CsvError(std::string(source), c.lines.empty() ? 1 : c.lines[0], "",
                     "an elevation profile needs at least 2 rows (x, altitude_m) for a slope");
    }
    std::vector<double> deg(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t lo = i == 0 ? 0 : i - 1;
      const std::size_t hi = i + 1 == n ? n - 1 : i + 1;
      const double slope = (c.second[hi] - c.second[lo]) / (c.first[hi] - c.first[lo]);
      deg[i] = std::atan(slope) * kDegPerRad;
    }
    c.second = std::move(deg);
  }
  const GradeDomain domain = c.first_name == "t" ? GradeDomain::kTime : GradeDomain::kDistance;
  std::size_t beyond = 0;
  std::string first_beyond;
  for (std::size_t i = 0; i < c.second.size(); ++i) {
    const double deg = c.second[i];
    if (std::abs(deg) > kMaxGradeDeg) {
      throw CsvError(
          std::string(source), c.lines[i], core::format_value(deg),
          "grade beyond +/-" + core::format_value(kMaxGradeDeg) + " deg in column " +
              (elevation ? std::string("altitude_m (the slope there)") : std::string("beta_deg")));
    }
    if (std::abs(deg) > kTable1GradeDeg) {
      if (beyond++ == 0) {
        first_beyond = std::string(source) + ":" + std::to_string(c.lines[i]) + ": " +
                       grade_range_warning(deg, "");
      }
    }
    c.second[i] = deg / kDegPerRad;
  }
  std::vector<std::string> warnings;
  if (beyond > 0) {
    warnings.push_back(first_beyond +
                       (beyond > 1 ? " (and " + std::to_string(beyond - 1) + " more rows beyond it)"
                                   : std::string()));
  }
  return GradeProfile::piecewise_linear(
      domain, PiecewiseLinear(std::move(c.first), std::move(c.second)),
      "file:" + std::string(source) +
          (domain == GradeDomain::kTime
               ? " (by time)"
               : (elevation ? " (by distance, from elevation: atan of the centred chord slope)"
                            : " (by distance)")),
      std::move(warnings));
}

}  // namespace

}  // namespace hevctl::sim
