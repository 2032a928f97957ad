// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl hinf`: mixed-sensitivity H-infinity synthesis of Section 5.1 (eqs 52-56), either the
// emulation of the legacy MATLAB hinfopt (bisection on the scaling vartheta of eq 54, the
// paper's "iteration 7 out of 9") or a plain gamma bisection (mixsyn), with the independent
// certificate of the controller and the paper's own eq (56) controller certified in the same
// loop (docs/hinf.md).
#include "hevctl/robust/hinf.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/json_util.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

struct HinfCliOptions {
  std::string plant = "paper:G_N";
  std::string w1 = "paper:W1";
  std::string w2 = "paper:W2";
  std::string w3 = "paper:W3";
  std::string method = "hinfopt";
  std::string tol;  // empty: the method's default
  std::string gamma_min;
  std::string gamma_max;
  bool json = false;
  std::string out;
};

enum class Method { kHinfopt, kBisection };

// The defaults of --tol: hinfopt's 0.01 is the paper's printed tolerance ("under the tolerance
// of 0.0100"); bisection's 1e-3 is a relative gap of 0.1 % on gamma.
constexpr double kHinfoptDefaultTol = 0.01;
constexpr double kBisectionDefaultTol = 1e-3;
// Relative slack of the printed certificate ||M||inf <= gamma: the feasibility test accepts
// gamma (1 + 1e-6) by the bounded-real test, and AB13DD's norm of the same loop can sit ~1e-6
// above that near gamma_opt (docs/hinf.md, "The certificate").
constexpr double kCertificateSlack = 1e-5;

Method parse_method(const std::string& text) {
  if (text == "hinfopt") return Method::kHinfopt;
  if (text == "bisection") return Method::kBisection;
  throw std::invalid_argument("--method '" + text +
                              "': unknown synthesis method; expected hinfopt or bisection");
}

std::optional<double> parse_number(const std::string& text, const char* flag) {
  if (text.empty()) return std::nullopt;
  const std::optional<double> x = study::finite_number(text);
  if (!x) throw std::invalid_argument(std::string(flag) + " '" + text + "': not a finite number");
  return x;
}

std::string fmt(double x, const char* format = "%.6g") {
  if (std::isnan(x)) return "undefined";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

std::optional<lti::TransferFunction> resolve_weight(const std::string& spec, const char* flag) {
  if (spec == "none") return std::nullopt;
  return study::resolve_system(spec, flag);
}

// The problem after parsing: plant, weights, method and its options.
struct Problem {
  lti::TransferFunction g;
  robust::MixsynWeights weights;
  Method method = Method::kHinfopt;
  double tol = kHinfoptDefaultTol;
  robust::HinfOptions bisection;
  robust::HinfoptOptions hinfopt;
};

Problem parse_problem(const HinfCliOptions& o) {
  Problem p;
  p.method = parse_method(o.method);
  p.g = study::resolve_system(o.plant, "--plant");
  p.weights.w1 = resolve_weight(o.w1, "--w1");
  p.weights.w2 = resolve_weight(o.w2, "--w2");
  p.weights.w3 = resolve_weight(o.w3, "--w3");
  const std::optional<double> tol = parse_number(o.tol, "--tol");
  const std::optional<double> gmin = parse_number(o.gamma_min, "--gamma-min");
  const std::optional<double> gmax = parse_number(o.gamma_max, "--gamma-max");
  if (tol && !(*tol > 0.0)) throw std::invalid_argument("--tol " + o.tol + ": must be > 0");
  if (gmin && *gmin < 0.0) {
    throw std::invalid_argument("--gamma-min " + o.gamma_min + ": must be >= 0");
  }
  if (gmax && !(*gmax > 0.0)) {
    throw std::invalid_argument("--gamma-max " + o.gamma_max + ": must be > 0");
  }
  if (gmin && gmax && !(*gmin < *gmax)) {
    throw std::invalid_argument("--gamma-min " + o.gamma_min + " must be below --gamma-max " +
                                o.gamma_max);
  }
  if (p.method == Method::kBisection) {
    p.tol = tol.value_or(kBisectionDefaultTol);
    p.bisection.tol = p.tol;
    if (gmin) p.bisection.gamma_min = *gmin;
    if (gmax) p.bisection.gamma_max = *gmax;
  } else {
    // hinfopt bisects vartheta = 1/gamma on [1/gamma_max, 1/gamma_min], default [0, 1].
    p.tol = tol.value_or(kHinfoptDefaultTol);
    p.hinfopt.tol = p.tol;
    if (gmin) {
      if (*gmin == 0.0) {
        throw std::invalid_argument(
            "--gamma-min 0 with --method hinfopt: the largest scaling vartheta = 1/gamma_min "
            "would be infinite; give gamma_min > 0 (default 1, i.e. vartheta <= 1)");
      }
      p.hinfopt.vartheta_max = 1.0 / *gmin;
    }
    if (gmax) p.hinfopt.vartheta_min = 1.0 / *gmax;
    if (!(p.hinfopt.vartheta_min < p.hinfopt.vartheta_max)) {
      throw std::invalid_argument(
          "--gamma-max " + o.gamma_max +
          " must be above gamma_min = 1/vartheta_max = " + fmt(1.0 / p.hinfopt.vartheta_max));
    }
  }
  return p;
}

// One row of the iteration trace, whichever the method.
struct TraceRow {
  int iteration = 0;
  double value = 0.0;  // vartheta (hinfopt) or gamma (bisection)
  bool feasible = false;
  robust::HinfInfo info = robust::HinfInfo::kOk;
};

// The outcome of either method in one shape.
struct Outcome {
  robust::HinfStatus status = robust::HinfStatus::kOk;
  std::string message;
  std::vector<TraceRow> trace;
  int best_iteration = 0;
  double gamma = std::numeric_limits<double>::infinity();
  double scaling = 0.0;
  lti::StateSpace controller;
  robust::HinfCertificate certificate;
  double elapsed_s = 0.0;
  double certify_elapsed_s = 0.0;
};

Outcome synthesize(const Problem& p) {
  Outcome out;
  if (p.method == Method::kHinfopt) {
    const robust::HinfoptResult r = robust::hinfopt(p.g, p.weights, p.hinfopt);
    out.status = r.status;
    out.message = r.message;
    for (const robust::HinfoptIterate& it : r.iterations)
      out.trace.push_back({it.iteration, it.vartheta, it.feasible, it.info});
    out.best_iteration = r.best_iteration;
    out.scaling = r.vartheta;
    out.gamma = r.vartheta > 0.0 ? 1.0 / r.vartheta : std::numeric_limits<double>::infinity();
    out.controller = r.controller;
    out.certificate = r.certificate;
    out.elapsed_s = r.elapsed_s;
    out.certify_elapsed_s = r.certify_elapsed_s;
    return out;
  }
  const robust::HinfResult r = robust::mixsyn(p.g, p.weights, p.bisection);
  out.status = r.status;
  out.message = r.message;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.iterations.size(); ++i) {
    const robust::GammaTrial& t = r.iterations[i];
    out.trace.push_back({static_cast<int>(i) + 1, t.gamma, t.feasible, t.info});
    if (t.feasible && t.gamma < best) {
      best = t.gamma;
      out.best_iteration = static_cast<int>(i) + 1;
    }
  }
  out.gamma = r.gamma;
  out.scaling = std::isfinite(r.gamma) ? 1.0 / r.gamma : 0.0;
  out.controller = r.controller;
  out.certificate = r.certificate;
  out.elapsed_s = r.elapsed_s;
  out.certify_elapsed_s = r.certify_elapsed_s;
  return out;
}

// The paper's numbers (data/paper.toml [hinf]) and eq (56) certified in the paper's own loop
// (G_N of eq 28 and the weights of eq 55, whatever --plant and --w* say).
struct PaperCheck {
  double vartheta = 0.0;
  int iteration = 0;
  int iterations = 0;
  double tolerance = 0.0;
  int controller_order = 0;
  robust::HinfCertificate eq56;
  std::vector<std::string> z_names;
};

PaperCheck paper_check() {
  PaperCheck c;
  c.vartheta = plant::paper_value("hinf.vartheta");
  c.iteration = static_cast<int>(plant::paper_value("hinf.iteration"));
  c.iterations = static_cast<int>(plant::paper_value("hinf.iterations"));
  c.tolerance = plant::paper_value("hinf.tolerance");
  c.controller_order = static_cast<int>(plant::paper_value("hinf.controller_order"));
  const robust::MixsynWeights w{plant::paper_transfer_function("W1"),
                                plant::paper_transfer_function("W2"),
                                plant::paper_transfer_function("W3")};
  const robust::AugmentedPlant aug = robust::augw(plant::paper_transfer_function("G_N"), w);
  c.eq56 = robust::certify(aug.p, lti::ss(plant::paper_transfer_function("C_hinf")), 1, 1, aug.nz);
  c.z_names = aug.z_names;
  return c;
}

nlohmann::json channels_json(const std::vector<std::string>& names,
                             const std::vector<double>& norms) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < names.size() && i < norms.size(); ++i) j[names[i]] = number(norms[i]);
  return j;
}

const char* value_name(Method m) { return m == Method::kHinfopt ? "vartheta" : "gamma"; }

nlohmann::json to_json(const HinfCliOptions& o, const Problem& p, const Outcome& r,
                       const std::vector<std::string>& z_names, const PaperCheck& paper) {
  nlohmann::json j;
  j["method"] = o.method;
  j["status"] = std::string(robust::to_string(r.status));
  if (!r.message.empty()) j["message"] = r.message;
  j["problem"] = {{"plant", o.plant}, {"w1", o.w1}, {"w2", o.w2}, {"w3", o.w3}, {"tol", p.tol}};
  j["gamma"] = number(r.gamma);
  j["scaling"] = number(r.scaling);
  nlohmann::json its = nlohmann::json::array();
  for (const TraceRow& t : r.trace) {
    its.push_back({{"iteration", t.iteration},
                   {value_name(p.method), number(t.value)},
                   {"feasible", t.feasible},
                   {"verdict", std::string(robust::to_string(t.info))}});
  }
  j["iterations"] = its;
  j["best_iteration"] = r.best_iteration;
  if (r.status == robust::HinfStatus::kOk) {
    const lti::TransferFunction k = lti::tf(r.controller);
    j["controller"] = {{"order", r.controller.nstates()},
                       {"num", number_list(k.num().coefficients())},
                       {"den", number_list(k.den().coefficients())},
                       {"dcgain", number(k.dcgain())}};
    const robust::HinfCertificate& c = r.certificate;
    j["closed_loop_norm"] = number(c.closed_loop_norm);
    j["channel_norms"] = channels_json(z_names, c.channel_norms);
    j["stable"] = c.closed_loop_stable;
    j["spectral_abscissa"] = number(c.spectral_abscissa);
    j["bound_holds"] =
        c.closed_loop_stable && c.closed_loop_norm <= r.gamma * (1.0 + kCertificateSlack);
  }
  if (r.status == robust::HinfStatus::kOk) {
    j["realization"] = realization_json(r.controller, "as-synthesized");
  }
  j["elapsed_s"] = r.elapsed_s;
  j["certify_elapsed_s"] = r.certify_elapsed_s;
  j["paper"] = {{"source", "Section 5.1 and eq (56) (data/paper.toml [hinf], tf.C_hinf)"},
                {"vartheta", paper.vartheta},
                {"iteration", paper.iteration},
                {"iterations", paper.iterations},
                {"tolerance", paper.tolerance},
                {"controller_order", paper.controller_order},
                {"claimed_bound", 1.0 / paper.vartheta},
                {"eq56_closed_loop_norm", number(paper.eq56.closed_loop_norm)},
                {"eq56_channel_norms", channels_json(paper.z_names, paper.eq56.channel_norms)},
                {"eq56_stable", paper.eq56.closed_loop_stable}};
  j["conventions"] =
      "augw convention: z = [W1 e; W2 u; W3 G u], y = e = r - G u, u = K y; gamma = 1/vartheta "
      "for hinfopt; null = infinite or undefined; num/den highest power first; realization = the "
      "synthesized controller's state space (a, b, c, d as arrays of rows); elapsed_s = the "
      "synthesis alone (every SB10FD trial), certify_elapsed_s = the certificate (AB13DD norms "
      "and closed-loop poles), both on stdout only, never in controller.json (wall times would "
      "make the file differ between identical runs)";
  return j;
}

std::string iterations_csv(const Problem& p, const Outcome& r) {
  std::ostringstream os;
  os.precision(17);
  os << (p.method == Method::kHinfopt ? "iteration,vartheta,gamma,feasible,verdict\n"
                                      : "iteration,gamma,feasible,verdict\n");
  for (const TraceRow& t : r.trace) {
    os << t.iteration << "," << t.value << ",";
    if (p.method == Method::kHinfopt) os << 1.0 / t.value << ",";
    os << (t.feasible ? "true" : "false") << ",\"" << robust::to_string(t.info) << "\"\n";
  }
  return os.str();
}

void print_summary(std::ostream& os, const HinfCliOptions& o, const Problem& p, const Outcome& r,
                   const std::vector<std::string>& z_names, const PaperCheck& paper) {
  auto weight_text = [](const std::optional<lti::TransferFunction>& w) {
    return w ? w->to_string() : std::string("none");
  };
  os << "plant       G(s) = " << p.g.to_string() << " (" << o.plant << ")\n"
     << "weights     W1 = " << weight_text(p.weights.w1) << ", W2 = " << weight_text(p.weights.w2)
     << ", W3 = " << weight_text(p.weights.w3) << "\n";
  if (p.method == Method::kHinfopt) {
    os << "method      hinfopt (legacy MATLAB): bisection on vartheta in ["
       << fmt(p.hinfopt.vartheta_min) << ", " << fmt(p.hinfopt.vartheta_max)
       << "] from the top, ||vartheta M||inf <= 1 at gamma = 1, tol " << fmt(p.tol) << "\n";
    if (!r.trace.empty()) os << "  iter  vartheta      1/vartheta    feasible  verdict\n";
  } else {
    os << "method      bisection on gamma (mixsyn), stop when (hi - lo) <= " << fmt(p.tol)
       << " hi\n";
    if (!r.trace.empty()) os << "  iter  gamma         feasible  verdict\n";
  }
  for (const TraceRow& t : r.trace) {
    char buf[160];
    if (p.method == Method::kHinfopt) {
      std::snprintf(buf, sizeof buf, "  %4d  %-12.8g  %-12.8g  %-8s  ", t.iteration, t.value,
                    1.0 / t.value, t.feasible ? "yes" : "no");
    } else {
      std::snprintf(buf, sizeof buf, "  %4d  %-12.8g  %-8s  ", t.iteration, t.value,
                    t.feasible ? "yes" : "no");
    }
    os << buf << robust::to_string(t.info) << (t.iteration == r.best_iteration ? "  <- best" : "")
       << "\n";
  }
  if (r.status != robust::HinfStatus::kOk) {
    os << "result      " << robust::to_string(r.status) << ": " << r.message << "\n";
    return;
  }
  if (p.method == Method::kHinfopt) {
    os << "best        iteration " << r.best_iteration << " of " << r.trace.size()
       << ": vartheta = " << fmt(r.scaling, "%.8g") << ", gamma = 1/vartheta = " << fmt(r.gamma)
       << "\n";
  } else {
    os << "best        gamma = " << fmt(r.gamma, "%.8g") << " (iteration " << r.best_iteration
       << " of " << r.trace.size() << ")\n";
  }
  const robust::HinfCertificate& c = r.certificate;
  os << "certificate closed loop " << (c.closed_loop_stable ? "stable" : "UNSTABLE")
     << " (spectral abscissa " << fmt(c.spectral_abscissa)
     << "); ||M||inf = " << fmt(c.closed_loop_norm, "%.8g")
     << (c.closed_loop_norm <= r.gamma * (1.0 + kCertificateSlack) ? " <= " : " > ")
     << "gamma = " << fmt(r.gamma, "%.8g") << "\n           ";
  for (std::size_t i = 0; i < z_names.size() && i < c.channel_norms.size(); ++i)
    os << " ||" << z_names[i] << "|| = " << fmt(c.channel_norms[i]);
  os << "\n";
  os << "controller  K(s) = " << lti::tf(r.controller).to_string() << " (order "
     << r.controller.nstates() << ")\n";
  os << "paper       vartheta " << fmt(paper.vartheta) << ", iteration " << paper.iteration
     << " of " << paper.iterations << ", controller order " << paper.controller_order
     << "; eq (56) in the loop of eqs (28), (55): "
     << (paper.eq56.closed_loop_stable ? "" : "UNSTABLE, ")
     << "||M||inf = " << fmt(paper.eq56.closed_loop_norm)
     << " (claimed 1/vartheta = " << fmt(1.0 / paper.vartheta) << ")\n";
  os << "timing      synthesis " << fmt(1e3 * r.elapsed_s, "%.3g") << " ms, certificate "
     << fmt(1e3 * r.certify_elapsed_s, "%.3g") << " ms\n";
}

int run_hinf(const HinfCliOptions& o) {
  const Problem p = parse_problem(o);
  // augw validates the weights (all none, improper W3 G) before any output is prepared.
  const std::vector<std::string> z_names = robust::augw(p.g, p.weights).z_names;
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  const Outcome r = synthesize(p);
  const PaperCheck paper = paper_check();
  const nlohmann::json j = to_json(o, p, r, z_names, paper);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_summary(std::cout, o, p, r, z_names, paper);
  }
  if (r.status != robust::HinfStatus::kOk) throw NumericalFailure(r.message);
  if (!o.out.empty()) {
    report::FileBatch batch;
    const std::filesystem::path dir(o.out);
    nlohmann::json file = j;
    file.erase("elapsed_s");
    file.erase("certify_elapsed_s");
    batch.add(dir / "controller.json", file.dump(2) + "\n");
    batch.add(dir / "iterations.csv", iterations_csv(p, r));
    batch.commit();
  }
  return kExitOk;
}

}  // namespace

void register_hinf(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<HinfCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "hinf",
      "Mixed-sensitivity H-inf synthesis min ||[W1 S; W2 K S; W3 T]||inf (Section 5.1): legacy "
      "hinfopt emulation or gamma bisection, with an independent certificate; exit 1 when an "
      "assumption fails or no controller is found");
  cmd->add_option("--plant", options->plant,
                  "plant: paper:G_N|G_L|G_U, gain:K, or a transfer function string")
      ->capture_default_str();
  cmd->add_option("--w1", options->w1, "weight on S (tracking error); 'none' drops the channel")
      ->capture_default_str();
  cmd->add_option("--w2", options->w2, "weight on K S (control effort); 'none' drops it")
      ->capture_default_str();
  cmd->add_option("--w3", options->w3, "weight on T (robustness); 'none' drops it")
      ->capture_default_str();
  cmd->add_option("--method", options->method,
                  "hinfopt (bisection on vartheta = 1/gamma, as the paper) | bisection (on gamma)")
      ->capture_default_str();
  cmd->add_option("--tol", options->tol,
                  "relative tolerance of the bisection (default 0.01 for hinfopt, the paper's; "
                  "1e-3 for bisection)");
  cmd->add_option("--gamma-min", options->gamma_min,
                  "lower end of the gamma range (bisection: default 0; hinfopt: vartheta <= "
                  "1/gamma_min, default 1)");
  cmd->add_option("--gamma-max", options->gamma_max,
                  "upper end of the gamma range (bisection: default doubled from 1 until "
                  "feasible; hinfopt: vartheta >= 1/gamma_max, default 0)");
  cmd->add_flag("--json", options->json, "machine-readable JSON on stdout");
  cmd->add_option("--out", options->out, "write controller.json and iterations.csv here");
  cmd->callback([options, &run] { run = [options] { return run_hinf(*options); }; });
}

}  // namespace hevctl::cli
