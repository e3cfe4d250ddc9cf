// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Small, dependency-light figures: line plots and heat maps rendered to an
// RgbImage (write it with write_png). Labels are UTF-8 ("µm", "ρ", "φ"), drawn in
// DejaVu Sans (docs/plotting.md); IoError when the font is not installed.
#include <optional>
#include <string>
#include <vector>

#include "omniprof/io/color_map.hpp"
#include "omniprof/io/rgb_image.hpp"

namespace omniprof {

struct FigureStyle {
  int width = 1100;         ///< pixels
  int height = 780;         ///< pixels
  double font_scale = 1.0;  ///< multiplies every text size
  std::string title;        ///< wrapped to the width; '\n' starts a new line
};

struct PlotAxis {
  std::string title;          ///< with its unit, e.g. "baseline b (mm)"
  std::optional<double> min;  ///< default: from the data, widened to nice ticks
  std::optional<double> max;
  std::optional<double> tick_step;  ///< default: 1, 2 or 5 times a power of ten
};

enum class Marker { None, Circle, Square, Diamond, Cross, Plus };
enum class LineStyle { Solid, Dashed, None };
enum class LegendPosition { TopRight, TopLeft, BottomRight, BottomLeft, Below, Hidden };

struct PlotSeries {
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> y_error;  ///< empty, or one half-length of an error bar per point
  std::string label;            ///< legend entry; empty keeps it out of the legend
  std::optional<Rgb> color;     ///< default: the next colour of a colour-blind-safe cycle
  LineStyle line = LineStyle::Solid;
  double line_width = 2.0;  ///< pixels
  Marker marker = Marker::None;
  double marker_size = 7.0;  ///< pixels, half width
};

struct LinePlot {
  FigureStyle figure;
  PlotAxis x;
  PlotAxis y;
  std::vector<PlotSeries> series;
  bool grid = true;
  LegendPosition legend = LegendPosition::TopRight;
};

/// Non-finite samples break a line. Throws ConfigError for empty plots, x/y (or
/// y_error) of different lengths, or an axis with no finite range.
RgbImage render_line_plot(const LinePlot& plot);

enum class ColorScale { Linear, Log };

struct ContourLine {
  double level = 0;
  std::string label;  ///< legend entry
  Rgb color{255, 255, 255};
  double line_width = 3.0;  ///< pixels, drawn over a dark casing
};

struct PointMark {
  double x = 0;
  double y = 0;
  std::string label;  ///< legend entry
  Marker marker = Marker::Plus;
  Rgb color{220, 20, 60};
  double size = 11.0;  ///< pixels, half width
};

struct HeatMap {
  FigureStyle figure;
  PlotAxis x;  ///< min/max default to the grid's first and last centres
  PlotAxis y;
  std::vector<double> x_centres;  ///< nx cell centres, strictly increasing, evenly spaced
  std::vector<double> y_centres;  ///< ny cell centres, strictly increasing, evenly spaced
  std::vector<double> values;     ///< ny rows of nx; NaN = masked
  ColorMap color_map = ColorMap::Viridis;
  ColorScale scale = ColorScale::Linear;
  std::optional<double> value_min;  ///< default: finite data min (values below are clamped)
  std::optional<double> value_max;
  std::string color_bar_label;  ///< with its unit
  Rgb mask_color{255, 255, 255};
  std::string mask_label;  ///< legend entry for masked cells; empty: none
  std::vector<ContourLine> contours;
  std::vector<PointMark> marks;
  LegendPosition legend = LegendPosition::Below;
};

/// Throws ConfigError for a grid whose sizes disagree, axes that are not increasing,
/// all-masked data without value_min/value_max, or Log scale with values <= 0.
RgbImage render_heat_map(const HeatMap& map);

/// Evenly spaced "nice" values (1, 2 or 5 times a power of ten apart) covering
/// [lo, hi], about `target` of them, all within [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// The tick step nice_ticks uses.
double nice_step(double lo, double hi, int target = 6);

}  // namespace omniprof
