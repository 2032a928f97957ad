// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/parallel.h"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace hevctl::robust {
namespace {

TEST(ParallelFor, EveryIndexOnceForAnyThreadCount) {
  for (unsigned threads : {1U, 2U, 3U, 8U}) {
    std::vector<int> hits(1000, 0);
    parallel_for(hits.size(), threads, [&](std::size_t i) { hits[i] += static_cast<int>(i); });
    for (std::size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i], static_cast<int>(i));
  }
}

TEST(ParallelFor, EmptyRangeRunsNothing) {
  int calls = 0;
  parallel_for(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, RethrowsTheBodysException) {
  EXPECT_THROW(parallel_for(100, 2,
                            [](std::size_t i) {
                              if (i == 37) throw std::runtime_error("sample 37");
                            }),
               std::runtime_error);
}

TEST(ParallelFor, ZeroMeansAllCores) { EXPECT_GE(resolve_threads(0), 1U); }

}  // namespace
}  // namespace hevctl::robust
