// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Yardsticks for the speed of radial extraction (docs/performance.md): the obvious
// OpenCV way done well, and one plain read pass over the frame (the memory floor).
#include <cstdint>
#include <memory>

#include "omniprof/core/extractor.hpp"

namespace omniprof {

/// Polar resampling with OpenCV: fixed-point maps (cv::convertMaps) built once, then per
/// frame cv::remap to an (in-fan rays) x (samples) image and per row the argmax and the
/// centre of mass of (intensity - threshold) over the run above the threshold around it,
/// capped at max_width. Fills ray, radius, intensity, width, sum, saturated.
class RemapExtractor {
 public:
  explicit RemapExtractor(const SensorConfig& sensor, int max_width = 32);
  ~RemapExtractor();
  RemapExtractor(const RemapExtractor&) = delete;
  RemapExtractor& operator=(const RemapExtractor&) = delete;

  /// Not thread-safe: the polar image is a member, reused across frames.
  void extract(const FrameView& frame, Profile& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads every pixel once and returns their sum, so the pass cannot be optimised away.
std::uint64_t read_pass(const FrameView& frame);

}  // namespace omniprof
