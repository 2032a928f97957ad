// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input to every subcommand, end to end: the command-line contract of
// ../shared/DESIGN.md ("Command-line contract"; "Errors": bad caller input names the offending
// values, the CLI turns it into one clear line and a nonzero exit) and README.md ("Exit codes:
// 2 bad input"). Every row of the table must give
//   - exit status 2,
//   - exactly one line on stderr, which contains the offending value,
//   - nothing on stdout, and nothing under --out: the output directory is not even created,
//     and an existing file given as --out is left as it was.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/test_support/files.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;

// The input files the table refers to as {in}/NAME: each near a valid one, broken in one way.
const std::vector<std::pair<std::string, std::string>>& input_files() {
  static const std::vector<std::pair<std::string, std::string>> kFiles = {
      // Speed profiles (sim::parse_speed_profile_csv: header t,v_ref).
      {"empty.csv", ""},
      {"header_only.csv", "t,v_ref\n"},
      {"wrong_header.csv", "time,speed\n0,20\n"},
      {"ragged.csv", "t,v_ref\n0,20\n3,20,7\n"},
      {"non_monotone.csv", "t,v_ref\n0,20\n10,22\n5.5,21\n"},
      {"repeated_time.csv", "t,v_ref\n0,20\n4,20\n4,25\n"},
      {"nan_speed.csv", "t,v_ref\n0,20\n1,nan\n"},
      {"inf_time.csv", "t,v_ref\n0,20\ninf,20\n"},
      {"negative_speed.csv", "t,v_ref\n0,20\n1,-3\n"},
      {"text_cell.csv", "t,v_ref\n0,20\n1,fast\n"},
      // Grade profiles (sim::parse_grade_csv: t,beta_deg or x,beta_deg, |beta| <= 89 deg).
      {"steep_grade.csv", "t,beta_deg\n0,0\n5,95\n"},
      {"grade_empty_cell.csv", "x,beta_deg\n0,\n"},
      // simulate --config (same keys as the flags).
      {"rtol_string.toml", "rtol = \"small\"\n"},
      {"unknown_key.toml", "speed = 3.0\n"},
      {"syntax_error.toml", "solver = \n"},
      {"json_number.toml", "json = 1\n"},
      {"controller_number.toml", "controller = 5\n"},
      {"solver_unknown.toml", "solver = \"euler\"\n"},
      {"rtol_nan.toml", "rtol = nan\n"},
      // reduce, discretize and codegen --config (their field tables' keys).
      {"reduce_unknown_key.toml", "order = 2\nordr = 2\n"},
      {"reduce_order_string.toml", "order = \"two\"\n"},
      {"reduce_order_fraction.toml", "order = 1.5\n"},
      {"reduce_unknown_method.toml", "order = 1\nmethod = \"pade\"\n"},
      {"discretize_unknown_key.toml", "controler = \"paper:C_hinf\"\n"},
      {"discretize_controller_number.toml", "controller = 5\n"},
      {"discretize_negative_period.toml", "controller = \"paper:C_hinf\"\nsample-period = -1e-3\n"},
      {"discretize_unknown_method.toml",
       "controller = \"paper:C_hinf\"\nsample-period = 1e-3\ndiscretization = \"bilinear\"\n"},
      {"codegen_unknown_key.toml",
       "controller = \"pid\"\nsample_period = 1e-3\nprecison = \"float\"\n"},
      {"codegen_period_string.toml", "controller = \"pid\"\nsample_period = \"fast\"\n"},
      {"codegen_unknown_precision.toml",
       "controller = \"pid\"\nsample_period = 1e-3\nprecision = \"half\"\n"},
      {"codegen_one_limit.toml", "controller = \"pid\"\nsample_period = 1e-3\nlimits = \"1\"\n"},
      {"codegen_zero_samples.toml",
       "controller = \"pid\"\nsample_period = 1e-3\nmax-samples = 0\n"},
      // --params FILE.toml (plant::parameters_from_toml).
      {"params_string.toml", "[parameters]\nm = \"heavy\"\n"},
      {"params_unknown.toml", "[parameters]\nmass = 1200.0\n"},
      {"params_negative.toml", "m = -1200.0\n"},
      {"params_nan.toml", "tau_e = nan\n"},
      {"params_inf.toml", "F_i = inf\n"},
      {"params_not_table.toml", "parameters = 5\n"},
      {"params_syntax.toml", "[parameters\nm = 1\n"},
      // A regular file where --out wants a directory.
      {"a_file", "keep me\n"},
  };
  return kFiles;
}

struct BadInput {
  const char* name;       // the test's name
  const char* args;       // {in}: the input files' directory; {out}: a fresh output path
  const char* offending;  // what the error line must quote
};

// What GoogleTest prints for the parameter (ctest -N, failure messages) instead of its bytes.
void PrintTo(const BadInput& c, std::ostream* os) { *os << "hevctl " << c.args; }

const BadInput kBadInputs[] = {
    // ---- the program ----
    {"UnknownSubcommand", "frobnicate --out {out}", "frobnicate"},
    {"UnknownFlag", "analyze --plant paper:G_N --plnt x --out {out}", "--plnt"},
    // ---- analyze: systems (lti::TransferFunction::parse, cli::resolve_system) ----
    {"AnalyzeUnbalancedParenthesis", "analyze --plant '(s+1/(s+2)' --out {out}", "(s+1/(s+2)"},
    {"AnalyzeTruncatedDenominator", "analyze --plant '1/(s^2+s+' --out {out}", "1/(s^2+s+"},
    {"AnalyzeDivisionByZero", "analyze --plant '1/(s-s)' --out {out}", "s-s"},
    {"AnalyzeOverflowingNumber", "analyze --plant '1e999/(s+1)' --out {out}", "1e999"},
    {"AnalyzeInfCoefficient", "analyze --plant 'inf/(s+1)' --out {out}", "'inf'"},
    {"AnalyzeUnknownNameInString", "analyze --plant '1/(s+a1)' --out {out}", "a1"},
    {"AnalyzeSuperscriptPower", "analyze --plant '1/(s²+1)' --out {out}", "U+00B2"},
    {"AnalyzeEmptyPlant", "analyze --plant '' --out {out}", "--plant"},
    {"AnalyzeMissingPlant", "analyze --controller gain:1 --out {out}", "--plant"},
    {"AnalyzeUnknownPaperPlant", "analyze --plant paper:G_X --out {out}", "G_X"},
    // pid has a transfer function (the paper PID's C(s)); the adaptive laws have none.
    {"AnalyzeUnknownController", "analyze --plant paper:G_N --controller lqr --out {out}", "lqr"},
    {"AnalyzeAdaptiveController", "analyze --plant paper:G_N --controller sm-mras --out {out}",
     "sm-mras"},
    {"AnalyzeNanGain", "analyze --plant paper:G_N --controller gain:nan --out {out}", "gain:nan"},
    {"AnalyzeInfGain", "analyze --plant paper:G_N --controller gain:-inf --out {out}", "gain:-inf"},
    {"AnalyzeGainWithTrailingText", "analyze --plant paper:G_N --controller gain:1e-4x --out {out}",
     "gain:1e-4x"},
    {"AnalyzeNanSkew", "analyze --plant paper:G_N --skew nan --out {out}", "--skew 'nan'"},
    {"AnalyzeInfSkew", "analyze --plant paper:G_N --skew -inf --out {out}", "'-inf'"},
    {"AnalyzeSkewNotANumber", "analyze --plant paper:G_N --skew wide --out {out}", "'wide'"},
    {"AnalyzeOutIsAFile", "analyze --plant paper:G_N --out {in}/a_file", "a_file"},
    {"AnalyzeOutUnderAFile", "analyze --plant paper:G_N --out {in}/a_file/sub", "a_file/sub"},
    // ---- simulate: names ----
    {"SimulateUnknownController", "simulate --controller lqr --out {out}", "lqr"},
    {"SimulateUnknownLoop", "simulate --loop double --out {out}", "double"},
    {"SimulateFuzzyInTheSingleLoop", "simulate --controller stf-pid --loop single --out {out}",
     "stf-pid"},
    {"SimulateUnknownAntiWindup",
     "simulate --controller gain:1e-4 --anti-windup windup --out {out}", "windup"},
    {"SimulateAntiWindupForThePid", "simulate --controller pid --anti-windup hanus --out {out}",
     "pid"},
    {"SimulateUnknownDiscretization",
     "simulate --controller paper:C_hinf --discretization euler --out {out}", "euler"},
    {"SimulatePrewarpWithZoh",
     "simulate --controller paper:C_hinf --discretization zoh --prewarp 10 --out {out}", "10"},
    {"SimulatePrewarpAboveNyquist", "simulate --controller paper:C_hinf --prewarp 5000 --out {out}",
     "5000"},
    {"SimulateHanusStrictlyProper",
     "simulate --controller '1/(s+1)' --anti-windup hanus --out {out}", "hanus"},
    {"SimulateMissingControllerFile", "simulate --controller nosuch.json --out {out}",
     "nosuch.json"},
    {"SimulateImproperController", "simulate --controller 's^2/(s+1)' --out {out}", "s^2/(s+1)"},
    {"SimulateUnknownPaperController", "simulate --controller paper:C_lqr --out {out}",
     "paper:C_lqr"},
    {"MonteCarloNonlinearUnknownLoop",
     "montecarlo --mode nonlinear --controller pid --loop sideways -n 2 --out {out}", "sideways"},
    {"MonteCarloNonlinearBadGrade",
     "montecarlo --mode nonlinear --controller pid --grade random:often -n 2 --out {out}",
     "random:often"},
    {"SimulateUnknownParams", "simulate --params bogus --out {out}", "bogus"},
    {"SimulateNegativeSeed", "simulate --params sample:-1 --out {out}", "sample:-1"},
    {"SimulateUnknownEngineMap", "simulate --engine-map linear --out {out}", "linear"},
    {"SimulateUnknownProfile", "simulate --profile nosuch --out {out}", "nosuch"},
    {"SimulateUnknownStart", "simulate --start flying --out {out}", "flying"},
    {"SimulateUnknownSolver", "simulate --solver euler --out {out}", "euler"},
    {"SimulateUnknownRealization", "simulate --realization hybrid --out {out}", "hybrid"},
    {"SimulateContinuousStfPid",
     "simulate --controller stf-pid --realization continuous --out {out}", "stf-pid"},
    {"SimulateUnknownReferenceModel",
     "simulate --controller sm-mras --reference-model rm9 --out {out}", "rm9"},
    {"SimulateUnknownSwitching", "simulate --controller sm-mras --switching smooth --out {out}",
     "smooth"},
    {"SimulateNegativeBoundaryLayer",
     "simulate --controller sm-mras --switching sat --boundary-layer -0.5 --out {out}",
     "boundary_layer = -0.5"},
    {"SimulateMissingRuleBase",
     "simulate --controller stf-pid --fuzzy-rules {in}/missing.fll --out {out}", "missing.fll"},
    // ---- simulate: numbers ----
    {"SimulateNegativeRtol", "simulate --rtol -1e-6 --out {out}", "--rtol -1e-06"},
    {"SimulateNanRtol", "simulate --rtol nan --out {out}", "--rtol nan"},
    {"SimulateRtolAboveOne", "simulate --rtol 2 --out {out}", "--rtol 2"},
    {"SimulateZeroSamplePeriod", "simulate --sample-period 0 --out {out}", "--sample-period 0"},
    {"SimulateInfiniteTFinal", "simulate --t-final inf --out {out}", "--t-final inf"},
    {"SimulateNegativeRk4Step", "simulate --solver rk4 --rk4-step -0.001 --out {out}",
     "--rk4-step -0.001"},
    {"SimulateNanRk4Step", "simulate --solver rk4 --rk4-step nan --out {out}", "--rk4-step"},
    {"SimulateTextRtol", "simulate --rtol tight --out {out}", "tight"},
    {"SimulateGradeBeyondVertical", "simulate --grade const:95 --out {out}", "const:95"},
    {"SimulateNanGrade", "simulate --grade const:nan --out {out}", "'nan'"},
    {"SimulateGradeNotANumber", "simulate --grade const:steep --out {out}", "'steep'"},
    {"SimulateGradeBadSeed", "simulate --grade random:x --out {out}", "random:x"},
    // ---- simulate: CSV profiles ----
    {"SimulateEmptyProfile", "simulate --profile {in}/empty.csv --out {out}", "empty.csv"},
    {"SimulateHeaderOnlyProfile", "simulate --profile {in}/header_only.csv --out {out}",
     "header_only.csv"},
    {"SimulateWrongHeader", "simulate --profile {in}/wrong_header.csv --out {out}", "time,speed"},
    {"SimulateRaggedProfile", "simulate --profile {in}/ragged.csv --out {out}", "3,20,7"},
    {"SimulateNonMonotoneTime", "simulate --profile {in}/non_monotone.csv --out {out}", "5.5"},
    {"SimulateRepeatedTime", "simulate --profile {in}/repeated_time.csv --out {out}",
     "repeated_time.csv:4"},
    {"SimulateNanSpeed", "simulate --profile {in}/nan_speed.csv --out {out}", "nan_speed.csv:3"},
    {"SimulateInfTime", "simulate --profile {in}/inf_time.csv --out {out}", "'inf'"},
    {"SimulateNegativeSpeed", "simulate --profile {in}/negative_speed.csv --out {out}", "'-3'"},
    {"SimulateTextCell", "simulate --profile {in}/text_cell.csv --out {out}", "fast"},
    {"SimulateSteepGradeCsv", "simulate --grade {in}/steep_grade.csv --out {out}", "'95'"},
    {"SimulateGradeEmptyCell", "simulate --grade {in}/grade_empty_cell.csv --out {out}",
     "grade_empty_cell.csv:2"},
    {"SimulateMissingGradeFile", "simulate --grade {in}/missing.csv --out {out}", "missing.csv"},
    // ---- simulate: TOML ----
    {"ConfigMissingFile", "simulate --config {in}/missing.toml --out {out}", "missing.toml"},
    {"ConfigStringForNumber", "simulate --config {in}/rtol_string.toml --out {out}", "rtol"},
    {"ConfigUnknownKey", "simulate --config {in}/unknown_key.toml --out {out}", "speed"},
    {"ConfigSyntaxError", "simulate --config {in}/syntax_error.toml --out {out}",
     "syntax_error.toml:1"},
    {"ConfigNumberForBool", "simulate --config {in}/json_number.toml --out {out}", "json"},
    {"ConfigNumberForString", "simulate --config {in}/controller_number.toml --out {out}",
     "controller"},
    {"ConfigUnknownSolver", "simulate --config {in}/solver_unknown.toml --out {out}", "euler"},
    {"ConfigNanRtol", "simulate --config {in}/rtol_nan.toml --out {out}", "rtol"},
    {"ParamsStringForNumber", "simulate --params {in}/params_string.toml --out {out}", "'m'"},
    {"ParamsUnknownName", "simulate --params {in}/params_unknown.toml --out {out}", "mass"},
    {"ParamsNegativeMass", "simulate --params {in}/params_negative.toml --out {out}", "-1200"},
    {"ParamsNanTimeConstant", "simulate --params {in}/params_nan.toml --out {out}", "tau_e"},
    {"ParamsInfiniteForce", "simulate --params {in}/params_inf.toml --out {out}", "F_i"},
    {"ParamsNotATable", "simulate --params {in}/params_not_table.toml --out {out}", "parameters"},
    {"ParamsSyntaxError", "simulate --params {in}/params_syntax.toml --out {out}",
     "params_syntax.toml:1"},
    {"SimulateOutIsAFile", "simulate --out {in}/a_file", "a_file"},
    // ---- linearize ----
    {"LinearizeUnknownSubsystem", "linearize --subsystem engine", "engine"},
    {"LinearizeUnknownMethod", "linearize --method secant", "secant"},
    {"LinearizeUnknownPoint", "linearize --at midpoint", "midpoint"},
    {"LinearizeSpeedNotANumber", "linearize --at trim:speed=abc", "speed=abc"},
    {"LinearizeNanSpeed", "linearize --at trim:speed=nan,grade=5", "speed=nan"},
    {"LinearizeMissingSpeed", "linearize --at trim:grade=5", "trim:grade=5"},
    {"LinearizeUnknownKey", "linearize --at trim:speed=20,slope=3", "slope"},
    {"LinearizeUnknownParams", "linearize --params upper2", "upper2"},
    {"LinearizeUnknownEngineMap", "linearize --engine-map turbo", "turbo"},
    {"LinearizeParamsFileTypeError", "linearize --params {in}/params_string.toml", "'m'"},
    // ---- kharitonov ----
    {"KharitonovLowAboveHigh", "kharitonov --lower 1,5,3 --upper 1,2,3",
     "lower bound 5 > upper bound 2"},
    {"KharitonovRaggedBounds", "kharitonov --lower 1,2,3 --upper 1,2",
     "lower has 3 coefficients, upper 2"},
    {"KharitonovNanBound", "kharitonov --lower 1,nan,3 --upper 1,2,3", "'nan'"},
    {"KharitonovEmptyItem", "kharitonov --lower ,1 --upper 1,1", ",1"},
    {"KharitonovMissingUpper", "kharitonov --lower 1,2,3", "--upper"},
    {"KharitonovUnknownCase", "kharitonov --case paper:4", "paper:4"},
    {"KharitonovTwoModes", "kharitonov --case paper:1 --plant paper:G_N", "--case"},
    {"KharitonovBrokenPlant", "kharitonov --plant 's+'", "s+"},
    {"KharitonovControllerWithoutPlant", "kharitonov --case paper:2 --controller gain:1", "gain:1"},
    {"KharitonovOneSweepPoint",
     "kharitonov --plant paper:G_interval --controller paper:C_hinf --sweep-points 1",
     "--sweep-points 1"},
    // ---- montecarlo ----
    {"MonteCarloUnknownController", "montecarlo --controller bogus --out {out}", "bogus"},
    {"MonteCarloZeroSamples", "montecarlo --controller gain:1e-4 --samples 0 --out {out}",
     "--samples"},
    {"MonteCarloNegativeSamples", "montecarlo --controller gain:1e-4 --samples -5 --out {out}",
     "'-5'"},
    {"MonteCarloBadSeed", "montecarlo --controller gain:1e-4 --seed x1 --out {out}", "x1"},
    {"MonteCarloUnknownSampling", "montecarlo --controller gain:1e-4 --sampling halton --out {out}",
     "halton"},
    {"MonteCarloUnknownMode", "montecarlo --controller gain:1e-4 --mode chaos --out {out}",
     "chaos"},
    // --integrator is removed (issue 29): refused with a line naming its spelling --solver.
    {"MonteCarloRemovedIntegrator",
     "montecarlo --controller gain:1e-4 --mode nonlinear --integrator dopri5 --out {out}",
     "--solver"},
    {"MonteCarloUnknownSolver",
     "montecarlo --controller gain:1e-4 --mode nonlinear --solver euler --out {out}", "euler"},
    {"MonteCarloNanGrade",
     "montecarlo --controller gain:1e-4 --mode nonlinear --grade nan --out {out}", "nan"},
    {"MonteCarloUnknownBox",
     "montecarlo --controller gain:1e-4 --worst-case --box weird --out {out}", "weird"},
    {"MonteCarloZeroBoxSamples",
     "montecarlo --controller gain:1e-4 --worst-case --box-samples 0 --out {out}", "--box-samples"},
    {"MonteCarloNegativeThreads", "montecarlo --controller gain:1e-4 --threads -1 --out {out}",
     "--threads = -1"},
    {"MonteCarloOutIsAFile", "montecarlo --controller gain:1e-4 --out {in}/a_file", "a_file"},
    // ---- hinf ----
    {"HinfUnknownMethod", "hinf --method lmi --out {out}", "lmi"},
    {"HinfBrokenWeight", "hinf --w1 '1/(s+' --out {out}", "1/(s+"},
    {"HinfUnknownPlant", "hinf --plant paper:G_Q --out {out}", "G_Q"},
    {"HinfNoWeights", "hinf --w1 none --w2 none --w3 none --out {out}", "W1, W2, W3"},
    {"HinfGammaRangeReversed", "hinf --method bisection --gamma-min 5 --gamma-max 1 --out {out}",
     "--gamma-min 5"},
    {"HinfNegativeTolerance", "hinf --tol -0.01 --out {out}", "-0.01"},
    {"HinfNanGammaMax", "hinf --gamma-max nan --out {out}", "--gamma-max 'nan'"},
    {"HinfZeroGammaMinForHinfopt", "hinf --gamma-min 0 --out {out}", "--gamma-min 0"},
    {"HinfOutUnderAFile", "hinf --out {in}/a_file/sub", "a_file/sub"},
    // ---- reduce ----
    {"ReduceUnknownMethod", "reduce --method pade --order 2", "pade"},
    {"ReduceOrderTooHigh", "reduce --order 9", "--order 9"},
    {"ReduceNegativeOrder", "reduce --order -1", "--order -1"},
    {"ReduceOrderNotANumber", "reduce --order two", "two"},
    {"ReduceStaticGain", "reduce --controller gain:5 --order 0", "gain:5"},
    {"ReduceMissingOrder", "reduce --method routh", "--order"},
    {"ReduceBrokenPlant", "reduce --plant '1/(s+1' --order 2", "1/(s+1"},
    {"ReduceOutUnderAFile", "reduce --order 2 --out {in}/a_file/sub", "a_file/sub"},
    {"ReduceOutWithBadOrder", "reduce --order 9 --out {out}", "--order 9"},
    {"ReduceOutWithUnknownMethod", "reduce --method pade --order 2 --out {out}", "pade"},
    // --config FILE (issue 29): one line naming the file and the key, as simulate's.
    {"ReduceConfigUnknownKey", "reduce --config {in}/reduce_unknown_key.toml --out {out}",
     "reduce_unknown_key.toml: unknown key 'ordr'; the keys are controller, method, order, plant"},
    {"ReduceConfigOrderString", "reduce --config {in}/reduce_order_string.toml --out {out}",
     "reduce_order_string.toml: 'order' must be a number"},
    {"ReduceConfigOrderFraction", "reduce --config {in}/reduce_order_fraction.toml --out {out}",
     "reduce_order_fraction.toml: --order '1.5': not an integer"},
    {"ReduceConfigUnknownMethod", "reduce --config {in}/reduce_unknown_method.toml --out {out}",
     "reduce_unknown_method.toml: --method: unknown reduction method 'pade'"},
    // ---- discretize ----
    {"DiscretizeUnknownMethod",
     "discretize --controller paper:C_hinf --sample-period 1e-3 --discretization bilinear",
     "bilinear"},
    // Renamed (issue 29, one vocabulary: --discretization for a c2d method everywhere).
    {"DiscretizeOldMethodFlag",
     "discretize --controller paper:C_hinf --sample-period 1e-3 --method tustin",
     "--method: renamed: use --discretization"},
    {"DiscretizeZeroPeriod", "discretize --controller paper:C_hinf --sample-period 0",
     "--sample-period '0'"},
    {"DiscretizeNanPeriod", "discretize --controller paper:C_hinf --sample-period nan", "'nan'"},
    {"DiscretizeNegativePeriod", "discretize --controller paper:C_hinf --sample-period -0.01",
     "'-0.01'"},
    {"DiscretizeMissingPeriod", "discretize --controller paper:C_hinf", "--sample-period"},
    {"DiscretizePrewarpWithZoh",
     "discretize --controller paper:C_hinf --sample-period 1e-3 --discretization zoh --prewarp 10",
     "--prewarp 10"},
    {"DiscretizePrewarpAboveNyquist",
     "discretize --controller paper:C_hinf --sample-period 1e-3 --prewarp 4000", "'4000'"},
    {"DiscretizeNegativePrewarp",
     "discretize --controller paper:C_hinf --sample-period 1e-3 --prewarp -5", "'-5'"},
    {"DiscretizeUnknownController", "discretize --controller paper:C_x --sample-period 1e-3",
     "C_x"},
    {"DiscretizeImproperController", "discretize --controller 's^2+1' --sample-period 1e-3",
     "s^2+1"},
    {"DiscretizeConfigUnknownKey",
     "discretize --config {in}/discretize_unknown_key.toml --out {out}",
     "discretize_unknown_key.toml: unknown key 'controler'"},
    {"DiscretizeConfigControllerNumber",
     "discretize --config {in}/discretize_controller_number.toml --out {out}",
     "discretize_controller_number.toml: 'controller' must be a string"},
    {"DiscretizeConfigNegativePeriod",
     "discretize --config {in}/discretize_negative_period.toml --out {out}",
     "discretize_negative_period.toml: --sample-period '-0.001': must be a finite number of "
     "seconds > 0"},
    {"DiscretizeConfigUnknownMethod",
     "discretize --config {in}/discretize_unknown_method.toml --out {out}",
     "discretize_unknown_method.toml: unknown discretization method 'bilinear'"},
    // ---- codegen (its own table: codegen_test) ----
    {"CodegenConfigUnknownKey", "codegen --config {in}/codegen_unknown_key.toml --out {out}",
     "codegen_unknown_key.toml: unknown key 'precison'"},
    {"CodegenConfigPeriodString", "codegen --config {in}/codegen_period_string.toml --out {out}",
     "codegen_period_string.toml: 'sample_period' must be a number"},
    {"CodegenConfigUnknownPrecision",
     "codegen --config {in}/codegen_unknown_precision.toml --out {out}",
     "codegen_unknown_precision.toml: --precision 'half'"},
    {"CodegenConfigOneLimit", "codegen --config {in}/codegen_one_limit.toml --out {out}",
     "codegen_one_limit.toml: --limits '1': expected LO,HI"},
    {"CodegenConfigZeroSamples", "codegen --config {in}/codegen_zero_samples.toml --out {out}",
     "codegen_zero_samples.toml: --max-samples 0: expected a number > 0"},
    // ---- reproduce ----
    {"ReproduceUnknownPrefix", "reproduce --only nosuch --out {out}", "nosuch"},
    {"ReproduceOutIsAFile", "reproduce --only table7 --out {in}/a_file", "a_file"},
    {"ReproduceOutUnderAFile", "reproduce --only table7 --out {in}/a_file/sub", "a_file/sub"},
};

std::string replace_all(std::string s, std::string_view from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// The suite's scratch directory: the input files under in/, the output paths out_NAME.
const fs::path& scratch_dir() {
  static const fs::path kDir = hevctl::test_support::fresh_path("bad_input");
  return kDir;
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(scratch_dir());
    fs::create_directories(scratch_dir() / "in");
    for (const auto& [name, text] : input_files())
      std::ofstream(scratch_dir() / "in" / name) << text;
  }
  static void TearDownTestSuite() { fs::remove_all(scratch_dir()); }
};

TEST_P(BadInputTest, ExitsTwoWithOneLineNamingTheValueAndWritesNothing) {
  const BadInput& c = GetParam();
  const fs::path& dir = scratch_dir();
  const fs::path out = dir / (std::string("out_") + c.name);
  const std::string args =
      replace_all(replace_all(c.args, "{in}", (dir / "in").string()), "{out}", out.string());
  const CommandResult r = run(args);
  SCOPED_TRACE("hevctl " + args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_FALSE(r.err.empty() || r.err.back() != '\n') << r.err;
  EXPECT_NE(r.err.find(c.offending), std::string::npos)
      << "the error line does not quote '" << c.offending << "': " << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(out)) << out << " was created";
  EXPECT_EQ(read_file(dir / "in" / "a_file"), "keep me\n");
  // The input directory holds the input files and nothing else (no stray temporaries).
  std::size_t entries = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "in")) entries += e.exists();
  EXPECT_EQ(entries, input_files().size());
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputTest, ::testing::ValuesIn(kBadInputs),
                         [](const ::testing::TestParamInfo<BadInput>& p) {
                           return std::string(p.param.name);
                         });

// The table is the minimum and then some, and covers every subcommand.
TEST(BadInputTable, CoversEverySubcommand) {
  EXPECT_GE(std::size(kBadInputs), 40u);
  for (const char* sub : {"analyze", "simulate", "linearize", "kharitonov", "montecarlo", "hinf",
                          "reduce", "discretize", "reproduce"}) {
    bool found = false;
    for (const BadInput& c : kBadInputs) found = found || std::string_view(c.args).starts_with(sub);
    EXPECT_TRUE(found) << sub;
  }
}

}  // namespace
