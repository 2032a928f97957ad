// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The result of `hevctl codegen` as its JSON document (--json).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hevctl/codegen/codegen.h"

namespace hevctl::report {

/// {"name", "kind", "controller", "loop", "precision", "sample_period", "files", "design",
/// "realization" (LTI: the chosen one and every candidate's sensitivity), "vectors",
/// "arithmetic", "conventions"}; `files` are the names written under --out.
nlohmann::json codegen_json(const codegen::CodegenRequest& request,
                            const codegen::CodegenResult& result,
                            const std::vector<std::string>& files);

}  // namespace hevctl::report
