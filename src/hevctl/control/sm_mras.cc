// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/sm_mras.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"

namespace hevctl::control {
namespace {

using core::format_ten_digits;

[[noreturn]] void bad(const std::string& what, double value, const std::string& expected) {
  throw std::invalid_argument("SM-MRAS option " + what + " = " + format_ten_digits(value) + ": " +
                              expected);
}

bool positive_finite(double x) { return x > 0.0 && std::isfinite(x); }

}  // namespace

std::string_view to_string(SwitchingFunction f) {
  return core::name_of(kSwitchingFunctionNames, f);
}

SwitchingFunction parse_switching_function(std::string_view text) {
  return core::parse_name(kSwitchingFunctionNames, text, "switching function");
}

std::string_view to_string(F1Terms terms) { return core::name_of(kF1TermsNames, terms); }

F1Terms parse_f1_terms(std::string_view text) {
  return core::parse_name(kF1TermsNames, text, "f1 terms");
}

void validate(const SmMrasOptions& o) {
  if (!positive_finite(o.reference_model.zeta)) bad("zeta", o.reference_model.zeta, "need > 0");
  if (!positive_finite(o.reference_model.omega_n)) {
    bad("omega_n", o.reference_model.omega_n, "need > 0 rad/s");
  }
  if (!positive_finite(o.k)) bad("k", o.k, "the sliding-surface gain (eq 37) must be > 0");
  if (!(o.hitting_gain >= 0.0) || !std::isfinite(o.hitting_gain)) {
    bad("M", o.hitting_gain, "the hitting gain (eq 51) must be >= 0");
  }
  if (o.switching == SwitchingFunction::kSaturation && !positive_finite(o.boundary_layer)) {
    bad("boundary_layer", o.boundary_layer, "sat(s/phi) needs phi > 0");
  }
  const std::size_t size = o.model_denominator.size();
  if (size < 2 || size > 10) {
    bad("model_denominator size", static_cast<double>(size),
        "need a monic polynomial of degree 1 to 9");
  }
  if (o.model_denominator[0] != 1.0) {
    bad("model_denominator[0]", o.model_denominator[0], "the design model (35) is monic");
  }
  for (std::size_t i = 1; i < size; ++i) {
    if (!std::isfinite(o.model_denominator[i])) {
      bad("model_denominator[" + std::to_string(i) + "]", o.model_denominator[i], "not finite");
    }
  }
  if (o.model_gain == 0.0 || !std::isfinite(o.model_gain)) {
    bad("model_gain", o.model_gain, "k1 must be non-zero and finite");
  }
  if (!std::isnan(o.f2) && (o.f2 == 0.0 || !std::isfinite(o.f2))) {
    bad("f2", o.f2, "must be non-zero and finite (NaN: k1)");
  }
  if (std::isnan(o.u_min) || std::isnan(o.u_max) || o.u_min > o.u_max) {
    throw std::invalid_argument(
        "SM-MRAS output limits: need u_min <= u_max, got u_min = " + format_ten_digits(o.u_min) +
        ", u_max = " + format_ten_digits(o.u_max));
  }
  if (!positive_finite(o.sample_period)) bad("sample_period", o.sample_period, "need > 0 s");
}

SmMrasOptions paper_sm_mras_options(std::string_view reference_model, double sample_period) {
  SmMrasOptions o;
  o.reference_model = paper_reference_model(reference_model);
  o.k = plant::paper_value("sm_mras.k");
  o.hitting_gain = plant::paper_value("sm_mras.M");
  const lti::TransferFunction g = plant::paper_transfer_function("G_N");
  const std::vector<double>& den = g.den().coefficients();
  o.model_denominator.assign(den.begin(), den.end());
  for (double& c : o.model_denominator) c /= den[0];
  o.model_gain = g.num().coefficients().back() / den[0];
  o.sample_period = sample_period;
  return o;
}

SmMrasController::SmMrasController(const SmMrasOptions& options)
    : options_(options),
      model_((validate(options), options.reference_model), options.sample_period,
             options.reference_hold),
      f2_(std::isnan(options.f2) ? options.model_gain : options.f2) {
  reset({});
}

void SmMrasController::reset(const ControllerInit& init) {
  check_controller_init(init, options_.u_min, options_.u_max, "SmMrasController::reset");
  model_.reset(init.measurement);
  y0_ = init.measurement;
  u0_ = init.bumpless ? init.output : 0.0;
  integral_ = 0.0;
  previous_error_ = 0.0;
  first_ = true;
  chain_.fill(0.0);
  chain_prev_.fill(0.0);
  diagnostics_ = Diagnostics{};
}

double SmMrasController::update(const ControllerInput& input) {
  if (!std::isfinite(input.reference) || !std::isfinite(input.measurement)) {
    throw std::invalid_argument("SM-MRAS update at t = " + format_ten_digits(input.t) +
                                ": non-finite reference " + format_ten_digits(input.reference) +
                                " or measurement " + format_ten_digits(input.measurement));
  }
  const double h = options_.sample_period;
  const double y_m = model_.output();
  const double y_e = y_m - input.measurement;  // eq (36)
  const double dy = input.measurement - y0_;
  const std::vector<double>& d = options_.model_denominator;
  const int n_chain = static_cast<int>(d.size()) - 2;  // J1 … J_{n−1}
  if (!first_) {
    integral_ += 0.5 * h * (y_e + previous_error_);
    // The chain J_{j+1} = ∫ J_j (J_0 = δy), each by the trapezoid on its sampled input.
    double in = dy;
    for (int j = 0; j < n_chain; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      chain_[jj] += 0.5 * h * (in + chain_prev_[jj]);
      chain_prev_[jj] = in;
      in = chain_[jj];
    }
  } else {
    double in = dy;
    for (int j = 0; j < n_chain; ++j) {
      chain_prev_[static_cast<std::size_t>(j)] = in;
      in = chain_[static_cast<std::size_t>(j)];
    }
  }
  first_ = false;
  previous_error_ = y_e;
  const double s = y_e + options_.k * integral_;  // eq (37)

  double f1 = model_.rate();  // −2ξωn y_m − ωn²/p y_m + ωn²/p r = ẏ_m (eq 34 integrated)
  if (options_.f1_terms == F1Terms::kPaper) {
    f1 += d[1] * dy;
    for (int j = 0; j < n_chain; ++j) {
      f1 += d[static_cast<std::size_t>(j) + 2] * chain_[static_cast<std::size_t>(j)];
    }
  }
  const double u_eq = (f1 + options_.k * y_e) / f2_;  // eq (50)
  double sw = 0.0;
  if (options_.switching == SwitchingFunction::kSign) {
    sw = s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);  // eq (48)
  } else {
    sw = std::clamp(s / options_.boundary_layer, -1.0, 1.0);
  }
  const double u_s = options_.hitting_gain * sw;  // eq (51)
  const double v = u0_ + u_eq + u_s;              // eqs (47), (49)
  const double u = std::clamp(v, options_.u_min, options_.u_max);

  model_.step(input.reference, input.reference_rate);

  diagnostics_.error = input.reference - input.measurement;
  diagnostics_.sliding_variable = s;
  diagnostics_.model_output = y_m;
  diagnostics_.adaptation_error = y_e;
  diagnostics_.equivalent_control = u_eq;
  diagnostics_.switching_control = u_s;
  diagnostics_.record_output(v, u);
  return u;
}

std::unique_ptr<Controller> SmMrasController::clone() const {
  return std::make_unique<SmMrasController>(*this);
}

void AdaptationErrorIntegrals::add(double t, double e) {
  if (!std::isfinite(t) || !std::isfinite(e) || (samples_ > 0 && !(t > t_))) {
    throw std::invalid_argument("adaptation-error integrals: sample (t = " + format_ten_digits(t) +
                                ", e = " + format_ten_digits(e) + ") after t = " +
                                format_ten_digits(t_) + ": need finite values at increasing times");
  }
  if (samples_ > 0) {
    const double dt = t - t_;
    const double a = e_;
    const double b = e;
    if (a * b >= 0.0) {
      iaae_ += 0.5 * dt * (std::abs(a) + std::abs(b));
    } else {  // the interpolant crosses zero at a/(a − b) of the interval
      iaae_ += 0.5 * dt * (a * a + b * b) / (std::abs(a) + std::abs(b));
    }
    isae_ += dt * (a * a + a * b + b * b) / 3.0;
  }
  max_abs_ = std::max(max_abs_, std::abs(e));
  t_ = t;
  e_ = e;
  ++samples_;
}

}  // namespace hevctl::control
