// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/color_map.hpp"

#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace omniprof {
namespace {

using Table = std::array<Rgb, 256>;

Table make_table(ColorMap map) {
  Table table;
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  if (map == ColorMap::Grey) {
    for (int i = 0; i < 256; ++i) {
      const auto v = static_cast<std::uint8_t>(i);
      table[i] = {v, v, v};
    }
    return table;
  }
  int code = cv::COLORMAP_VIRIDIS;
  switch (map) {
    case ColorMap::Viridis:
      code = cv::COLORMAP_VIRIDIS;
      break;
    case ColorMap::Cividis:
      code = cv::COLORMAP_CIVIDIS;
      break;
    case ColorMap::Inferno:
      code = cv::COLORMAP_INFERNO;
      break;
    case ColorMap::Magma:
      code = cv::COLORMAP_MAGMA;
      break;
    case ColorMap::Plasma:
      code = cv::COLORMAP_PLASMA;
      break;
    case ColorMap::Turbo:
      code = cv::COLORMAP_TURBO;
      break;
    case ColorMap::Grey:
      break;
  }
  cv::Mat bgr;
  cv::applyColorMap(ramp, bgr, code);
  for (int i = 0; i < 256; ++i) {
    const auto px = bgr.at<cv::Vec3b>(0, i);
    table[i] = {px[2], px[1], px[0]};
  }
  return table;
}

const Table& table_for(ColorMap map) {
  // Built once per map on first use; the statics are thread-safe.
  static const std::array<Table, 7> tables = [] {
    std::array<Table, 7> t;
    for (int m = 0; m < 7; ++m) t[m] = make_table(static_cast<ColorMap>(m));
    return t;
  }();
  return tables[static_cast<int>(map)];
}

}  // namespace

Rgb color_at(ColorMap map, double t) {
  if (!(t > 0.0)) t = 0.0;  // also NaN
  if (t > 1.0) t = 1.0;
  return table_for(map)[static_cast<int>(std::lround(t * 255.0))];
}

}  // namespace omniprof
