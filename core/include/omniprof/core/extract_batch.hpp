// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Peak extraction over many frames at once, one frame per task on a thread pool.
#include <span>

#include "omniprof/core/extractor.hpp"
#include "omniprof/core/thread_pool.hpp"

namespace omniprof {

/// Extracts frames[k] into out[k] for every k. `infos` is empty (default metadata) or as
/// long as `frames`; `out` at least as long. Reuses each profile's capacity. Throws
/// ConfigError for mismatched spans or, after the batch, the first frame that failed.
void extract_batch(const Extractor& extractor, std::span<const FrameView> frames,
                   std::span<const FrameInfo> infos, std::span<Profile> out, ThreadPool& pool);

}  // namespace omniprof
