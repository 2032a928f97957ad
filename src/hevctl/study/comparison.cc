// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/comparison.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace hevctl::study {

std::string_view to_string(ComparisonStatus status) {
  return core::name_of(kComparisonStatusNames, status);
}

namespace {

double parse_printed(std::string_view printed) {
  double value = 0.0;
  const char* end = printed.data() + printed.size();
  const auto [ptr, ec] = std::from_chars(printed.data(), end, value);
  if (printed.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
    throw std::invalid_argument("'" + std::string(printed) + "' is not a printed decimal number");
  }
  return value;
}

}  // namespace

double printed_half_ulp(std::string_view printed) {
  parse_printed(printed);  // validates
  const std::size_t e = printed.find_first_of("eE");
  const std::string_view mantissa = printed.substr(0, e);
  int exponent = 0;
  if (e != std::string_view::npos) {
    std::string_view text = printed.substr(e + 1);
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    std::from_chars(text.data(), text.data() + text.size(), exponent);
  }
  const std::size_t dot = mantissa.find('.');
  const int decimals =
      dot == std::string_view::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

ComparisonStatus compare_to_printed(std::string_view printed, double ours) {
  const double paper = parse_printed(printed);
  if (!std::isfinite(ours)) return ComparisonStatus::kNotComparable;
  const double slack = printed_half_ulp(printed) + 1e-12 * std::max(std::abs(paper), 1.0);
  return std::abs(ours - paper) <= slack ? ComparisonStatus::kReproduced
                                         : ComparisonStatus::kDiffers;
}

}  // namespace hevctl::study
