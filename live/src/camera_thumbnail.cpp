// SPDX-License-Identifier: BSD-3-Clause
#include "camera_thumbnail.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "omniprof/core/errors.hpp"

namespace omniprof::live {

CameraThumbnail::CameraThumbnail(const SensorConfig& sensor, int max_width, int jpeg_quality)
    : sensor_(sensor), max_width_(max_width), params_{cv::IMWRITE_JPEG_QUALITY, jpeg_quality} {}

void CameraThumbnail::render(const FrameView& frame, const Profile& profile,
                             std::vector<std::uint8_t>& jpeg) {
  const bool mono8 = frame.format == PixelFormat::Mono8;
  const cv::Mat raw(frame.height, frame.width, mono8 ? CV_8UC1 : CV_16UC1,
                    const_cast<std::uint8_t*>(frame.data), static_cast<std::size_t>(frame.stride));
  const double scale = std::min(1.0, static_cast<double>(max_width_) / frame.width);
  cv::resize(raw, small_, cv::Size(), scale, scale, cv::INTER_AREA);
  // Saturation survives the averaging only where whole areas clip, which is what matters.
  cv::compare(small_, 0.98 * frame.max_value(), saturated_, cv::CMP_GE);
  small_.convertTo(grey_, CV_8U, 255.0 / frame.max_value());
  cv::cvtColor(grey_, colour_, cv::COLOR_GRAY2BGR);
  colour_.setTo(cv::Scalar(0, 0, 255), saturated_);
  const double step = 2 * std::numbers::pi / std::max(1, profile.rays_total);
  const int dot = std::max(1, colour_.cols / 320);
  for (const Peak& k : profile.peaks) {
    const double phi = step * k.ray;
    const cv::Point at(
        static_cast<int>(std::lround((sensor_.center.x() + k.radius * std::cos(phi)) * scale)),
        static_cast<int>(std::lround((sensor_.center.y() + k.radius * std::sin(phi)) * scale)));
    cv::circle(colour_, at, dot, k.saturated ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 0), cv::FILLED);
  }
  if (!cv::imencode(".jpg", colour_, jpeg, params_))
    throw IoError("cannot encode the camera thumbnail as JPEG");
}

}  // namespace omniprof::live
