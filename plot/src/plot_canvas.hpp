// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Drawing helpers shared by the figure and point-cloud renderers (internal to the SDK).
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "omniprof/plot/plot.hpp"

namespace omniprof::plot_detail {

inline cv::Scalar bgr(Rgb c) {
  return {static_cast<double>(c.b), static_cast<double>(c.g), static_cast<double>(c.r)};
}
RgbImage to_rgb_image(const cv::Mat& bgr_image);

/// A text size: cap height in pixels and stroke thickness.
struct TextStyle {
  double px = 16;
  int thickness = 1;
};

/// The text sizes of one figure, scaled with its size and font_scale.
struct Fonts {
  TextStyle tick, label, title, legend;
  int pad = 8;  ///< pixels between elements
};
Fonts fonts_for(const FigureStyle& style);

enum class HAlign { Left, Center, Right };
enum class VAlign { Top, Middle, Bottom };

cv::Size text_size(const std::string& text, const TextStyle& style);
void put_text(cv::Mat& img, const std::string& text, cv::Point anchor, const TextStyle& style,
              const cv::Scalar& color, HAlign h = HAlign::Left, VAlign v = VAlign::Top);
/// Text turned 90 degrees counter-clockwise (reads bottom to top), centred on `centre`.
void put_text_vertical(cv::Mat& img, const std::string& text, cv::Point centre, const TextStyle& style,
                       const cv::Scalar& color);

/// Sub-pixel anti-aliased drawing.
void draw_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& color, double width);
void draw_polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& color, double width,
                   LineStyle style);
void draw_marker(cv::Mat& img, cv::Point2d at, Marker marker, double size, const cv::Scalar& color,
                 double width);

/// Maps data values onto a pixel interval (p0 at lo, p1 at hi; p1 < p0 for a y axis).
struct ScaleMap {
  double lo = 0, hi = 1, p0 = 0, p1 = 1;
  bool log = false;
  double operator()(double v) const;
  double inverse(double p) const;
};

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
  int max_label_width(const TextStyle& style) const;
};
/// Ticks of a linear axis over [lo, hi]; `step` 0 picks a nice one.
Ticks linear_ticks(double lo, double hi, double step, int target = 6);
/// 1, 2, 5 times powers of ten inside [lo, hi] (only powers when there are many).
Ticks log_ticks(double lo, double hi);
std::string format_tick(double value, double step);

/// The data range of an axis: the given min/max or the data's, widened to the
/// nice ticks around it when not given. Throws ConfigError naming `key`.
void resolve_range(const PlotAxis& axis, double data_lo, double data_hi, const char* key, double& lo,
                   double& hi);

/// Frame, grid, ticks and axis titles around the plot rectangle.
void draw_axes(cv::Mat& img, const cv::Rect& plot, const ScaleMap& xs, const ScaleMap& ys, const Ticks& xt,
               const Ticks& yt, const std::string& x_title, const std::string& y_title, bool grid,
               const Fonts& fonts);
/// Space the axis decoration needs outside the plot rectangle.
int left_margin(const Ticks& yt, const std::string& y_title, const Fonts& fonts);
int bottom_margin(const std::string& x_title, const Fonts& fonts);
/// The title's height, wrapped at spaces onto as many lines as the figure width needs.
int title_height(const std::string& title, const Fonts& fonts, int figure_width);
void draw_title(cv::Mat& img, const std::string& title, const Fonts& fonts);
/// Splits at '\n', then at spaces into lines no wider than max_width (a long word stays whole).
std::vector<std::string> wrap_text(const std::string& text, const TextStyle& style, int max_width);

struct LegendEntry {
  enum class Kind { Line, Patch, Marker } kind = Kind::Line;
  std::string label;
  cv::Scalar color;
  double width = 2;
  LineStyle line = LineStyle::Solid;
  Marker marker = Marker::None;
  double marker_size = 6;
  bool casing = false;  ///< dark outline under the line, as drawn over a heat map
};
/// Size of the legend box; `row` lays the entries out side by side.
cv::Size legend_size(const std::vector<LegendEntry>& entries, const Fonts& fonts, bool row);
/// Below the plot the entries go side by side when they fit the figure's width, else stacked.
bool legend_row_fits(const std::vector<LegendEntry>& entries, const Fonts& fonts, int figure_width);
/// Draws inside a corner of `plot`, or (Below) centred horizontally on `below`, top at its y.
void draw_legend(cv::Mat& img, const std::vector<LegendEntry>& entries, const cv::Rect& plot,
                 LegendPosition position, cv::Point below, const Fonts& fonts);

/// Vertical colour bar in `bar`, ticks and the label to its right.
void draw_color_bar(cv::Mat& img, const cv::Rect& bar, ColorMap map, bool log, double vmin, double vmax,
                    const std::string& label, const Fonts& fonts);
/// Width the bar and its ticks and label need, bar included.
int color_bar_extent(int bar_width, bool log, double vmin, double vmax, const std::string& label,
                     const Fonts& fonts);

}  // namespace omniprof::plot_detail
