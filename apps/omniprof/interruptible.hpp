// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A command's long work that SIGINT, SIGTERM and SIGHUP end (docs/reliability.md).
#include <atomic>
#include <functional>
#include <optional>

namespace omniprof::cli {

/// Runs `work(stop)` with the three signals raising `stop`. When the work ends with
/// Interrupted, says so on stderr ("omniprof: SIGINT: ...; no output written") and returns
/// the exit status 128 + the signal; nullopt when it ran to its end.
std::optional<int> run_interruptible(const std::function<void(const std::atomic<bool>& stop)>& work);

}  // namespace omniprof::cli
