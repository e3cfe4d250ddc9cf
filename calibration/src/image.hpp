// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Private helpers shared by the calibration sources: OpenCV views of frames.
#include <opencv2/core.hpp>

#include "omniprof/core/frame.hpp"

namespace omniprof::detail {

/// A cv::Mat over the frame's pixels (CV_8U or CV_16U), no copy. Validates the view.
cv::Mat as_mat(const FrameView& view);

/// Bilinear sample at (u, v); points outside the image read as 0.
double sample_bilinear(const cv::Mat& image, double u, double v);

/// An 8-bit BGR copy for overlays, 16-bit images scaled to their bit depth.
cv::Mat to_bgr8(const FrameView& view);

}  // namespace omniprof::detail
