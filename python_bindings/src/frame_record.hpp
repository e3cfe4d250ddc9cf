// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A frame's context as a numpy record (frame_dtype): what a range task hands back with its
// points, so that the merge can call begin_frame as `process` does (docs/distributed.md).
#include <cstdint>

#include "omniprof/io/cloud_writer.hpp"

namespace omniprof::python {

struct FrameRecord {
  std::uint64_t index = 0;
  std::int64_t timestamp_ns = 0;
  double world_base[4][4] = {};  ///< T_world_base, row-major
  std::uint64_t points = 0;      ///< the frame's points, which follow the previous frame's
};

inline FrameRecord frame_record(const CloudFrame& frame) {
  FrameRecord r;
  r.index = frame.index;
  r.timestamp_ns = frame.timestamp_ns;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r.world_base[i][j] = frame.world_base.matrix()(i, j);
  return r;
}

inline CloudFrame cloud_frame(const FrameRecord& r) {
  CloudFrame frame;
  frame.index = r.index;
  frame.timestamp_ns = r.timestamp_ns;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) frame.world_base.matrix()(i, j) = r.world_base[i][j];
  return frame;
}

}  // namespace omniprof::python
