// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/loop_query.h"

#include <cmath>
#include <optional>
#include <string_view>

#include "hevctl/lti/state_space.h"

namespace hevctl::study {

namespace {

core::Field<LoopQuery> spec_field(std::string_view key, std::string LoopQuery::*member,
                                  const std::string& values, std::string_view help) {
  return core::text_field<LoopQuery>(
      key, values, help,
      [member](LoopQuery& q, std::string_view text) { q.*member = std::string(text); },
      [member](const LoopQuery& q) { return q.*member; });
}

std::string not_finite(std::string_view text) {
  return "'" + core::excerpt(text) + "': not a finite number";
}

core::Field<LoopQuery> skew_field() {
  core::Field<LoopQuery> f;
  f.key = "skew";
  f.type = core::FieldType::kNumber;
  f.values = "finite";
  f.help =
      "skew sigma of the disk margin (finite): 0 balanced; > 0 allows more gain increase (1: "
      "alpha = 1/||S||inf), < 0 more gain decrease (-1: alpha = 1/||T||inf)";
  f.assign = [](LoopQuery& q, double x) { q.skew = x; };
  f.parse = [](LoopQuery& q, std::string_view text) {
    const std::optional<double> x = core::parse_double(text);
    if (!x) throw core::OptionError("skew", not_finite(text));
    q.skew = *x;
  };
  f.print = [](const LoopQuery& q) { return core::format_value(q.skew); };
  f.number = [](const LoopQuery& q) { return q.skew; };
  f.check = [](const LoopQuery& q) {
    if (!std::isfinite(q.skew)) {
      throw core::OptionError("skew", not_finite(core::format_value(q.skew)));
    }
  };
  return f;
}

}  // namespace

const core::FieldTable<LoopQuery>& loop_query_fields() {
  static const core::FieldTable<LoopQuery> kTable({
      spec_field("plant", &LoopQuery::plant, "a system spec",
                 "plant: paper:G_N|G_L|G_U|G_ETCS|G_vehicle, gain:K, or a transfer function "
                 "string such as \"2/(s^2+s+0.01)\" (required)"),
      spec_field("controller", &LoopQuery::controller, "a controller spec",
                 "controller: paper:C_hinf, gain:K, or a transfer function string"),
      skew_field(),
  });
  return kTable;
}

LoopResponses loop_responses(const lti::LoopAnalysis& a) {
  LoopResponses r;
  if (a.stable) r.step = lti::step_response(lti::ss(a.closed_loop));
  r.bode = lti::bode(a.loop, lti::default_frequencies(a.loop, 1000));
  return r;
}

}  // namespace hevctl::study
