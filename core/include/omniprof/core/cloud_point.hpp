// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One reconstructed point, as the cloud writers store it.
#include <cstdint>

namespace omniprof {

struct CloudPoint {
  float x = 0, y = 0, z = 0;  ///< metres (world frame, or sensor frame before the pose)
  float intensity = 0;        ///< peak grey level
  std::int32_t ray = 0;       ///< ray index
  std::uint32_t frame = 0;    ///< frame index of the source
  float range_sigma = 0;      ///< predicted 1-sigma range uncertainty, metres
  std::int64_t time_ns = 0;   ///< the frame's timestamp (the dataset's clock), nanoseconds

  bool operator==(const CloudPoint&) const = default;
};

}  // namespace omniprof
