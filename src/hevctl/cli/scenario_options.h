// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hevctl/study/scenario.h"

namespace hevctl::cli {

/// Registers the flags of study::Scenario on `cmd` from its field table
/// (study::scenario_fields(): the same names as the scenario's TOML keys), writing into
/// `scenario`, whose current values are the defaults shown in --help. `skip` names flags the
/// command registers itself (e.g. montecarlo's --grade).
void add_scenario_options(CLI::App& cmd, study::Scenario& scenario,
                          const std::vector<std::string>& skip = {});

}  // namespace hevctl::cli
