// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/cli/scenario_options.h"

#include "hevctl/cli/field_options.h"

namespace hevctl::cli {

void add_scenario_options(CLI::App& cmd, study::Scenario& s, const std::vector<std::string>& skip) {
  add_field_options(cmd, study::scenario_fields(), s, skip);
}

}  // namespace hevctl::cli
