// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/frame_range.hpp"

#include <algorithm>

#include "omniprof/core/errors.hpp"

namespace omniprof {

std::vector<FrameRange> split_frames(std::size_t frames, std::size_t frames_per_range) {
  if (frames_per_range == 0) throw ConfigError("frames_per_task", "must be at least 1");
  std::vector<FrameRange> ranges;
  ranges.reserve((frames + frames_per_range - 1) / frames_per_range);
  for (std::size_t begin = 0; begin < frames; begin += frames_per_range) {
    ranges.push_back({begin, std::min(frames, begin + frames_per_range)});
  }
  return ranges;
}

}  // namespace omniprof
