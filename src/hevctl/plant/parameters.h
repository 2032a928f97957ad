// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/name_table.h"

namespace hevctl::plant {

/// A closed interval [lo, hi] of reals.
struct Interval {
  /// Throws std::invalid_argument, quoting both values, unless lo and hi are finite and
  /// lo <= hi.
  Interval(double lo_value, double hi_value);

  bool contains(double x) const { return lo <= x && x <= hi; }
  double width() const { return hi - lo; }
  double midpoint() const { return 0.5 * (lo + hi); }

  double lo;
  double hi;
};

/// One row of Table 1, read from the embedded data/paper.toml.
struct Parameter {
  /// ASCII symbol, also the name accepted by set() and get(): "R_a", "theta_0", "J", ...
  std::string symbol;
  std::string description;
  /// SI unit as ASCII ("ohm", "N m s/rad", "kg m^2", "1" for dimensionless).
  std::string unit;
  /// Nominal value in SI units (r_tire in m although the paper prints mm).
  double nominal = 0.0;
  /// The printed uncertainty interval in SI units; empty for θ0 and g, which have none.
  std::optional<Interval> interval;
  /// True for J and B: rows the paper derives (eq 6: J = N²Jm + Jg, B = N²Bm + Bt) and prints;
  /// the row holds the printed numbers, whose lower ends differ from the interval arithmetic
  /// of the component rows (J: printed 0.009 vs 0.0062; B: printed 0.082 vs 0.081).
  bool derived = false;
};

// The fields carry the paper's symbols (R_a, K_sp, J_m, ...) rather than house lower_case, so
// that code reads like eqs (1)-(26).
// NOLINTBEGIN(readability-identifier-naming)

/// The physical parameters of the throttle (ETCS) and vehicle models, eqs (1)–(26), in SI
/// units, named by their Table 1 symbols. J and B are not stored: they follow from eq (6).
/// Default-constructed fields are NaN (so validate() rejects them); start from
/// nominal_parameters(), lower_parameters() or upper_parameters().
struct Parameters {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

  double R_a = kUnset;      ///< Armature resistance, Ω.
  double L_a = kUnset;      ///< Armature inductance, H.
  double K_b = kUnset;      ///< Back-EMF constant, V s/rad.
  double N = kUnset;        ///< Gear ratio θm/θ, dimensionless.
  double K_t = kUnset;      ///< Motor torque constant, N m/A.
  double K_sp = kUnset;     ///< Throttle return-spring constant, N m/rad.
  double R_af = kUnset;     ///< Focal point of the airflow on the plate, m.
  double theta_0 = kUnset;  ///< Spring pre-tension angle, rad.
  double R_p = kUnset;      ///< Throttle plate radius, m.
  double B_m = kUnset;      ///< Motor damping constant, N m s/rad.
  double B_t = kUnset;      ///< Throttle damping constant, N m s/rad.
  double J_m = kUnset;      ///< Motor inertia, kg m².
  double J_g = kUnset;      ///< Throttle inertia, kg m².
  double m = kUnset;        ///< Vehicle mass, kg.
  double alpha = kUnset;    ///< Aerodynamic drag coefficient, N/(m/s)² (eq 24).
  double gamma = kUnset;    ///< Engine force coefficient, N/√rad (eq 20; the paper prints N).
  double F_i = kUnset;      ///< Engine idle force, N (eq 20).
  double tau_e = kUnset;    ///< Engine time constant, s (eq 19).
  double b_w = kUnset;     ///< Bearing damping coefficient, N s (eq 25; the paper prints N ms/rad).
  double r_tire = kUnset;  ///< Tire radius, m (the paper prints mm).
  double mu = kUnset;      ///< Rolling friction coefficient, dimensionless (eq 23).
  double g = kUnset;       ///< Gravitational acceleration, m/s².

  /// Equivalent inertia reflected to the throttle, J = N² Jm + Jg (eq 6), kg m².
  double J() const { return N * N * J_m + J_g; }
  /// Equivalent damping reflected to the throttle, B = N² Bm + Bt (eq 6), N m s/rad.
  double B() const { return N * N * B_m + B_t; }
};
// NOLINTEND(readability-identifier-naming)

/// The columns of Table 1.
enum class TableColumn { kLower, kNominal, kUpper };
inline constexpr core::NameTable<TableColumn, 3> kTableColumnNames = {{
    {TableColumn::kLower, "lower"},
    {TableColumn::kNominal, "nominal"},
    {TableColumn::kUpper, "upper"},
}};
/// "lower", "nominal", "upper" (as parameters_from_spec() reads them).
constexpr std::string_view to_string(TableColumn column) {
  return core::name_of(kTableColumnNames, column);
}

/// The Table 1 "Value" column.
Parameters nominal_parameters();
/// Every parameter at the lower end of its Table 1 interval; θ0 and g (no interval) at nominal.
Parameters lower_parameters();
/// Every parameter at the upper end of its Table 1 interval; θ0 and g (no interval) at nominal.
Parameters upper_parameters();
/// nominal_parameters(), lower_parameters() or upper_parameters().
Parameters table1_parameters(TableColumn column);

// NOLINTBEGIN(readability-identifier-naming): the paper's symbols

/// The lumped throttle inertia and damping of eq (6).
struct LumpedMechanics {
  double J;  ///< kg m²
  double B;  ///< N m s/rad
};
// NOLINTEND(readability-identifier-naming)

/// {p.J(), p.B()}: eq (6) evaluated at p.
LumpedMechanics derived_lumped_mechanics(const Parameters& p);
/// J and B as Table 1 prints them for a column: nominal {0.021, 0.482}, lower {0.009, 0.082},
/// upper {0.0502, 1.443}. The lower pair is not eq (6) at lower_parameters() ({0.0062, 0.081}),
/// yet it is the pair that reproduces eq (29) G_L.
LumpedMechanics printed_lumped_mechanics(TableColumn column);

/// All rows of Table 1 in the paper's order that carry a number (the road grade β, printed as
/// "Variable", is left out), including the printed derived rows J and B.
std::vector<Parameter> parameter_table();

/// The names accepted by set() and get(): the 22 fields of Parameters, in Table 1 order.
const std::vector<std::string>& parameter_names();

/// Throws std::invalid_argument naming the first offending parameter and its value when a
/// field is non-finite, or out of its physical range: strictly positive R_a, L_a, K_b, N, K_t,
/// K_sp, J_m, J_g, m, gamma, tau_e, r_tire, g; non-negative R_af, R_p, B_m, B_t, alpha, b_w,
/// mu; θ0 and F_i any finite value (a negative F_i models regenerative braking force).
void validate(const Parameters& p);

/// Sets the field called `name` (a Table 1 symbol, see parameter_names()). Throws
/// std::invalid_argument listing the valid names for an unknown name, and, as validate()
/// does, for a value outside the parameter's physical range.
void set(Parameters& p, std::string_view name, double value);

/// The field called `name`. Throws std::invalid_argument listing the valid names for an
/// unknown name.
double get(const Parameters& p, std::string_view name);

}  // namespace hevctl::plant
