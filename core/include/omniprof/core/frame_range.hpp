// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Frame ranges [begin, end) of a dataset: the unit of work when a dataset is processed
// in pieces (omniprof.distributed, docs/distributed.md). A frame is one frames.raw
// record or one image file, so a range never splits a file's frame.
#include <cstddef>
#include <vector>

namespace omniprof {

struct FrameRange {
  std::size_t begin = 0;
  std::size_t end = 0;  ///< one past the last frame
  std::size_t size() const { return end - begin; }
  bool operator==(const FrameRange&) const = default;
};

/// Consecutive ranges of `frames_per_range` frames covering [0, frames), the last one
/// shorter. Throws ConfigError (key "frames_per_task") when frames_per_range is 0.
std::vector<FrameRange> split_frames(std::size_t frames, std::size_t frames_per_range);

}  // namespace omniprof
