// SPDX-License-Identifier: GPL-3.0-or-later
// hevctl: one binary, subcommands (../shared/DESIGN.md, "Command-line contract").
// Exit codes: 0 success, 1 numerical (or I/O) failure, 2 bad input, 3 internal error (a bug in
// hevctl: std::logic_error other than bad input, std::out_of_range, std::bad_alloc, anything not a
// std::exception), 130/143 interrupted by SIGINT/SIGTERM (incomplete outputs removed). A
// command that ends with an error other than a numerical outcome after whole outputs leaves them
// as an interrupted one does: a --out it created is gone, one that existed has what it had
// (report::discard_incomplete_outputs).
#include <exception>
#include <functional>
#include <iostream>

#include <CLI/CLI.hpp>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/exit_codes.h"
#include "hevctl/report/atomic_file.h"

static int run_main(int argc, char** argv) {
  using namespace hevctl::cli;
  CLI::App app{"hevctl: robust and adaptive speed control of a hybrid electric vehicle"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("hevctl ") + HEVCTL_VERSION);
  std::function<int()> run;
  register_analyze(app, run);
  register_simulate(app, run);
  register_linearize(app, run);
  register_kharitonov(app, run);
  register_montecarlo(app, run);
  register_merge(app, run);
  register_campaign(app, run);
  register_reduce(app, run);
  register_hinf(app, run);
  register_discretize(app, run);
  register_codegen(app, run);
  register_cycles(app, run);
  register_reproduce(app, run);
  register_drive_quality(app, run);
  std::string names;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::cerr << "hevctl: unknown subcommand '" << argv[1] << "'; expected one of: " << names
              << "\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "hevctl: " << first_line(e.what()) << "\n";
    return kExitBadInput;
  }
  try {
    const int code = run ? run() : kExitBadInput;
    hevctl::report::outputs_complete();
    return code;
  } catch (...) {
    // Outputs written whole, then a numerical outcome (an unstable loop's analysis, a run that
    // stopped early): kept, with exit 1. After bad input, a bug or a failed write: discarded.
    const std::exception_ptr error = std::current_exception();
    if (is_numerical_outcome(error) && hevctl::report::outputs_intact()) {
      hevctl::report::outputs_complete();
    } else {
      hevctl::report::discard_incomplete_outputs();
    }
    return exit_code_for(error, std::cerr);
  }
}

int main(int argc, char** argv) {
  // First, before hevctl starts a thread: SIGINT/SIGTERM then leave no half-written --out,
  // whichever thread takes them (report/atomic_file.h).
  hevctl::report::install_interrupt_cleanup();
  try {
    return run_main(argc, argv);
  } catch (...) {
    hevctl::report::discard_incomplete_outputs();
    return hevctl::cli::exit_code_for(std::current_exception(), std::cerr);
  }
}
