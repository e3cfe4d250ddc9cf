// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The host clock every host timestamp is on (frames, poses, lasers, gaps).
#include <cstdint>

namespace omniprof {

/// Monotonic host clock in nanoseconds (CLOCK_MONOTONIC), the time base of host timestamps.
std::int64_t monotonic_now_ns();

}  // namespace omniprof
