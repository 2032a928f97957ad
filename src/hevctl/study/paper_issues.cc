// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/paper_issues.h"

namespace hevctl::study {

const std::vector<PaperIssue>& paper_known_issues() {
  static const std::vector<PaperIssue> kIssues = {
      {"eq17", "Eq (17) is rounded unevenly",
       "Eq (16)'s formulas at the printed Table 1 values give s^2 689.619 (printed 689.7) and "
       "s^1 1.8133e4 (printed 1.82e4, 0.37 % above)."},
      {"eq27", "Eq (27) is linmod at the origin",
       "It is not a linearization at a cruise point: Simulink's linmod at V = 0, theta = 0 with "
       "its default one-sided perturbation delta = 1e-5, where d(gamma sqrt(theta))/dtheta is "
       "infinite; gamma/sqrt(delta)/(m tau_e) = 7906. hevctl reproduces it (--method linmod) "
       "and also linearizes at a trim point."},
      {"eq28", "Eq (28) is not the product of the printed (17) and (27)",
       "The printed factors give s^3 19579 and s^2 61801 where eq (28) prints 1.95e4 and "
       "6.17e4; eq (29) needs Table 1's printed lower J = 0.009, B = 0.082, which are not the "
       "interval arithmetic of eq (6)."},
      {"table3", "Table 3 mixes exact and textbook step figures",
       "RM-1's ST 2.86 s and RT 0.7 s are the estimates 4/(zeta w_n) and 1/(zeta w_n), not the "
       "stepinfo values 2.99 s and 1.06 s; the text says OS 4.8 % where the table says 4.6 %."},
      {"table4", "The nonlinear scenario is under-specified",
       "The Simulink diagrams (Figs 2-5), the inner PI gains, the manifold pressure P_m(theta) "
       "of eq (9), the start condition and the random grade's spectrum are not given, and with "
       "F_i = 6400 N the printed engine map cannot hold the drive profile (the closed-throttle "
       "force exceeds the road load unless the grade is steeper than 38 deg). hevctl uses the "
       "named interpretation idle-as-braking; Tables 4-6 are not expected to reproduce."},
      {"table5", "The STF-PID is under-specified",
       "The fuzzy membership breakpoints and the input scaling gains are not given (Table 2 "
       "gives only the rule table); hevctl's choices are in docs/fuzzy_pid.md."},
      {"table6", "The SM-MRAS implementation of f1, f2 is not given",
       "With f2 by its numerical value and k = 2e10, M = 0.01 the outer law is a relay "
       "(k/f2 = 400 rad per m/s) and the loop limit-cycles by about 2 m/s around y_m "
       "(docs/sm_mras.md)."},
      {"table7", "How the 20 uncertain samples were drawn is not said",
       "The P-loop extremes (OS 34.7 %, PM 26.1 deg) are not reached from Table 1's box even "
       "with 10,000 samples, and the nominal P loop has five real closed-loop poles and no zeros, "
       "so its OS is 0, not 2.37 %. Eq (56) is printed to 1-4 digits, which moves the H-infinity "
       "loop's figures by about 1 %."},
      {"nonlinear", "Table 7's controllers were designed on the origin linearization",
       "The P and H-infinity controllers were designed on G_N = eq (28), the linmod "
       "linearization at V = 0, theta = 0, whose vehicle gain 7906 comes from linmod's "
       "one-sided step across the infinite slope of gamma sqrt(theta) at theta = 0. At a real "
       "operating point (20 m/s, 10 deg) the plant's gain near the loop's crossover is hundreds "
       "of times smaller, so on the nonlinear plant these controllers hardly move the throttle "
       "and the speed is not tracked. Their robustness figures describe G_N, not the vehicle; "
       "the fair comparison is a design on the trim linearization (nonlinear.hinf_trim)."},
      {"kharitonov", "The printed lambda_r3,4 formula divides by 2 alpha_4",
       "Its discriminant uses beta_0 beta_4, so the theory has 2 beta_4; the paper's numbers "
       "follow the printed formula (hevctl gives both). The paper's margins subtract its own "
       "rounded lambdas. Eq (63) omits the open-loop constant term that eqs (65) and (67) "
       "include."},
      {"hinf", "Eq (56) misses its own bound",
       "In the loop with eq (28) and the weights of eq (55) the printed controller reaches "
       "||M||inf = 1.49, 14 % above 1/vartheta = 1.306; our hinfopt controller meets it."},
      {"routh", "The Appendix rounds each Routh row before the next",
       "Replaying its rounded rows gives its numbers (1968250 for the s^3 entry); exact "
       "arithmetic gives 1.96542e6."},
      {"rootlocus", "'Nearly 0.002 for marginal stability'",
       "The nominal loop's exact limit on eq (28) is 0.00312, consistent with the paper's own "
       "gain margin 29.9 dB at C = 1e-4."},
      {"fig07-throttle-tracking", "Fig. 7's sinusoid and PI gains are not given",
       "hevctl tracks 0.75 + 0.7 sin(pi t - pi/2) rad with the PI tuned for a 70 deg phase "
       "margin on eq (16)."},
      {"fig12-adaptation-error", "The random grade's spectrum is not given",
       "The paper says only 'variance pi/10 rad'; hevctl's band-limited (Gauss-Markov, "
       "correlation time 2 s), clipped random grade is documented in sim/profiles.h and used by "
       "Fig. 12 (b) and `hevctl simulate --grade random:SEED`; Tables 4-6 use the constant "
       "10 deg of Fig. 2."},
  };
  return kIssues;
}

std::vector<PaperIssue> paper_issues_for(const std::string& section) {
  std::vector<PaperIssue> out;
  for (const PaperIssue& i : paper_known_issues())
    if (i.section == section) out.push_back(i);
  return out;
}

}  // namespace hevctl::study
