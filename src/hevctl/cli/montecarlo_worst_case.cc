// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl montecarlo --worst-case`: the physical-box search (study/physical_box.h) beside
// Kharitonov's verdict on the coefficient box of eq (61); worst_case.csv, and the summary printed.
#include <filesystem>
#include <iostream>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/montecarlo.h"
#include "hevctl/core/format.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/montecarlo_output.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/kharitonov_cases.h"

namespace hevctl::cli {

int run_worst_case(const MonteCarloRequest& r, const study::PhysicalBoxOptions& box) {
  const lti::TransferFunction controller = study::controller_transfer_function(
      study::parse_controller_spec(r.run.controller, "--controller"), "--controller");
  if (!r.out.empty()) report::prepare_output_directory(r.out);
  const study::PhysicalBoxResult w = study::physical_box_search(controller, r.run.controller, box);
  const study::IntervalPlantVerdict kharitonov = study::verdict_on_paper_interval_plant(controller);
  if (!r.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(r.out) / "worst_case.csv", report::worst_case_csv(w));
    batch.commit();
  }
  if (r.json) {
    std::cout << report::worst_case_json(w, kharitonov, box.search.scheme).dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "worst case over the physical box (" << study::to_string(w.mode) << " J/B, "
            << w.box.dimension() << " parameters), controller " << r.run.controller << "\n"
            << "spectral abscissa " << core::format_number(w.worst_spectral_abscissa, 4)
            << " 1/s (nominal " << core::format_number(w.nominal_spectral_abscissa, 4)
            << "), found by " << to_string(w.search.stage) << "; "
            << (w.no_unstable_point_found ? "no unstable point found" : "UNSTABLE points found")
            << "\n";
  for (std::size_t i = 0; i < w.box.dimension(); ++i) {
    std::cout << "  " << w.box.names()[i] << " = " << core::format_number(w.search.worst[i], 4)
              << "\n";
  }
  std::cout << "  (J = " << core::format_number(w.worst_lumped.J, 4)
            << ", B = " << core::format_number(w.worst_lumped.B, 4) << ")\n"
            << "Kharitonov on the coefficient box (eq 61): "
            << (kharitonov.robustly_stable ? "robustly stable" : "not robustly stable")
            << (!kharitonov.robustly_stable && w.no_unstable_point_found
                    ? " -- conservative: the physical box's worst case is stable"
                    : "")
            << "\n";
  return kExitOk;
}

}  // namespace hevctl::cli
