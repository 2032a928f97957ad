// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/tuning.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hevctl/core/format.h"
#include "hevctl/core/scalar_search.h"
#include "hevctl/lti/polynomial.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"

namespace hevctl::control {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using core::format_ten_digits;

// ∠G(jω) in degrees, continuous in ω for a plant whose poles and zeros all lie in the open
// left half plane: each arg(jω − r) then stays in (−90°, 90°).
double unwrapped_phase_deg(const lti::TransferFunction& g, double omega) {
  const std::complex<double> jw(0.0, omega);
  double phase = 0.0;
  for (const auto& z : g.zeros()) phase += std::arg(jw - z);
  for (const auto& p : g.poles()) phase -= std::arg(jw - p);
  return phase * kDeg;
}

// The first of `roots` not in the open left half plane, written "a + bj"; none when all are.
std::optional<std::string> first_root_outside_lhp(const std::vector<std::complex<double>>& roots) {
  for (const auto& r : roots) {
    if (!(r.real() < 0.0)) {
      return format_ten_digits(r.real()) + (r.imag() >= 0 ? " + " : " - ") +
             format_ten_digits(std::abs(r.imag())) + "j";
    }
  }
  return std::nullopt;
}

PiTuning failure(PiTuning t, TuningStatus status, std::string message) {
  t.gains = {kNaN, kNaN};
  t.status = status;
  t.message = std::move(message);
  return t;
}

void validate_spec(const PiTuningSpec& s) {
  if (!core::is_valid(kPiTuningRuleNames, s.rule)) {
    throw std::invalid_argument("PiTuningSpec: rule = " + std::to_string(static_cast<int>(s.rule)) +
                                " is not a PiTuningRule value");
  }
  if (!(s.phase_margin_deg > 0.0 && s.phase_margin_deg < 90.0)) {
    throw std::invalid_argument(
        "PiTuningSpec: phase_margin_deg = " + format_ten_digits(s.phase_margin_deg) +
        "; a PI design needs 0 < PM < 90 degrees");
  }
  if (!(std::isfinite(s.supply_voltage) && s.supply_voltage > 0.0)) {
    throw std::invalid_argument(
        "PiTuningSpec: supply_voltage = " + format_ten_digits(s.supply_voltage) +
        " V; it must be finite and > 0");
  }
  if (!(std::isfinite(s.sample_period) && s.sample_period > 0.0)) {
    throw std::invalid_argument(
        "PiTuningSpec: sample_period = " + format_ten_digits(s.sample_period) +
        " s; it must be finite and > 0");
  }
  if (s.rule == PiTuningRule::kCrossover &&
      !(std::isfinite(s.crossover_frequency) && s.crossover_frequency > 0.0)) {
    throw std::invalid_argument(
        "PiTuningSpec: crossover_frequency = " + format_ten_digits(s.crossover_frequency) +
        " rad/s; the crossover rule needs a finite value > 0");
  }
  if (s.max_iterations < 1) {
    throw std::invalid_argument(
        "PiTuningSpec: max_iterations = " + std::to_string(s.max_iterations) + "; it must be >= 1");
  }
  if (s.rule == PiTuningRule::kLambda && !std::isnan(s.crossover_frequency)) {
    throw std::invalid_argument(
        "PiTuningSpec: crossover_frequency = " + format_ten_digits(s.crossover_frequency) +
        " rad/s is chosen by the lambda rule; leave it NaN or use "
        "rule = crossover");
  }
}

// The lowest ω > 0 with f(ω) = 0, f(0+) > 0: a logarithmic scan for the first sign change,
// then TOMS 748 to machine precision (4e-16 relative). kNoSignChange (x NaN) when f stays
// positive on [lo, hi].
template <typename F>
core::SearchResult first_root(const F& f, double lo, double hi, int max_iterations) {
  const int n = 2000;
  const double ratio = std::pow(hi / lo, 1.0 / n);
  double a = lo;
  double fa = f(a);
  const core::SearchResult none{kNaN, kNaN, 0, core::SearchStatus::kNoSignChange};
  if (!(fa > 0.0)) return none;
  for (int i = 1; i <= n; ++i) {
    const double b = lo * std::pow(ratio, i);
    const double fb = f(b);
    if (fb <= 0.0) {
      return core::find_root(f, a, fa, b, fb, {.absolute = 0.0, .relative = 4e-16}, max_iterations);
    }
    a = b;
    fa = fb;
  }
  return none;
}

}  // namespace

PidGains paper_pid_gains() {
  return {plant::paper_value("pid.Kp"), plant::paper_value("pid.Ki"), plant::paper_value("pid.Kd")};
}

PidParameters paper_pid_parameters(double sample_period) {
  PidParameters p;
  p.gains = paper_pid_gains();
  p.sample_period = sample_period;
  p.u_min = 0.0;
  p.u_max = std::numbers::pi / 2.0;
  p.filter_n = 10.0;
  p.derivative_on = DerivativeOn::kError;
  p.anti_windup = AntiWindup::kClamping;
  validate(p);
  return p;
}

std::string_view to_string(PiTuningRule rule) { return core::name_of(kPiTuningRuleNames, rule); }

PiTuningRule parse_pi_tuning_rule(std::string_view text) {
  return core::parse_name(kPiTuningRuleNames, text, "PI tuning rule");
}

PiTuning tune_pi(const lti::TransferFunction& plant, const PiTuningSpec& spec) {
  validate_spec(spec);
  PiTuning t;
  t.spec = spec;
  t.plant = plant;

  const auto poles = plant.poles();
  const auto zeros = plant.zeros();
  if (poles.empty()) {
    return failure(t, TuningStatus::kUnsupportedPlant,
                   "the plant " + plant.to_string() + " is a static gain");
  }
  if (const auto p = first_root_outside_lhp(poles)) {
    return failure(t, TuningStatus::kUnsupportedPlant,
                   "the plant " + plant.to_string() + " has a pole at " + *p +
                       "; the rule needs a stable plant");
  }
  if (const auto z = first_root_outside_lhp(zeros)) {
    return failure(t, TuningStatus::kUnsupportedPlant,
                   "the plant " + plant.to_string() + " has a zero at " + *z +
                       "; the rule needs a minimum-phase plant");
  }
  const double dc = plant.dcgain();
  if (!(dc > 0.0)) {
    return failure(t, TuningStatus::kUnsupportedPlant,
                   "the plant's static gain G(0) = " + format_ten_digits(dc) +
                       " is not positive; negate the plant or the controller");
  }

  double ti = kNaN;
  double wc = kNaN;
  const double pm = spec.phase_margin_deg;
  if (spec.rule == PiTuningRule::kLambda) {
    const auto slowest = *std::min_element(
        poles.begin(), poles.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
    if (std::abs(slowest.imag()) > 1e-9 * std::abs(slowest)) {
      return failure(
          t, TuningStatus::kUnsupportedPlant,
          "the slowest pole " + format_ten_digits(slowest.real()) + " ± " +
              format_ten_digits(std::abs(slowest.imag())) +
              "j is complex; the lambda rule cancels a real pole (use rule = crossover)");
    }
    ti = -1.0 / slowest.real();
    // ∠L(jω) + 180° − PM with ∠L = ∠G + atan(ω Ti) − 90°: 90° − PM > 0 at ω → 0+.
    const auto f = [&](double w) {
      return unwrapped_phase_deg(plant, w) + std::atan(w * ti) * kDeg - 90.0 + 180.0 - pm;
    };
    double lo = std::abs(poles.front());
    double hi = lo;
    for (const auto& r : poles) lo = std::min(lo, std::abs(r)), hi = std::max(hi, std::abs(r));
    for (const auto& r : zeros) lo = std::min(lo, std::abs(r)), hi = std::max(hi, std::abs(r));
    const core::SearchResult crossover = first_root(f, 1e-4 * lo, 1e4 * hi, spec.max_iterations);
    if (crossover.status != core::SearchStatus::kNoSignChange && !crossover.converged()) {
      return failure(t, TuningStatus::kNumericalFailure,
                     "the search for the crossover where the phase of L = PI x G with Ti = " +
                         format_ten_digits(ti) +
                         " s is -180 + PM did not converge: " + core::describe(crossover));
    }
    wc = crossover.x;
    if (std::isnan(wc)) {
      return failure(t, TuningStatus::kInfeasible,
                     "the phase of L = PI x G with Ti = " + format_ten_digits(ti) +
                         " s never reaches -180 + PM = " + format_ten_digits(-180.0 + pm) +
                         " degrees (relative degree " + std::to_string(plant.relative_degree()) +
                         "): every Kp gives a larger phase margin");
    }
  } else {
    wc = spec.crossover_frequency;
    const double plant_phase = unwrapped_phase_deg(plant, wc);
    const double pi_phase = -180.0 + pm - plant_phase;  // atan(ωc Ti) − 90°
    if (!(pi_phase > -90.0 && pi_phase < 0.0)) {
      return failure(t, TuningStatus::kInfeasible,
                     "PM = " + format_ten_digits(pm) + " deg at wc = " + format_ten_digits(wc) +
                         " rad/s needs a PI phase of " + format_ten_digits(pi_phase) +
                         " deg (the plant's phase there is " + format_ten_digits(plant_phase) +
                         " deg); a PI contributes between -90 and 0 deg");
    }
    ti = std::tan((pi_phase + 90.0) / kDeg) / wc;
  }

  const double gain = std::abs(plant.freqresp(wc));
  const double pi_gain = std::abs(1.0 + 1.0 / std::complex<double>(0.0, wc * ti));
  const double kp = 1.0 / (gain * pi_gain);
  t.gains = {kp, kp / ti};
  t.integral_time = ti;
  t.design_crossover = wc;
  t.plant_phase_at_crossover_deg = unwrapped_phase_deg(plant, wc);
  t.sampling_phase_loss_deg = wc * spec.sample_period / 2.0 * kDeg;
  t.largest_unsaturated_step = spec.supply_voltage / kp;
  t.controller =
      lti::TransferFunction(lti::Polynomial{t.gains.kp, t.gains.ki}, lti::Polynomial{1.0, 0.0});
  t.loop = t.controller * plant;
  t.closed_loop = lti::feedback(t.loop);
  t.closed_loop_poles = t.closed_loop.poles();
  t.margins = lti::stability_margins(t.loop);
  t.step = lti::step_info(t.closed_loop, {.max_iterations = spec.max_iterations});
  if (!t.margins.ok) {
    return failure(t, TuningStatus::kNumericalFailure,
                   "the margins of the tuned loop: " + t.margins.message);
  }
  if (t.step.status == lti::StepStatus::kSolverFailure) {
    return failure(t, TuningStatus::kNumericalFailure,
                   "the step response of the tuned loop: " + t.step.message);
  }
  if (!t.margins.closed_loop_stable) {
    return failure(t, TuningStatus::kInfeasible,
                   "the tuned loop is not closed-loop stable (Kp = " + format_ten_digits(kp) +
                       ", Ti = " + format_ten_digits(ti) + " s)");
  }
  t.message = "PI by the " + std::string(to_string(spec.rule)) +
              " rule: Kp = " + format_ten_digits(kp) + ", Ki = " + format_ten_digits(t.gains.ki) +
              ", Ti = " + format_ten_digits(ti) + " s, crossover " + format_ten_digits(wc) +
              " rad/s";
  return t;
}

PiTuning tune_throttle_pi(const plant::Parameters& parameters, const PiTuningSpec& spec) {
  return tune_pi(plant::etcs_transfer_function(parameters), spec);
}

PidParameters pi_parameters(const PiTuning& tuning) {
  if (tuning.status != TuningStatus::kOk) {
    throw std::invalid_argument("pi_parameters: the tuning did not succeed: " + tuning.message);
  }
  return pi_parameters(tuning.gains, -tuning.spec.supply_voltage, tuning.spec.supply_voltage,
                       tuning.spec.sample_period);
}

}  // namespace hevctl::control
