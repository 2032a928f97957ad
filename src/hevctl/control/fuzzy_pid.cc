// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/fuzzy_pid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "hevctl/control/tuning.h"
#include "hevctl/core/format.h"

namespace hevctl::control {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("FuzzyPidOptions: " + what);
}

}  // namespace

namespace internal {
std::string_view embedded_stf_pid_fll();  // generated from data/fuzzy/stf_pid.fll
}  // namespace internal

std::string_view default_fuzzy_rules_text() { return internal::embedded_stf_pid_fll(); }

FuzzyInferenceSystem default_fuzzy_rules() {
  return FuzzyInferenceSystem::from_text(default_fuzzy_rules_text(), FuzzyFormat::kFll,
                                         kDefaultFuzzyRulesName);
}

std::string_view to_string(FuzzySurfaceEvaluation method) {
  return core::name_of(kFuzzySurfaceEvaluationNames, method);
}

FuzzySurfaceEvaluation parse_fuzzy_surface_evaluation(std::string_view text) {
  return core::parse_name(kFuzzySurfaceEvaluationNames, text, "fuzzy surface evaluation");
}

PidParameters fuzzy_pid_base_parameters(double sample_period) {
  PidParameters p = paper_pid_parameters(sample_period);
  p.filter_time_constant = p.gains.kd / (p.gains.kp * p.filter_n);
  validate(p);
  return p;
}

void validate(const FuzzyPidOptions& o) {
  require(std::isfinite(o.error_scale) && o.error_scale > 0.0,
          "error_scale (k_e) = " + core::format_value(o.error_scale) + ": expected finite and > 0");
  require(std::isfinite(o.error_rate_scale) && o.error_rate_scale > 0.0,
          "error_rate_scale (k_de) = " + core::format_value(o.error_rate_scale) +
              ": expected finite and > 0");
  require(
      std::isfinite(o.error_rate_filter_time_constant) && o.error_rate_filter_time_constant >= 0.0,
      "error_rate_filter_time_constant = " + core::format_value(o.error_rate_filter_time_constant) +
          ": expected finite and >= 0");
  require(std::isfinite(o.gain_min) && std::isfinite(o.gain_max) && o.gain_min >= 0.0 &&
              o.gain_min < o.gain_max,
          "gain range [" + core::format_value(o.gain_min) + ", " + core::format_value(o.gain_max) +
              "]: expected 0 <= gain_min < gain_max < inf");
  require(o.centroid_resolution >= 0,
          "centroid_resolution = " + std::to_string(o.centroid_resolution) +
              ": expected >= 0 (0: the file's)");
  require(o.table_points >= 2,
          "table_points = " + std::to_string(o.table_points) + ": expected >= 2");
  validate(o.pid);
}

FuzzyInferenceSystem load_fuzzy_rules(const std::filesystem::path& path,
                                      const FuzzyPidOptions& options) {
  FuzzyInferenceSystem rules = FuzzyInferenceSystem::from_file(path);
  // Checks the variables (throws FuzzyRuleBaseError naming what is missing).
  FuzzyPidController check_only(rules, [&] {
    FuzzyPidOptions o = options;
    o.evaluation = FuzzySurfaceEvaluation::kEngine;  // no table for a check
    return o;
  }());
  return rules;
}

struct FuzzyPidController::Surface {
  int n = 0;
  std::array<double, 2> lo{};
  std::array<double, 2> step{};
  std::vector<std::array<double, 3>> values;  // [i * n + j]: x_e node i, x_de node j
};

namespace {

FuzzyPidOptions checked(const FuzzyPidOptions& options) {
  validate(options);
  return options;
}

}  // namespace

FuzzyPidController::FuzzyPidController(const FuzzyPidOptions& options)
    : FuzzyPidController(options.rules_file.empty()
                             ? default_fuzzy_rules()
                             : FuzzyInferenceSystem::from_file(options.rules_file),
                         options) {}

FuzzyPidController::FuzzyPidController(FuzzyInferenceSystem rules, const FuzzyPidOptions& options)
    : options_(checked(options)), rules_source_(rules.source()), pid_(options_.pid) {
  const std::vector<FuzzyVariable> inputs = rules.inputs();
  const std::vector<FuzzyVariable> outputs = rules.outputs();
  input_index_ = {rules.input_index(options_.error_input),
                  rules.input_index(options_.error_rate_input)};
  output_index_ = {rules.output_index(options_.kp_output), rules.output_index(options_.ki_output),
                   rules.output_index(options_.kd_output)};
  for (int k = 0; k < 2; ++k) {
    const FuzzyVariable& v = inputs[input_index_[k]];
    if (!(std::isfinite(v.minimum) && std::isfinite(v.maximum) && v.minimum < v.maximum)) {
      throw FuzzyRuleBaseError("fuzzy rule base " + rules_source_ + ": input '" + v.name +
                               "' has range [" + core::format_value(v.minimum) + ", " +
                               core::format_value(v.maximum) + "]; expected finite, min < max");
    }
    input_lo_[k] = v.minimum;
    input_hi_[k] = v.maximum;
  }
  for (const std::size_t index : output_index_) {
    const FuzzyVariable& v = outputs[index];
    if (!(v.minimum >= 0.0 && v.maximum <= 1.0 && v.minimum < v.maximum)) {
      throw FuzzyRuleBaseError("fuzzy rule base " + rules_source_ + ": output '" + v.name +
                               "' has range [" + core::format_value(v.minimum) + ", " +
                               core::format_value(v.maximum) +
                               "]; the normalized gains K' of eq (32) need a range inside [0, 1]");
    }
  }
  if (options_.centroid_resolution > 0) rules.set_integral_resolution(options_.centroid_resolution);
  in_buffer_.resize(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    in_buffer_[i] = 0.5 * (inputs[i].minimum + inputs[i].maximum);
  }
  out_buffer_.resize(outputs.size());
  engine_ = std::make_unique<FuzzyInferenceSystem>(std::move(rules));

  if (options_.evaluation == FuzzySurfaceEvaluation::kTable) {
    auto table = std::make_shared<Surface>();
    const int n = options_.table_points;
    table->n = n;
    for (int k = 0; k < 2; ++k) {
      table->lo[k] = input_lo_[k];
      table->step[k] = (input_hi_[k] - input_lo_[k]) / (n - 1);
    }
    table->values.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      // The last node is the upper end itself (no rounding past the universe).
      const double x_e = i == n - 1 ? input_hi_[0] : table->lo[0] + i * table->step[0];
      for (int j = 0; j < n; ++j) {
        const double x_de = j == n - 1 ? input_hi_[1] : table->lo[1] + j * table->step[1];
        const NormalizedGains k = surface(x_e, x_de);
        table->values[static_cast<std::size_t>(i) * static_cast<std::size_t>(n) +
                      static_cast<std::size_t>(j)] = {k.kp, k.ki, k.kd};
      }
    }
    table_ = std::move(table);
    engine_.reset();
  }
  reset({});
}

FuzzyPidController::FuzzyPidController(const FuzzyPidController& other)
    : options_(other.options_),
      rules_source_(other.rules_source_),
      engine_(other.engine_ ? std::make_unique<FuzzyInferenceSystem>(*other.engine_) : nullptr),
      table_(other.table_),
      input_index_(other.input_index_),
      output_index_(other.output_index_),
      input_lo_(other.input_lo_),
      input_hi_(other.input_hi_),
      in_buffer_(other.in_buffer_),
      out_buffer_(other.out_buffer_),
      pid_(other.pid_),
      normalized_(other.normalized_),
      previous_e_(other.previous_e_),
      rate_(other.rate_),
      x_e_(other.x_e_),
      x_de_(other.x_de_) {}

FuzzyPidController& FuzzyPidController::operator=(const FuzzyPidController& other) {
  if (this != &other) *this = FuzzyPidController(other);
  return *this;
}

FuzzyPidController::FuzzyPidController(FuzzyPidController&&) noexcept = default;
FuzzyPidController& FuzzyPidController::operator=(FuzzyPidController&&) noexcept = default;
FuzzyPidController::~FuzzyPidController() = default;

std::unique_ptr<Controller> FuzzyPidController::clone() const {
  return std::make_unique<FuzzyPidController>(*this);
}

NormalizedGains FuzzyPidController::surface(double x_e, double x_de) {
  x_e = std::clamp(x_e, input_lo_[0], input_hi_[0]);
  x_de = std::clamp(x_de, input_lo_[1], input_hi_[1]);
  if (table_) {
    const Surface& s = *table_;
    const double a = (x_e - s.lo[0]) / s.step[0];
    const double b = (x_de - s.lo[1]) / s.step[1];
    const int i = std::clamp(static_cast<int>(a), 0, s.n - 2);
    const int j = std::clamp(static_cast<int>(b), 0, s.n - 2);
    const double u = std::clamp(a - i, 0.0, 1.0);
    const double v = std::clamp(b - j, 0.0, 1.0);
    const auto n = static_cast<std::size_t>(s.n);
    const std::size_t k00 = static_cast<std::size_t>(i) * n + static_cast<std::size_t>(j);
    const std::array<double, 3>& f00 = s.values[k00];
    const std::array<double, 3>& f01 = s.values[k00 + 1];
    const std::array<double, 3>& f10 = s.values[k00 + n];
    const std::array<double, 3>& f11 = s.values[k00 + n + 1];
    std::array<double, 3> f{};
    for (std::size_t m = 0; m < 3; ++m) {
      f[m] = (1.0 - u) * ((1.0 - v) * f00[m] + v * f01[m]) + u * ((1.0 - v) * f10[m] + v * f11[m]);
    }
    return {f[0], f[1], f[2]};
  }
  in_buffer_[input_index_[0]] = x_e;
  in_buffer_[input_index_[1]] = x_de;
  engine_->evaluate(in_buffer_, out_buffer_);
  return {out_buffer_[output_index_[0]], out_buffer_[output_index_[1]],
          out_buffer_[output_index_[2]]};
}

void FuzzyPidController::set_input_scales(double error_scale, double error_rate_scale) {
  FuzzyPidOptions o = options_;
  o.error_scale = error_scale;
  o.error_rate_scale = error_rate_scale;
  validate(o);
  options_ = std::move(o);
}

PidGains FuzzyPidController::gains_from_normalized(const NormalizedGains& k) const {
  const double span = options_.gain_max - options_.gain_min;
  auto map = [&](double kn) { return options_.gain_min + span * std::clamp(kn, 0.0, 1.0); };
  return {map(k.kp), map(k.ki), map(k.kd)};
}

void FuzzyPidController::reset(const ControllerInit& init) {
  if (!std::isfinite(init.reference) || !std::isfinite(init.measurement)) {
    throw std::invalid_argument("stf-pid reset: reference " + core::format_value(init.reference) +
                                " and measurement " + core::format_value(init.measurement) +
                                " must be finite");
  }
  previous_e_ = init.reference - init.measurement;
  rate_ = 0.0;
  x_e_ = std::clamp(options_.error_scale * previous_e_, input_lo_[0], input_hi_[0]);
  x_de_ = std::clamp(0.0, input_lo_[1], input_hi_[1]);
  normalized_ = surface(x_e_, x_de_);
  pid_.set_gains(gains_from_normalized(normalized_));
  pid_.reset(init);
}

double FuzzyPidController::update(const ControllerInput& input) {
  if (!std::isfinite(input.reference) || !std::isfinite(input.measurement)) {
    throw std::invalid_argument("stf-pid update at t = " + core::format_value(input.t) +
                                ": reference " + core::format_value(input.reference) +
                                " and measurement " + core::format_value(input.measurement) +
                                " must be finite");
  }
  const double h = options_.pid.sample_period;
  const double tf = options_.error_rate_filter_time_constant;
  const double e = input.reference - input.measurement;
  rate_ = (tf * rate_ + (e - previous_e_)) / (tf + h);
  previous_e_ = e;
  x_e_ = std::clamp(options_.error_scale * e, input_lo_[0], input_hi_[0]);
  x_de_ = std::clamp(options_.error_rate_scale * rate_, input_lo_[1], input_hi_[1]);
  normalized_ = surface(x_e_, x_de_);
  pid_.set_gains(gains_from_normalized(normalized_));
  return pid_.update(input);
}

}  // namespace hevctl::control
