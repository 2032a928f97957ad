// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/cli/scenario_options.h"

#include <algorithm>

namespace hevctl::cli {

void add_scenario_options(CLI::App& cmd, study::Scenario& s, const std::vector<std::string>& skip) {
  auto wanted = [&](const char* flag) {
    return std::find(skip.begin(), skip.end(), flag) == skip.end();
  };
  auto text = [&](const char* flag, std::string& value, const char* help) {
    if (wanted(flag)) cmd.add_option(flag, value, help)->capture_default_str();
  };
  auto number = [&](const char* flag, double& value, const char* help) {
    if (wanted(flag)) cmd.add_option(flag, value, help)->capture_default_str();
  };
  text("--controller", s.controller,
       "pid | stf-pid | sm-mras | gain:K | paper:NAME (e.g. paper:C_hinf, paper:C_hinf_r2) | a "
       "transfer function | FILE.json from hinf/reduce --out");
  text("--loop", s.loop,
       "auto | cascade (controller -> theta_ref -> inner PI -> e_a) | single (controller -> e_a, "
       "Table 7's loop); auto: cascade for pid/stf-pid/sm-mras, single for LTI controllers");
  text("--reference-model", s.reference_model, "sm-mras: rm1|rm2 (Table 3)");
  text("--switching", s.switching, "sm-mras: sign (paper) | sat (boundary layer)");
  number("--boundary-layer", s.boundary_layer, "sm-mras with sat: layer width phi");
  text("--fuzzy-rules", s.fuzzy_rules,
       "stf-pid: FLL or FIS rule base (default data/fuzzy/stf_pid.fll)");
  text("--discretization", s.discretization,
       "LTI controllers, sampled: zoh | foh | tustin | matched | backward-euler");
  number("--prewarp", s.prewarp, "LTI controllers, tustin: prewarp frequency, rad/s (0: none)");
  text("--anti-windup", s.anti_windup,
       "LTI controllers: auto | none | hanus | clamping (auto: hanus if D != 0 and minimum "
       "phase, else clamping)");
  text("--params", s.params, "nominal|lower|upper|sample:SEED|FILE.toml");
  text("--grade", s.grade, "none|const:DEG|random:SEED|FILE.csv");
  text("--profile", s.profile,
       "paper | throttle-sine | cycle:NAME (a drive cycle: nedc, ftp75, udds, hwfet, us06, "
       "wltc3b; `hevctl cycles` lists them) | FILE.csv (t,v_ref)");
  text("--start", s.start,
       "auto | steady (in trim at r(0)) | standing (at rest); auto: standing for a drive cycle, "
       "steady otherwise");
  text("--engine-map", s.engine_map, "as-written|idle-as-braking|regenerative");
  text("--brake", s.brake,
       "auto | none | friction (a friction brake commanded by theta_ref below 0, and a "
       "standstill hold; sampled only); auto: friction for a drive cycle, none otherwise");
  number("--brake-decel", s.brake_decel, "the friction brake's full deceleration, m/s^2");
  text("--solver", s.solver,
       "auto (exponential for a drive cycle where it applies, else bs32 sampled; dopri5 "
       "continuous) | exponential (the plant's exponential Adams step a sample, sampled, a speed "
       "loop on a constant grade; bs32 for the samples it declines) | dopri5 (Dormand-Prince "
       "5(4)) | bs32 (Bogacki-Shampine 3(2)) | cvode (BDF, for stiff cases) | rk4 (fixed step)");
  text("--realization", s.realization,
       "sampled (controllers at the sample period, ZOH) | continuous (PID/LTI laws as ODE "
       "states)");
  number("--rtol", s.rtol,
         "relative tolerance of dopri5, bs32 and cvode, >= 1e-13 (default: 1e-3 for bs32 sampled, "
         "1e-7 "
         "for dopri5 continuous, 1e-6 for any other solver and realization)");
  number("--sample-period", s.sample_period, "controller period, s");
  number("--t-final", s.t_final,
         "run length, s; with --profile cycle:NAME the default means the cycle's duration");
  if (wanted("--rk4-step")) {
    cmd.add_option("--rk4-step", s.rk4_step,
                   "RK4 step, s (default: a quarter of the sample period)");
  }
  number("--max-steps", s.max_steps,
         "the most samples (t-final / sample-period) and RK4 steps a run may take; a longer run "
         "is refused before it starts (docs/cli.md, Limits)");
}

}  // namespace hevctl::cli
