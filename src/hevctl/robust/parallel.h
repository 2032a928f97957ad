// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <functional>

namespace hevctl::robust {

/// The number of worker threads to use for `requested` (0 = the machine's hardware
/// concurrency, at least 1).
unsigned resolve_threads(unsigned requested);

/// Calls `body(i)` for every i in [0, n), spread over `threads` workers (0 = all cores).
/// Work is handed out in index order from a shared counter; each index is processed exactly
/// once, so a body that writes only to slot i of a pre-sized output gives the same result for
/// any thread count. The first exception thrown by a body is rethrown here after every worker
/// has stopped (the remaining indices are skipped).
void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body);

}  // namespace hevctl::robust
