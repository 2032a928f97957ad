// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/codegen/codegen.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "hevctl/codegen/kernel.h"
#include "hevctl/control/lti_controller.h"
#include "hevctl/control/pid.h"
#include "hevctl/core/format.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/scenario.h"

namespace hevctl::codegen {
namespace {

using core::format_number;
using core::format_value;

// A law in the loop that records what it saw and gave at every sample (for the vectors).
class Recorder final : public control::Controller {
 public:
  Recorder(std::unique_ptr<control::Controller> law, std::size_t capacity) : law_(std::move(law)) {
    t.reserve(capacity);
    r.reserve(capacity);
    y.reserve(capacity);
    u.reserve(capacity);
  }
  void reset(const control::ControllerInit& init) override {
    law_->reset(init);
    init_output = init.output;
    init_error = init.reference - init.measurement;
    t.clear();
    r.clear();
    y.clear();
    u.clear();
    saturated = 0;
  }
  double update(const control::ControllerInput& in) override {
    const double out = law_->update(in);
    t.push_back(in.t);
    r.push_back(in.reference);
    y.push_back(in.measurement);
    u.push_back(out);
    if (law_->diagnostics().saturated) ++saturated;
    return out;
  }
  double sample_period() const override { return law_->sample_period(); }
  std::string name() const override { return law_->name(); }
  control::Diagnostics diagnostics() const override { return law_->diagnostics(); }
  std::unique_ptr<control::Controller> clone() const override {
    return std::make_unique<Recorder>(law_->clone(), t.capacity());
  }

  std::vector<double> t, r, y, u;
  double init_output = 0.0, init_error = 0.0;
  long saturated = 0;

 private:
  std::unique_ptr<control::Controller> law_;
};

[[noreturn]] void bad(const std::string& message) { throw std::invalid_argument(message); }

std::string limits_text(double lo, double hi) {
  return "[" + format_value(lo) + ", " + format_value(hi) + "]";
}

// γ_m = m u / (1 − m u) (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., §3.1).
double gamma_of(int m, double unit) { return m * unit / (1.0 - m * unit); }

// The first-order bound on |u_float − u| over the vectors for a state-space or modal law that
// stays unsaturated (docs/codegen.md, "Float error bound"):
//   δx_{k+1} = Â δx_k + ξ_k,  |ξ_k| ≤ |ΔA||x_k| + |ΔB||e_k| + |B̂| u |e_k| + γ_{n+1}(|Â||x_k| +
//   |B̂||e_k|) |δv_k| ≤ Σ_j |Ĉ Â^j| max ξ + |ΔC||x_k| + (|ΔD| + u|D̂|)|e_k| + u|b| + γ_{n+2}(|Ĉ||x_k|
//   + |D̂||e_k| + |b|)
// with u = 2⁻²⁴ the unit roundoff of float, hats the coefficients rounded to float, Δ = hat −
// exact, x_k the double kernel's states, and a 1 % margin for the neglected O(u²) terms.
double float_bound(const LtiModule& m, const Vectors& v) {
  const Realization& exact = m.realization;
  const Realization q = exact.rounded(Precision::kFloat);
  const int n = exact.nstates();
  const double unit = std::ldexp(1.0, -24);
  const Eigen::MatrixXd abs_a = q.a.cwiseAbs(), da = (q.a - exact.a).cwiseAbs();
  const Eigen::VectorXd abs_b = q.b.cwiseAbs(), db = (q.b - exact.b).cwiseAbs();
  const Eigen::RowVectorXd abs_c = q.c.cwiseAbs(), dc = (q.c - exact.c).cwiseAbs();
  const double abs_d = std::abs(q.d), dd = std::abs(q.d - exact.d);
  const double bias = std::abs(v.init.at(0));
  LtiKernel<double> kernel(m);
  kernel.init(v.init.at(0));
  Eigen::VectorXd xi_max = Eigen::VectorXd::Zero(n);
  double direct_max = 0.0;
  const std::vector<double>& e = v.inputs.at(0);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const Eigen::Map<const Eigen::VectorXd> x(kernel.state().data(), n);
    const Eigen::VectorXd ax = x.cwiseAbs();
    const double ae = std::abs(e[k]);
    if (n > 0) {
      const Eigen::VectorXd xi = da * ax + db * ae + abs_b * (unit * ae) +
                                 gamma_of(n + 1, unit) * (abs_a * ax + abs_b * ae);
      xi_max = xi_max.cwiseMax(xi);
    }
    const double direct =
        (n > 0 ? (dc * ax)(0) : 0.0) + (dd + unit * abs_d) * ae + unit * bias +
        gamma_of(n + 2, unit) * ((n > 0 ? (abs_c * ax)(0) : 0.0) + abs_d * ae + bias);
    direct_max = std::max(direct_max, direct);
    kernel.step(e[k]);
  }
  // L = Σ_{j < N} |Ĉ Â^j| (componentwise), the worst-case gain from state errors to the output.
  double propagated = 0.0;
  if (n > 0) {
    Eigen::RowVectorXd row = q.c;
    Eigen::RowVectorXd l = Eigen::RowVectorXd::Zero(n);
    for (std::size_t j = 0; j < e.size(); ++j) {
      l += row.cwiseAbs();
      row = row * q.a;
    }
    propagated = l.dot(xi_max);
  }
  return 1.01 * (propagated + direct_max);
}

template <typename T>
double replay_error(const Module& module, ModuleKind kind, const Vectors& v) {
  double worst = 0.0;
  const std::size_t n = v.output.size();
  if (kind == ModuleKind::kCascade) {
    CascadeKernel<T> k(std::get<CascadeModule>(module));
    k.init(static_cast<T>(v.init.at(0)), static_cast<T>(v.init.at(1)));
    for (std::size_t i = 0; i < n; ++i) {
      const T out = k.step(static_cast<T>(v.inputs[0][i]), static_cast<T>(v.inputs[1][i]),
                           static_cast<T>(v.inputs[2][i]));
      worst = std::max(worst, std::abs(static_cast<double>(out) - v.output[i]));
    }
  } else if (kind == ModuleKind::kLti) {
    LtiKernel<T> k(std::get<LtiModule>(module));
    k.init(static_cast<T>(v.init.at(0)));
    for (std::size_t i = 0; i < n; ++i) {
      const T out = k.step(static_cast<T>(v.inputs[0][i]));
      worst = std::max(worst, std::abs(static_cast<double>(out) - v.output[i]));
    }
  } else {
    PidKernel<T> k(std::get<PidModule>(module));
    k.init(static_cast<T>(v.init.at(0)));
    for (std::size_t i = 0; i < n; ++i) {
      const T out = k.step(static_cast<T>(v.inputs[0][i]));
      worst = std::max(worst, std::abs(static_cast<double>(out) - v.output[i]));
    }
  }
  return worst;
}

std::string pid_text(const control::PidController& c) {
  const control::PidParameters& p = c.parameters();
  return "Kp " + format_value(p.gains.kp) + ", Ki " + format_value(p.gains.ki) + ", Kd " +
         format_value(p.gains.kd) + ", Tf " + format_value(c.filter_time_constant()) +
         " s, output limits " + limits_text(p.u_min, p.u_max) + ", anti-windup " +
         std::string(control::to_string(p.anti_windup)) +
         (p.anti_windup == control::AntiWindup::kBackCalculation
              ? " (Tt " + format_value(c.tracking_time_constant()) + " s)"
              : std::string()) +
         ", integral " + std::string(control::to_string(p.integral_method)) + ", derivative " +
         std::string(control::to_string(p.derivative_method));
}

// What a hinf/reduce --out file records of its design, for the header comment (empty if none).
std::string file_problem(const std::string& path) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return {};
  std::string out;
  if (j.contains("problem") && j["problem"].is_object()) {  // hinf --out
    const nlohmann::json& p = j["problem"];
    for (const char* key : {"plant", "w1", "w2", "w3"}) {
      if (p.contains(key) && p[key].is_string()) {
        out += (out.empty() ? "" : ", ") + std::string(key) + " = " + p[key].get<std::string>();
      }
    }
    return out.empty() ? out : "mixed-sensitivity H-inf synthesis (hevctl hinf), " + out;
  }
  if (j.contains("order") && j.contains("method") && j.contains("plant")) {  // reduce --out
    const auto text = [](const nlohmann::json& v) {
      return v.is_string() ? v.get<std::string>() : v.dump();
    };
    out = "order reduction (hevctl reduce) by " + text(j["method"]) + " to order " +
          text(j["order"]) + ", verified with plant = " + text(j["plant"]);
    if (j.contains("controller") && j["controller"].contains("spec"))
      out += ", from " + text(j["controller"]["spec"]);
  }
  return out;
}

// The paper's synthesis problem, for paper:C_hinf and its Routh reductions.
std::string paper_hinf_problem() {
  const auto tf = [](const char* name) { return plant::paper_transfer_function(name).to_string(); };
  return "the paper's mixed-sensitivity synthesis (Section 5.1, eqs 54-56) on G_N = " + tf("G_N") +
         " with W1 = " + tf("W1") + ", W2 = " + tf("W2") + ", W3 = " + tf("W3") + " (eq 55)";
}

control::PidParameters with_overrides(control::PidParameters p, const CodegenRequest& r) {
  if (r.limits) {
    p.u_min = r.limits->first;
    p.u_max = r.limits->second;
  }
  if (r.anti_windup) p.anti_windup = control::parse_anti_windup(*r.anti_windup);
  try {
    control::validate(p);
  } catch (const std::invalid_argument& e) {
    bad(std::string("--limits/--anti-windup: ") + e.what());
  }
  return p;
}

}  // namespace

std::string_view to_string(ModuleKind kind) { return core::name_of(kModuleKindNames, kind); }

std::string vectors_csv(const Vectors& v, ModuleKind kind, const std::string& name,
                        Precision precision) {
  std::string out = "# hevctl codegen test vectors for " + name + " (" +
                    std::string(to_string(precision)) +
                    "): hevctl's own discrete controller in the paper's scenario.\n";
  if (kind == ModuleKind::kCascade) {
    out += "# Replay: " + name + "_init(&s, " + format_value(v.init.at(0)) + ", " +
           format_value(v.init.at(1)) + "); then per row e_a = " + name +
           "_step(&s, v_ref_mps, v_mps, theta_rad).\n";
    out += "k,t_s,v_ref_mps,v_mps,theta_rad,theta_ref_rad,e_a_V\n";
  } else {
    out += "# Replay: " + name + "_init(&s, " + format_value(v.init.at(0)) +
           "); then per row u = " + name + "_step(&s, e).\n";
    out += "k,t_s,e,u\n";
  }
  for (std::size_t k = 0; k < v.output.size(); ++k) {
    out += std::to_string(k) + "," + format_value(v.t[k]);
    for (const auto& column : v.inputs) out += "," + format_value(column[k]);
    if (kind == ModuleKind::kCascade) out += "," + format_value(v.theta_ref[k]);
    out += "," + format_value(v.output[k]) + "\n";
  }
  return out;
}

CodegenResult generate(const CodegenRequest& req) {
  if (!(req.sample_period > 0.0) || !(req.sample_period <= 0.1)) {
    bad("--sample-period " + format_value(req.sample_period) + ": must be in (0, 0.1] s");
  }
  // Bounded before anything runs (core/limits.h): the vectors hold one row a sample of the
  // paper scenario, and each row is recorded in memory first.
  const double vector_rows = std::floor(study::Scenario{}.t_final / req.sample_period + 0.5) + 1.0;
  if (!(req.max_vector_samples >= 1.0) || vector_rows > req.max_vector_samples) {
    bad("--sample-period " + format_value(req.sample_period) + ": " + format_value(vector_rows) +
        " test-vector samples over the paper scenario's " +
        format_value(study::Scenario{}.t_final) + " s, beyond the limit of " +
        format_value(req.max_vector_samples) +
        " (--max-samples N lifts it; core::kMaxCodegenVectorSamples, docs/cli.md)");
  }
  if (!is_valid_c_name(req.name)) {
    bad("--name '" + req.name +
        "': must be a C identifier (a letter, then letters, digits or _; at most 48 characters) "
        "and not a C keyword");
  }
  if (req.limits && !(req.limits->first < req.limits->second)) {
    bad("--limits " + format_value(req.limits->first) + "," + format_value(req.limits->second) +
        ": need LO < HI");
  }
  CodegenResult result;
  study::Scenario s;
  s.sample_period = req.sample_period;
  std::optional<study::ControllerSpec> spec;
  if (req.controller == "cascade") {
    result.kind = ModuleKind::kCascade;
  } else if (req.controller == "throttle-pi") {
    result.kind = ModuleKind::kThrottlePi;
  } else {
    spec = study::parse_controller_spec(req.controller, "--controller");
    if (spec->family == study::ControllerFamily::kPid) {
      result.kind = ModuleKind::kPid;
    } else if (spec->family != study::ControllerFamily::kLti) {
      bad("--controller " + req.controller +
          ": codegen writes LTI controllers, pid, throttle-pi and cascade; the " + req.controller +
          " law is adaptive or fuzzy and is not generated");
    }
  }
  const bool lti = result.kind == ModuleKind::kLti;
  if (!lti && (req.method || req.prewarp || req.realization)) {
    bad("--discretization/--prewarp/--realization apply to LTI controllers; " + req.controller +
        " keeps its own discretization (integral forward-euler, derivative backward-euler)");
  }
  if (result.kind == ModuleKind::kCascade && (req.limits || req.anti_windup)) {
    bad("--limits/--anti-windup: the cascade keeps each loop's own (theta_ref in [0, pi/2], e_a "
        "within the supply); generate pid or throttle-pi alone to change them");
  }
  if (lti) {
    hevctl::study::set_option(s, "controller", req.controller);
    hevctl::study::set_option(s, "discretization", req.method.value_or("tustin"));
    s.prewarp = req.prewarp.value_or(0.0);
    hevctl::study::set_option(s, "anti-windup", req.anti_windup.value_or("auto"));
  } else {
    hevctl::study::set_option(s, "controller", "pid");
  }
  const study::PreparedScenario prepared =
      spec ? study::PreparedScenario(s, *spec) : study::PreparedScenario(s);

  // The laws, as simulate designs them, with the request's overrides.
  std::unique_ptr<control::Controller> speed = prepared.speed_law()->clone();
  std::unique_ptr<control::Controller> throttle =
      prepared.throttle_law() != nullptr ? prepared.throttle_law()->clone() : nullptr;
  if (lti && req.limits) {
    control::LtiControllerParameters p =
        dynamic_cast<const control::LtiController&>(*speed).parameters();
    p.u_min = req.limits->first;
    p.u_max = req.limits->second;
    try {
      speed = std::make_unique<control::LtiController>(p);
    } catch (const std::invalid_argument& e) {
      bad(std::string("--limits: ") + e.what());
    }
  } else if (result.kind == ModuleKind::kPid) {
    speed = std::make_unique<control::PidController>(
        with_overrides(dynamic_cast<const control::PidController&>(*speed).parameters(), req));
  } else if (result.kind == ModuleKind::kThrottlePi) {
    throttle = std::make_unique<control::PidController>(
        with_overrides(dynamic_cast<const control::PidController&>(*throttle).parameters(), req));
  }

  // The paper scenario with these laws, recorded.
  const auto samples = static_cast<std::size_t>(std::lround(s.t_final / s.sample_period)) + 1;
  Recorder speed_rec(speed->clone(), samples);
  std::optional<Recorder> throttle_rec;
  if (throttle) throttle_rec.emplace(throttle->clone(), samples);
  const study::ScenarioRun run =
      prepared.run_with({&speed_rec, throttle_rec ? &*throttle_rec : nullptr});
  if (run.result.status != sim::RunStatus::kOk) {
    throw CodegenRunError("the paper scenario with " + req.controller + " did not complete (" +
                          std::string(sim::to_string(run.result.status)) +
                          "): " + run.result.message);
  }
  result.iae = run.result.integral.iae;
  result.ise = run.result.integral.ise;
  result.loop = std::string(sim::to_string(prepared.topology()));

  Vectors& v = result.vectors;
  v.t = speed_rec.t;
  auto errors = [](const Recorder& rec) {
    std::vector<double> e(rec.r.size());
    for (std::size_t k = 0; k < e.size(); ++k) e[k] = rec.r[k] - rec.y[k];
    return e;
  };
  const Recorder* zero_error_check = &speed_rec;
  switch (result.kind) {
    case ModuleKind::kLti:
    case ModuleKind::kPid:
      v.inputs = {errors(speed_rec)};
      v.output = speed_rec.u;
      v.init = {speed_rec.init_output};
      result.precision.saturated_samples = speed_rec.saturated;
      break;
    case ModuleKind::kThrottlePi:
      v.inputs = {errors(*throttle_rec)};
      v.output = throttle_rec->u;
      v.init = {throttle_rec->init_output};
      result.precision.saturated_samples = throttle_rec->saturated;
      zero_error_check = &*throttle_rec;
      break;
    case ModuleKind::kCascade:
      v.inputs = {speed_rec.r, speed_rec.y, throttle_rec->y};
      v.output = throttle_rec->u;
      v.theta_ref = speed_rec.u;
      v.init = {speed_rec.init_output, throttle_rec->init_output};
      result.precision.saturated_samples = speed_rec.saturated + throttle_rec->saturated;
      break;
  }
  if (zero_error_check->init_error != 0.0 ||
      (throttle_rec && result.kind == ModuleKind::kCascade && throttle_rec->init_error != 0.0)) {
    // The generated init assumes a start at zero error (the steady start gives exactly that).
    throw std::logic_error("codegen: the scenario starts at a non-zero error " +
                           format_value(zero_error_check->init_error));
  }

  // The module and its design record.
  const std::string version_line = "Generated by hevctl " + req.version + " (hevctl codegen).";
  std::vector<std::string>& design = result.design;
  design.push_back(
      req.name + ": " +
      std::string(result.kind == ModuleKind::kCascade
                      ? "Fig. 3's cascade: speed PID -> theta_ref -> throttle PI -> e_a"
                      : "discrete controller") +
      ", C99, " + std::string(to_string(req.precision)) + " arithmetic.");
  design.push_back("Controller: --controller " + req.controller +
                   (spec ? " (" + spec->source + ")" : std::string()) + ".");
  const std::string timing = "Sample period T = " + format_value(req.sample_period) + " s";
  if (lti) {
    const auto& law = dynamic_cast<const control::LtiController&>(*speed);
    const control::LtiControllerParameters& p = law.parameters();
    RealizationChoice choice =
        req.realization ? choose_realization(law.discrete(), req.precision, *req.realization)
                        : choose_realization(law.discrete(), req.precision);
    result.float_sensitivity = choose_realization(law.discrete(), Precision::kFloat).candidates;
    for (const Sensitivity& c : result.float_sensitivity) {
      if (!c.available) {
        result.candidate_float_error.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      const Module candidate =
          lti_module(law, choose_realization(law.discrete(), Precision::kFloat, c.kind).chosen);
      result.candidate_float_error.push_back(replay_error<float>(candidate, ModuleKind::kLti, v));
    }
    result.module = lti_module(law, choice.chosen);
    if (req.controller.ends_with(".json")) {
      const std::string problem = file_problem(req.controller);
      if (!problem.empty()) design.push_back("Designed by: " + problem + ".");
    } else if (req.controller.starts_with("paper:C_hinf")) {
      design.push_back(
          "Designed by: " + paper_hinf_problem() +
          (req.controller == "paper:C_hinf" ? std::string() : "; reduced in the paper's Appendix") +
          ".");
    }
    if (!req.controller.ends_with(".json")) {
      design.push_back(
          "Designed for: the single loop of Table 7 (speed error -> e_a) on the paper's G_N, eq "
          "(28); "
          "runs on deviations from the trim (bias = the start's e_a).");
    }
    design.push_back("Law: order " + std::to_string(p.law.nstates()) + ", continuous DC gain " +
                     format_value(p.law.dcgain()(0, 0)) + ", output limits " +
                     limits_text(p.u_min, p.u_max) + ", anti-windup " +
                     std::string(control::to_string(p.anti_windup)) + ".");
    design.push_back(
        timing + ", method " + std::string(lti::to_string(p.discretization.method)) +
        (p.discretization.prewarp_rad_s > 0.0
             ? " prewarped at " + format_value(p.discretization.prewarp_rad_s) + " rad/s"
             : std::string()) +
        " (lti::c2d in state space).");
    std::string sens;
    for (const Sensitivity& c : choice.candidates) {
      sens +=
          (sens.empty() ? "" : ", ") + std::string(to_string(c.kind)) + " " +
          (c.available ? format_number(c.relative_error, 3) : std::string(core::kUndefinedText));
    }
    design.push_back("Realization: " + std::string(to_string(choice.chosen.kind)) +
                     (req.realization ? std::string(", as requested; coefficient sensitivity at ")
                                      : std::string(", chosen by coefficient sensitivity at ")) +
                     std::string(to_string(req.precision)) +
                     " (max relative change of the frequency response: " + sens + ").");
    result.choice = std::move(choice);
  } else if (result.kind == ModuleKind::kCascade) {
    const auto& outer = dynamic_cast<const control::PidController&>(*speed);
    const auto& inner = dynamic_cast<const control::PidController&>(*throttle);
    result.module = CascadeModule{pid_module(outer), pid_module(inner)};
    design.push_back("Outer speed PID (Section 6): " + pid_text(outer) + ".");
    design.push_back("Inner throttle PI (tuned on the nominal Table 1 throttle, eq 16): " +
                     pid_text(inner) + ".");
    design.push_back(timing + ", both loops sampled together.");
  } else {
    const auto& law = dynamic_cast<const control::PidController&>(
        result.kind == ModuleKind::kPid ? *speed : *throttle);
    result.module = pid_module(law);
    design.push_back(std::string(result.kind == ModuleKind::kPid
                                     ? "Speed PID (Section 6), v_ref - v -> theta_ref: "
                                     : "Throttle PI, theta_ref - theta -> e_a (tuned on the "
                                       "nominal Table 1 throttle, eq 16): ") +
                     pid_text(law) + ".");
    design.push_back(timing + ".");
  }
  design.push_back(version_line);

  // Arithmetic over the vectors.
  PrecisionReport& pr = result.precision;
  for (const double u : v.output) pr.max_abs_output = std::max(pr.max_abs_output, std::abs(u));
  pr.double_max_abs_error = replay_error<double>(result.module, result.kind, v);
  pr.float_max_abs_error = replay_error<float>(result.module, result.kind, v);
  if (result.kind == ModuleKind::kLti) {
    const auto& m = std::get<LtiModule>(result.module);
    if (pr.saturated_samples > 0) {
      pr.float_bound = std::numeric_limits<double>::quiet_NaN();
      pr.float_bound_note = "not derived: the law saturates at " +
                            std::to_string(pr.saturated_samples) +
                            " samples (the bound is for the linear law)";
    } else if (m.realization.kind == RealizationKind::kSos) {
      pr.float_bound = std::numeric_limits<double>::quiet_NaN();
      pr.float_bound_note = "not derived for second-order sections";
    } else {
      pr.float_bound = float_bound(m, v) + pr.double_max_abs_error;
      pr.float_bound_note =
          "first-order rounding-error bound of the float state-space recursion (docs/codegen.md)";
    }
  } else {
    pr.float_bound = std::numeric_limits<double>::quiet_NaN();
    pr.float_bound_note =
        "not derived: the saturating, clamping law switches; the float code performs the float "
        "kernel's operations exactly (tested bit for bit)";
  }

  result.code = write_c(result.module, req.precision, req.name, design);
  result.vectors_csv = vectors_csv(v, result.kind, req.name, req.precision);
  return result;
}

}  // namespace hevctl::codegen
