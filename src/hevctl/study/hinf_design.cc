// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/hinf_design.h"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "hevctl/core/fields.h"
#include "hevctl/core/format.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::study {

std::string_view to_string(HinfMethod method) { return core::name_of(kHinfMethodNames, method); }

HinfMethod hinf_method_from_string(std::string_view text) {
  return core::parse_name(kHinfMethodNames, text, "synthesis method");
}

double default_hinf_tolerance(HinfMethod method) {
  return method == HinfMethod::kHinfopt ? plant::paper_value("hinf.tolerance") : 1e-3;
}

namespace {

// A number of the query: finite (std::nullopt stays the default).
std::optional<double> checked(const std::optional<double>& x, const char* key) {
  if (x && !std::isfinite(*x)) {
    throw core::OptionError(key, "'" + core::format_value(*x) + "': not a finite number");
  }
  return x;
}

std::optional<lti::TransferFunction> resolve_weight(const SystemChoice& w, const char* key) {
  if (w.given) return w.given;
  constexpr std::string_view kNoWeight = "none";  // the weight left out (augw's empty entry)
  if (w.text == kNoWeight) return std::nullopt;
  return resolve_system_option(w.text, key);
}

core::Field<HinfQuery> spec_field(std::string_view key, SystemChoice HinfQuery::*member,
                                  const std::string& values, std::string_view help) {
  return core::text_field<HinfQuery>(
      key, values, help,
      [member](HinfQuery& q, std::string_view text) {
        q.*member = SystemChoice{std::string(text), std::nullopt};
      },
      [member](const HinfQuery& q) { return (q.*member).text; });
}

// A number that may be left to the method's default (std::nullopt; "" as text, NaN as a
// number for the TOML writer, which then reads it back as not finite: leave such keys out).
core::Field<HinfQuery> optional_number_field(std::string_view key,
                                             std::optional<double> HinfQuery::*member,
                                             const std::string& values, std::string_view help) {
  core::Field<HinfQuery> f;
  f.key = key;
  f.type = core::FieldType::kNumber;
  f.values = values;
  f.help = help;
  f.assign = [member](HinfQuery& q, double x) { q.*member = x; };
  f.parse = [member, key](HinfQuery& q, std::string_view text) {
    if (text.empty()) {
      q.*member = std::nullopt;
      return;
    }
    const std::optional<double> x = core::parse_double(text);
    if (!x) {
      throw core::OptionError(std::string(key),
                              "'" + core::excerpt(text) + "': not a finite number");
    }
    q.*member = *x;
  };
  f.print = [member](const HinfQuery& q) {
    return q.*member ? core::format_value(*(q.*member)) : std::string();
  };
  f.number = [member](const HinfQuery& q) {
    return (q.*member).value_or(std::numeric_limits<double>::quiet_NaN());
  };
  return f;
}

}  // namespace

const core::FieldTable<HinfQuery>& hinf_query_fields() {
  static const core::FieldTable<HinfQuery> kTable({
      spec_field("plant", &HinfQuery::plant, "a system spec",
                 "plant: paper:G_N|G_L|G_U, gain:K, or a transfer function string"),
      spec_field("w1", &HinfQuery::w1, "a system spec or none",
                 "weight on S (tracking error); 'none' drops the channel"),
      spec_field("w2", &HinfQuery::w2, "a system spec or none",
                 "weight on K S (control effort); 'none' drops it"),
      spec_field("w3", &HinfQuery::w3, "a system spec or none",
                 "weight on T (robustness); 'none' drops it"),
      core::name_field("method", &HinfQuery::method, kHinfMethodNames,
                       "hinfopt (bisection on vartheta = 1/gamma, as the paper) | bisection (on "
                       "gamma)"),
      optional_number_field("tol", &HinfQuery::tol, "> 0",
                            "relative tolerance of the bisection (default 0.01 for hinfopt, the "
                            "paper's; 1e-3 for bisection)"),
      optional_number_field("gamma-min", &HinfQuery::gamma_min, ">= 0",
                            "lower end of the gamma range (bisection: default 0; hinfopt: "
                            "vartheta <= 1/gamma_min, default 1)"),
      optional_number_field("gamma-max", &HinfQuery::gamma_max, "> 0",
                            "upper end of the gamma range (bisection: default doubled from 1 "
                            "until feasible; hinfopt: vartheta >= 1/gamma_max, default 0)"),
  });
  return kTable;
}

HinfProblem hinf_problem(const HinfQuery& o) {
  HinfProblem p;
  p.method = o.method;
  p.plant_spec = o.plant.text;
  p.w1_spec = o.w1.text;
  p.w2_spec = o.w2.text;
  p.w3_spec = o.w3.text;
  p.g = o.plant.given ? *o.plant.given : resolve_system_option(o.plant.text, "plant");
  p.weights.w1 = resolve_weight(o.w1, "w1");
  p.weights.w2 = resolve_weight(o.w2, "w2");
  p.weights.w3 = resolve_weight(o.w3, "w3");
  const std::optional<double> tol = checked(o.tol, "tol");
  const std::optional<double> gmin = checked(o.gamma_min, "gamma-min");
  const std::optional<double> gmax = checked(o.gamma_max, "gamma-max");
  if (tol && !(*tol > 0.0)) {
    throw core::OptionError("tol", core::format_value(*tol) + ": must be > 0");
  }
  if (gmin && *gmin < 0.0) {
    throw core::OptionError("gamma-min", core::format_value(*gmin) + ": must be >= 0");
  }
  if (gmax && !(*gmax > 0.0)) {
    throw core::OptionError("gamma-max", core::format_value(*gmax) + ": must be > 0");
  }
  if (gmin && gmax && !(*gmin < *gmax)) {
    throw core::OptionError("gamma-min", core::format_value(*gmin) + " must be below {gamma-max} " +
                                             core::format_value(*gmax));
  }
  if (p.method == HinfMethod::kBisection) {
    p.tol = tol.value_or(default_hinf_tolerance(p.method));
    p.bisection.tol = p.tol;
    if (gmin) p.bisection.gamma_min = *gmin;
    if (gmax) p.bisection.gamma_max = *gmax;
  } else {
    // hinfopt bisects vartheta = 1/gamma on [1/gamma_max, 1/gamma_min], default [0, 1].
    p.tol = tol.value_or(default_hinf_tolerance(p.method));
    p.hinfopt.tol = p.tol;
    if (gmin) {
      if (*gmin == 0.0) {
        throw core::OptionError(
            "gamma-min",
            "0 with {method} hinfopt: the largest scaling vartheta = 1/gamma_min would be "
            "infinite; give gamma_min > 0 (default 1, i.e. vartheta <= 1)");
      }
      p.hinfopt.vartheta_max = 1.0 / *gmin;
    }
    if (gmax) p.hinfopt.vartheta_min = 1.0 / *gmax;
    if (!(p.hinfopt.vartheta_min < p.hinfopt.vartheta_max)) {
      throw core::OptionError("gamma-max", core::format_value(*gmax) +
                                               " must be above gamma_min = 1/vartheta_max = " +
                                               core::format_number(1.0 / p.hinfopt.vartheta_max));
    }
  }
  return p;
}

bool HinfDesign::bound_holds() const {
  return certificate.closed_loop_stable &&
         certificate.closed_loop_norm <= gamma * (1.0 + kHinfCertificateSlack);
}

HinfDesign synthesize(const HinfProblem& p) {
  HinfDesign out;
  if (p.method == HinfMethod::kHinfopt) {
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

PaperHinfCheck paper_hinf_check() {
  PaperHinfCheck c;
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

}  // namespace hevctl::study
