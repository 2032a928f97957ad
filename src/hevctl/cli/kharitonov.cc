// SPDX-License-Identifier: GPL-3.0-or-later
// TEMPORARY placeholder while `hevctl kharitonov` is being written: registers the subcommand so the
// tree builds; running it is a bad-input error. Not to be committed as done.
#include <stdexcept>

#include "hevctl/cli/commands.h"

namespace hevctl::cli {

void register_kharitonov(CLI::App& app, std::function<int()>& run) {
  CLI::App* sub = app.add_subcommand("kharitonov", "(not yet implemented)");
  sub->callback([&run] { run = [] () -> int { throw std::invalid_argument("hevctl kharitonov is not implemented yet"); }; });
}

}  // namespace hevctl::cli
