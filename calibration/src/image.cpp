// SPDX-License-Identifier: BSD-3-Clause
#include "image.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace omniprof::detail {

cv::Mat as_mat(const FrameView& view) {
  validate(view);
  const int type = view.format == PixelFormat::Mono8 ? CV_8UC1 : CV_16UC1;
  return {view.height, view.width, type, const_cast<std::uint8_t*>(view.data),
          static_cast<std::size_t>(view.stride)};
}

double sample_bilinear(const cv::Mat& image, double u, double v) {
  const double fu = std::floor(u);
  const double fv = std::floor(v);
  const int u0 = static_cast<int>(fu);
  const int v0 = static_cast<int>(fv);
  const double du = u - fu;
  const double dv = v - fv;
  const auto at = [&image](int x, int y) -> double {
    if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) return 0.0;
    return image.depth() == CV_8U ? image.at<std::uint8_t>(y, x) : image.at<std::uint16_t>(y, x);
  };
  return (1 - dv) * ((1 - du) * at(u0, v0) + du * at(u0 + 1, v0)) +
         dv * ((1 - du) * at(u0, v0 + 1) + du * at(u0 + 1, v0 + 1));
}

cv::Mat to_bgr8(const FrameView& view) {
  const cv::Mat src = as_mat(view);
  cv::Mat grey;
  if (src.depth() == CV_8U) {
    grey = src;
  } else {
    src.convertTo(grey, CV_8U, 255.0 / view.max_value());
  }
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace omniprof::detail
