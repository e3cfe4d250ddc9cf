// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The camera image for the live view: downscaled, saturated pixels tinted red, the
// extracted line drawn as dots (green, red where saturated), JPEG-encoded.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "omniprof/core/frame.hpp"
#include "omniprof/core/profile.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof::live {

class CameraThumbnail {
 public:
  CameraThumbnail(const SensorConfig& sensor, int max_width, int jpeg_quality);

  /// JPEG of `frame` with `profile` drawn on it into `jpeg`; scratch images are kept.
  void render(const FrameView& frame, const Profile& profile, std::vector<std::uint8_t>& jpeg);

 private:
  SensorConfig sensor_;
  int max_width_;
  std::vector<int> params_;
  cv::Mat small_, grey_, colour_, saturated_;
};

}  // namespace omniprof::live
