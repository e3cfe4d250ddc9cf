// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "omniprof/core/errors.hpp"
#include "omniprof/plot/plot.hpp"
#include "plot_canvas.hpp"

namespace omniprof {
namespace {

using namespace plot_detail;

// Okabe-Ito: distinguishable with the common colour-vision deficiencies.
constexpr Rgb kCycle[] = {{0, 114, 178}, {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
                          {230, 159, 0}, {86, 180, 233}, {0, 0, 0},     {240, 228, 66}};

void check(const LinePlot& plot) {
  if (plot.series.empty()) throw ConfigError("series", "a line plot needs at least one series");
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& s = plot.series[i];
    const std::string key = "series[" + std::to_string(i) + "]";
    if (s.x.size() != s.y.size()) throw ConfigError(key, "x and y have different lengths");
    if (!s.y_error.empty() && s.y_error.size() != s.y.size()) {
      throw ConfigError(key, "y_error must be empty or as long as y");
    }
    if (!(s.line_width > 0) || !(s.marker_size >= 0))
      throw ConfigError(key, "line and marker sizes must be positive");
  }
}

}  // namespace

RgbImage render_line_plot(const LinePlot& plot) {
  check(plot);
  const auto inf = std::numeric_limits<double>::infinity();
  double x_lo = inf, x_hi = -inf, y_lo = inf, y_hi = -inf;
  for (const auto& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double e = s.y_error.empty() || !std::isfinite(s.y_error[i]) ? 0.0 : std::abs(s.y_error[i]);
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i] - e);
      y_hi = std::max(y_hi, s.y[i] + e);
    }
  }
  double xl = 0, xh = 0, yl = 0, yh = 0;
  resolve_range(plot.x, x_lo, x_hi, "x", xl, xh);
  resolve_range(plot.y, y_lo, y_hi, "y", yl, yh);
  const Fonts fonts = fonts_for(plot.figure);
  const Ticks xt = linear_ticks(xl, xh, plot.x.tick_step.value_or(0));
  const Ticks yt = linear_ticks(yl, yh, plot.y.tick_step.value_or(0));

  std::vector<LegendEntry> legend;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& s = plot.series[i];
    if (s.label.empty()) continue;
    LegendEntry e;
    e.label = s.label;
    e.color = bgr(s.color.value_or(kCycle[i % std::size(kCycle)]));
    e.width = s.line_width;
    e.line = s.line;
    e.marker = s.marker;
    e.marker_size = s.marker_size;
    legend.push_back(e);
  }

  const int w = plot.figure.width, h = plot.figure.height;
  const int top = title_height(plot.figure.title, fonts, w);
  const int left = left_margin(yt, plot.y.title, fonts);
  int bottom = bottom_margin(plot.x.title, fonts);
  const bool below = plot.legend == LegendPosition::Below && !legend.empty();
  if (below) bottom += legend_size(legend, fonts, legend_row_fits(legend, fonts, w)).height + fonts.pad;
  const int right =
      fonts.pad * 3 + (xt.labels.empty() ? 0 : text_size(xt.labels.back(), fonts.tick).width / 2);
  const cv::Rect area(left, top, w - left - right, h - top - bottom);
  if (area.width < 20 || area.height < 20) throw ConfigError("figure", "too small for its labels");

  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_title(img, plot.figure.title, fonts);
  const ScaleMap xs{xl, xh, static_cast<double>(area.x), static_cast<double>(area.x + area.width - 1)};
  const ScaleMap ys{yl, yh, static_cast<double>(area.y + area.height - 1), static_cast<double>(area.y)};
  draw_axes(img, area, xs, ys, xt, yt, plot.x.title, plot.y.title, plot.grid, fonts);

  // Data goes into the plot's own window, which clips it to the axes.
  cv::Mat roi = img(area);
  const cv::Point2d off(area.x, area.y);
  for (std::size_t si = 0; si < plot.series.size(); ++si) {
    const auto& s = plot.series[si];
    const cv::Scalar color = bgr(s.color.value_or(kCycle[si % std::size(kCycle)]));
    std::vector<cv::Point2d> run;
    const auto flush = [&] {
      draw_polyline(roi, run, color, s.line_width, s.line);
      run.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      run.push_back(cv::Point2d(xs(s.x[i]), ys(s.y[i])) - off);
    }
    flush();
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const cv::Point2d p = cv::Point2d(xs(s.x[i]), ys(s.y[i])) - off;
      if (!s.y_error.empty() && std::isfinite(s.y_error[i])) {
        const double e = std::abs(s.y_error[i]);
        const double y0 = ys(s.y[i] - e) - off.y, y1 = ys(s.y[i] + e) - off.y;
        const double cap = std::max(4.0, s.marker_size);
        draw_line(roi, {p.x, y0}, {p.x, y1}, color, std::max(1.0, s.line_width * 0.75));
        draw_line(roi, {p.x - cap, y0}, {p.x + cap, y0}, color, std::max(1.0, s.line_width * 0.75));
        draw_line(roi, {p.x - cap, y1}, {p.x + cap, y1}, color, std::max(1.0, s.line_width * 0.75));
      }
      draw_marker(roi, p, s.marker, s.marker_size, color, s.line_width);
    }
  }
  cv::rectangle(img, area, cv::Scalar(0, 0, 0), 1);
  draw_legend(img, legend, area, plot.legend, {w / 2, h - bottom + bottom_margin(plot.x.title, fonts)},
              fonts);
  return to_rgb_image(img);
}

}  // namespace omniprof
