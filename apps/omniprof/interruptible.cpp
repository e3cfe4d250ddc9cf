// SPDX-License-Identifier: BSD-3-Clause
#include "interruptible.hpp"

#include <fmt/format.h>

#include <cstdio>

#include "omniprof/core/errors.hpp"
#include "omniprof/laser/shutdown_signals.hpp"

namespace omniprof::cli {

std::optional<int> run_interruptible(const std::function<void(const std::atomic<bool>& stop)>& work) {
  std::atomic<bool> stop{false};
  const ShutdownSignals signals([&stop](int) { stop.store(true); });
  try {
    work(stop);
  } catch (const Interrupted& e) {
    fmt::print(stderr, "\nomniprof: {}: {}; no output written\n", ShutdownSignals::name(signals.signal()),
               e.what());
    return 128 + signals.signal();
  }
  return std::nullopt;
}

}  // namespace omniprof::cli
