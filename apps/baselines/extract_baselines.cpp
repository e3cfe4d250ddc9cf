// SPDX-License-Identifier: BSD-3-Clause
#include "extract_baselines.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {

struct RemapExtractor::Impl {
  SensorConfig sensor;
  int max_width = 32;
  std::vector<std::int32_t> rays;
  cv::Mat map1;  // CV_16SC2: integer sample positions
  cv::Mat map2;  // CV_16UC1: interpolation table indices
  cv::Mat polar;
};

RemapExtractor::RemapExtractor(const SensorConfig& sensor, int max_width) : impl_(std::make_unique<Impl>()) {
  const SensorModel model(sensor);
  impl_->sensor = sensor;
  impl_->max_width = max_width;
  const auto& ex = sensor.extraction;
  const int samples = static_cast<int>(std::floor(ex.r_max - ex.r_min)) + 1;
  for (int i = 0; i < ex.rays; ++i) {
    if (model.in_fan(model.ray_angle(i))) impl_->rays.push_back(i);
  }
  cv::Mat map_x(static_cast<int>(impl_->rays.size()), samples, CV_32FC1);
  cv::Mat map_y(map_x.size(), CV_32FC1);
  for (int row = 0; row < map_x.rows; ++row) {
    const double phi = model.ray_angle(impl_->rays[static_cast<std::size_t>(row)]);
    for (int k = 0; k < samples; ++k) {
      const double r = ex.r_min + k;
      map_x.at<float>(row, k) = static_cast<float>(sensor.center.x() + r * std::cos(phi));
      map_y.at<float>(row, k) = static_cast<float>(sensor.center.y() + r * std::sin(phi));
    }
  }
  if (!map_x.empty()) cv::convertMaps(map_x, map_y, impl_->map1, impl_->map2, CV_16SC2);
}

RemapExtractor::~RemapExtractor() = default;

namespace {

template <typename P>
void rows_to_peaks(const cv::Mat& polar, const std::vector<std::int32_t>& rays, double threshold,
                   double r_min, int max_width, int max_value, Profile& out) {
  const int half = max_width / 2;
  for (int row = 0; row < polar.rows; ++row) {
    const P* p = polar.ptr<P>(row);
    const int n = polar.cols;
    const int arg = static_cast<int>(std::max_element(p, p + n) - p);
    if (p[arg] <= threshold) continue;
    int a = arg;
    while (a > 0 && arg - a < half && p[a - 1] > threshold) --a;
    int b = arg;
    while (b + 1 < n && b - arg < half && p[b + 1] > threshold) ++b;
    double m0 = 0;
    double m1 = 0;
    for (int k = a; k <= b; ++k) {
      const double w = p[k] - threshold;
      m0 += w;
      m1 += w * k;
    }
    Peak peak;
    peak.ray = rays[static_cast<std::size_t>(row)];
    peak.radius = r_min + m1 / m0;
    peak.intensity = static_cast<float>(p[arg]);
    peak.width = static_cast<float>(b - a + 1);
    peak.sum = static_cast<float>(m0);
    peak.saturated = p[arg] >= max_value;
    out.peaks.push_back(peak);
  }
}

}  // namespace

void RemapExtractor::extract(const FrameView& frame, Profile& out) {
  validate(frame);
  const auto& s = impl_->sensor;
  if (frame.width != s.camera.width || frame.height != s.camera.height) {
    throw ConfigError("camera", "frame size differs from the sensor's camera");
  }
  const bool mono8 = frame.format == PixelFormat::Mono8;
  const cv::Mat image(frame.height, frame.width, mono8 ? CV_8UC1 : CV_16UC1,
                      const_cast<std::uint8_t*>(frame.data), static_cast<std::size_t>(frame.stride));
  out.peaks.clear();
  out.rays_total = s.extraction.rays;
  out.rays_in_fan = static_cast<int>(impl_->rays.size());
  if (!impl_->map1.empty()) {
    cv::remap(image, impl_->polar, impl_->map1, impl_->map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(0));
    if (mono8) {
      rows_to_peaks<std::uint8_t>(impl_->polar, impl_->rays, s.extraction.threshold, s.extraction.r_min,
                                  impl_->max_width, frame.max_value(), out);
    } else {
      rows_to_peaks<std::uint16_t>(impl_->polar, impl_->rays, s.extraction.threshold, s.extraction.r_min,
                                   impl_->max_width, frame.max_value(), out);
    }
  }
  out.rays_with_peak = static_cast<int>(out.peaks.size());
  out.rays_without_peak = out.rays_in_fan - out.rays_with_peak;
  out.saturated = static_cast<int>(
      std::count_if(out.peaks.begin(), out.peaks.end(), [](const Peak& p) { return p.saturated; }));
}

std::uint64_t read_pass(const FrameView& frame) {
  validate(frame);
  std::uint64_t total = 0;
  const std::size_t row_bytes = static_cast<std::size_t>(frame.width) * frame.bytes_per_pixel();
  for (int v = 0; v < frame.height; ++v) {
    const std::uint8_t* row = frame.row8(v);
    // 32-bit lanes per row keep the loop vectorised without overflow (a row is < 2^24 bytes).
    std::uint32_t sum = 0;
    for (std::size_t k = 0; k < row_bytes; ++k) sum += row[k];
    total += sum;
  }
  return total;
}

}  // namespace omniprof
