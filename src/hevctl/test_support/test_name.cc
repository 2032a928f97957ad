// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/test_support/test_name.h"

namespace hevctl::test_support {

std::string test_name(std::string_view text) {
  std::string name;
  bool gap = false;
  for (const char c : text) {
    const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
    if (!keep) {
      gap = !name.empty();
      continue;
    }
    if (gap) name += '_';
    gap = false;
    name += c;
  }
  return name.empty() ? "empty" : name;
}

}  // namespace hevctl::test_support
