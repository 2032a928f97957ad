// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The results of `hevctl kharitonov` as data: the JSON document (--json) and the human-readable
// tables of one study::KharitonovStudy, built in one pass so that the two always agree.

#include <string>

#include <nlohmann/json.hpp>

#include "hevctl/study/kharitonov_study.h"

namespace hevctl::report {

struct KharitonovDocuments {
  nlohmann::json json;  ///< `hevctl kharitonov --json`
  std::string text;     ///< the tables `hevctl kharitonov` prints
};

KharitonovDocuments kharitonov_documents(const study::KharitonovStudy& study);

}  // namespace hevctl::report
