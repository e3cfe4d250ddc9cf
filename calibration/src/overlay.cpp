// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/overlay.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "image.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"

namespace omniprof {
namespace {

constexpr int kShift = 4;  // fractional bits: overlays drawn at 1/16 px
constexpr double kScale = 1 << kShift;

cv::Point fixed(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * kScale)), static_cast<int>(std::lround(p.y() * kScale))};
}

void cross(cv::Mat& img, const Eigen::Vector2d& p, double size, const cv::Scalar& colour) {
  cv::line(img, fixed(p - Eigen::Vector2d(size, 0)), fixed(p + Eigen::Vector2d(size, 0)), colour, 1,
           cv::LINE_AA, kShift);
  cv::line(img, fixed(p - Eigen::Vector2d(0, size)), fixed(p + Eigen::Vector2d(0, size)), colour, 1,
           cv::LINE_AA, kShift);
}

void write_png(const cv::Mat& img, const std::filesystem::path& png) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", img, bytes)) throw IoError("cannot encode the overlay " + png.string());
  write_file_atomically(png, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

void write_mirror_overlay(const FrameView& frame, const Ellipse& rim, const std::filesystem::path& png) {
  cv::Mat img = detail::to_bgr8(frame);
  std::vector<cv::Point> poly;
  for (int i = 0; i < 720; ++i) poly.push_back(fixed(rim.point_at(i * 2.0 * std::numbers::pi / 720.0)));
  cv::polylines(img, poly, true, cv::Scalar(0, 255, 0), 1, cv::LINE_AA, kShift);
  const double size = std::max(10.0, 0.03 * rim.major);
  cross(img, rim.center, size, cv::Scalar(0, 0, 255));
  cross(img, Eigen::Vector2d((frame.width - 1) / 2.0, (frame.height - 1) / 2.0), size, cv::Scalar(255, 0, 0));
  write_png(img, png);
}

}  // namespace omniprof
