// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to hevctl::sim: argument checks and message formatting shared by the integrators.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace hevctl::sim::detail {

/// "[x0, x1, ...]" at 17 significant digits (a failure message's state).
std::string format_state(std::span<const double> x);
/// v at 17 significant digits.
std::string number(double v);
/// Throws std::invalid_argument naming `who` unless n >= 1, x.size() == n and x is finite.
void check_state(std::string_view who, int n, std::span<const double> x);
/// Throws std::invalid_argument naming `who` unless t is finite.
void check_time(std::string_view who, double t);
/// Throws std::invalid_argument naming `who` unless t_out is finite and >= t_now.
void check_forward(std::string_view who, double t_now, double t_out);
/// The first index whose entry is non-finite or has |x_i| > limit; -1 if none.
int first_bad_entry(std::span<const double> x, double limit);

}  // namespace hevctl::sim::detail
