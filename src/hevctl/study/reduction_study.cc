// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/reduction_study.h"

#include <stdexcept>

#include "hevctl/lti/discretize.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"

namespace hevctl::study {

std::string_view to_string(ReductionMethod method) {
  return core::name_of(kReductionMethodNames, method);
}

ReductionMethod reduction_method_from_string(std::string_view text) {
  return core::parse_name(kReductionMethodNames, text, "reduction method");
}

std::string_view reduction_method_title(ReductionMethod method) {
  switch (method) {
    case ReductionMethod::kRouth:
      return "Routh table (Krishnamurthy & Seshadri 1978, the paper's Appendix)";
    case ReductionMethod::kHuttonFriedland:
      return "Routh approximation (Hutton & Friedland 1975, alpha-beta expansion)";
    case ReductionMethod::kBalanced:
      return "balanced truncation (SLICOT AB09AD, stable part; unstable part kept)";
  }
  return core::kInvalidName;
}

namespace {

PaperAppendix paper_appendix(int order) {
  PaperAppendix p;
  p.numerator_rows = plant::paper_rows("routh_tables.numerator");
  p.denominator_rows = plant::paper_rows("routh_tables.denominator");
  if (order <= 2) p.reduced = plant::paper_transfer_function("C_hinf_r" + std::to_string(order));
  p.reduced_gain = plant::paper_value("routh_tables.reduced_gain");
  return p;
}

}  // namespace

ReductionStudy reduction_study(const ReductionQuery& q) {
  ReductionStudy r;
  r.query = q;
  r.controller_order = q.controller.den().degree();
  if (q.order < 0 || q.order >= r.controller_order) {
    throw std::invalid_argument("reduction order " + std::to_string(q.order) + ": must be in [0, " +
                                std::to_string(r.controller_order) +
                                "), below the controller's order");
  }
  switch (q.method) {
    case ReductionMethod::kRouth:
      r.routh = lti::routh_table_reduction(q.controller, q.order);
      r.reduced = r.routh->reduced;
      break;
    case ReductionMethod::kHuttonFriedland:
      r.hutton_friedland = lti::hutton_friedland_reduction(q.controller, q.order);
      r.reduced = r.hutton_friedland->reduced.normalized();
      break;
    case ReductionMethod::kBalanced:
      r.balanced = lti::balanced_truncation(q.controller, q.order);
      r.reduced = r.balanced->reduced_tf.normalized();
      r.realization = r.balanced->reduced;
      r.form = "as-synthesized";
      break;
  }
  if (q.method != ReductionMethod::kBalanced) r.realization = lti::balanced_realization(r.reduced);
  r.full_loop = lti::analyze_loop(q.plant, q.controller);
  r.loop = lti::analyze_loop(q.plant, r.reduced);
  r.kharitonov = verdict_on_paper_interval_plant(r.reduced);
  if (q.paper_controller && q.method == ReductionMethod::kRouth) r.paper = paper_appendix(q.order);
  return r;
}

}  // namespace hevctl::study
