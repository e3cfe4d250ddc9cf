// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "omniprof/core/errors.hpp"
#include "omniprof/plot/plot.hpp"
#include "plot_canvas.hpp"

namespace omniprof {
namespace {

using namespace plot_detail;

void check_centres(const std::vector<double>& c, const char* key) {
  if (c.size() < 2) throw ConfigError(key, "needs at least two cell centres");
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i])) throw ConfigError(key, "cell centres must be finite");
    if (i > 0 && !(c[i] > c[i - 1])) throw ConfigError(key, "cell centres must be strictly increasing");
  }
}

// Cell boundaries halfway between centres; the outer cells are as wide as their neighbours.
std::vector<double> cell_edges(const std::vector<double>& c) {
  std::vector<double> e(c.size() + 1);
  for (std::size_t i = 1; i < c.size(); ++i) e[i] = (c[i - 1] + c[i]) / 2;
  e.front() = c.front() - (c[1] - c[0]) / 2;
  e.back() = c.back() + (c.back() - c[c.size() - 2]) / 2;
  return e;
}

// The cell holding v, or -1 outside the grid.
int cell_of(const std::vector<double>& edges, double v) {
  if (!(v >= edges.front()) || !(v <= edges.back())) return -1;
  const auto it = std::upper_bound(edges.begin(), edges.end(), v);
  const auto i = static_cast<int>(it - edges.begin()) - 1;
  return std::min(i, static_cast<int>(edges.size()) - 2);
}

struct Segment {
  cv::Point2d a, b;
};

// Marching squares over the cell centres; cells with a masked corner have no contour.
std::vector<Segment> contour_segments(const HeatMap& m, double level) {
  const std::size_t nx = m.x_centres.size(), ny = m.y_centres.size();
  std::vector<Segment> out;
  const auto v = [&](std::size_t ix, std::size_t iy) { return m.values[iy * nx + ix]; };
  for (std::size_t iy = 0; iy + 1 < ny; ++iy) {
    for (std::size_t ix = 0; ix + 1 < nx; ++ix) {
      const std::array<double, 4> c{v(ix, iy), v(ix + 1, iy), v(ix + 1, iy + 1), v(ix, iy + 1)};
      if (!std::all_of(c.begin(), c.end(), [](double x) { return std::isfinite(x); })) continue;
      int idx = 0;
      for (int k = 0; k < 4; ++k) idx |= (c[k] >= level ? 1 : 0) << k;
      if (idx == 0 || idx == 15) continue;
      const double x0 = m.x_centres[ix], x1 = m.x_centres[ix + 1];
      const double y0 = m.y_centres[iy], y1 = m.y_centres[iy + 1];
      const std::array<cv::Point2d, 4> corner{cv::Point2d(x0, y0), cv::Point2d(x1, y0), cv::Point2d(x1, y1),
                                              cv::Point2d(x0, y1)};
      // Edge k joins corner k and corner k+1.
      const auto edge = [&](int k) {
        const int j = (k + 1) % 4;
        const double t = (level - c[k]) / (c[j] - c[k]);
        return corner[k] + (corner[j] - corner[k]) * t;
      };
      const auto add = [&](int e0, int e1) { out.push_back({edge(e0), edge(e1)}); };
      const bool centre_above = (c[0] + c[1] + c[2] + c[3]) / 4 >= level;
      switch (idx) {
        case 1:
        case 14:
          add(3, 0);
          break;
        case 2:
        case 13:
          add(0, 1);
          break;
        case 3:
        case 12:
          add(3, 1);
          break;
        case 4:
        case 11:
          add(1, 2);
          break;
        case 6:
        case 9:
          add(0, 2);
          break;
        case 7:
        case 8:
          add(2, 3);
          break;
        case 5:
          if (centre_above) {
            add(0, 1);
            add(2, 3);
          } else {
            add(3, 0);
            add(1, 2);
          }
          break;
        case 10:
          if (centre_above) {
            add(3, 0);
            add(1, 2);
          } else {
            add(0, 1);
            add(2, 3);
          }
          break;
        default:
          break;
      }
    }
  }
  return out;
}

// The colour range of the values, and whether any cell is masked.
struct ValueRange {
  double min = 0;
  double max = 0;
  bool log = false;
  bool masked = false;
};

void check_grid(const HeatMap& m) {
  check_centres(m.x_centres, "x_centres");
  check_centres(m.y_centres, "y_centres");
  const std::size_t nx = m.x_centres.size(), ny = m.y_centres.size();
  if (m.values.size() != nx * ny) {
    throw ConfigError("values", "holds " + std::to_string(m.values.size()) + " values, the grid has " +
                                    std::to_string(nx) + " x " + std::to_string(ny));
  }
}

ValueRange value_range(const HeatMap& m) {
  const auto inf = std::numeric_limits<double>::infinity();
  double lo = inf, hi = -inf;
  ValueRange r;
  r.log = m.scale == ColorScale::Log;
  for (double v : m.values) {
    if (!std::isfinite(v)) {
      r.masked = true;
      continue;
    }
    if (r.log && !(v > 0)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  r.min = m.value_min.value_or(lo);
  r.max = m.value_max.value_or(hi);
  if (!std::isfinite(r.min) || !std::isfinite(r.max)) {
    throw ConfigError("values", "every cell is masked and no value_min/value_max is given");
  }
  if (!(r.max > r.min)) throw ConfigError("value_max", "the colour range is empty");
  if (r.log && !(r.min > 0)) throw ConfigError("value_min", "a log colour scale needs positive values");
  return r;
}

std::vector<LegendEntry> heat_map_legend(const HeatMap& m, bool masked) {
  std::vector<LegendEntry> legend;
  if (masked && !m.mask_label.empty()) {
    LegendEntry e;
    e.kind = LegendEntry::Kind::Patch;
    e.label = m.mask_label;
    e.color = bgr(m.mask_color);
    legend.push_back(e);
  }
  for (const auto& c : m.contours) {
    if (c.label.empty()) continue;
    LegendEntry e;
    e.label = c.label;
    e.color = bgr(c.color);
    e.width = c.line_width;
    e.casing = true;
    legend.push_back(e);
  }
  for (const auto& p : m.marks) {
    if (p.label.empty()) continue;
    LegendEntry e;
    e.kind = LegendEntry::Kind::Marker;
    e.label = p.label;
    e.color = bgr(p.color);
    e.marker = p.marker;
    e.marker_size = p.size;
    e.width = 3;
    legend.push_back(e);
  }
  return legend;
}

// Cell colours once, then one lookup per pixel of the plot area.
void paint_cells(cv::Mat& img, const cv::Rect& area, const HeatMap& m, const ValueRange& range,
                 const std::vector<double>& xe, const std::vector<double>& ye, const ScaleMap& xs,
                 const ScaleMap& ys) {
  const std::size_t nx = m.x_centres.size();
  std::vector<cv::Vec3b> cell(m.values.size());
  const cv::Vec3b mask(m.mask_color.b, m.mask_color.g, m.mask_color.r);
  const ScaleMap unit{range.min, range.max, 0.0, 1.0, range.log};
  for (std::size_t i = 0; i < m.values.size(); ++i) {
    const double v = m.values[i];
    if (!std::isfinite(v)) {
      cell[i] = mask;
      continue;
    }
    const Rgb c = color_at(m.color_map, v > 0 || !range.log ? unit(v) : 0.0);
    cell[i] = {c.b, c.g, c.r};
  }
  std::vector<int> col(area.width), row(area.height);
  for (int x = 0; x < area.width; ++x) col[x] = cell_of(xe, xs.inverse(area.x + x + 0.5));
  for (int y = 0; y < area.height; ++y) row[y] = cell_of(ye, ys.inverse(area.y + y + 0.5));
  for (int y = 0; y < area.height; ++y) {
    auto* out = img.ptr<cv::Vec3b>(area.y + y) + area.x;
    for (int x = 0; x < area.width; ++x) {
      if (row[y] >= 0 && col[x] >= 0) out[x] = cell[static_cast<std::size_t>(row[y]) * nx + col[x]];
    }
  }
}

// Contour lines and marks over the cells, clipped to the plot area.
void draw_contours_and_marks(cv::Mat& img, const cv::Rect& area, const HeatMap& m, const ScaleMap& xs,
                             const ScaleMap& ys) {
  cv::Mat roi = img(area);
  const cv::Point2d off(area.x, area.y);
  const auto to_px = [&](cv::Point2d p) { return cv::Point2d(xs(p.x), ys(p.y)) - off; };
  for (const auto& c : m.contours) {
    const auto segments = contour_segments(m, c.level);
    // A dark casing keeps a light line visible over light colours.
    for (const auto& s : segments)
      draw_line(roi, to_px(s.a), to_px(s.b), cv::Scalar(40, 40, 40), c.line_width + 2);
    for (const auto& s : segments) draw_line(roi, to_px(s.a), to_px(s.b), bgr(c.color), c.line_width);
  }
  for (const auto& p : m.marks) {
    const cv::Point2d at = to_px({p.x, p.y});
    draw_marker(roi, at, p.marker, p.size + 2, cv::Scalar(255, 255, 255), 6);
    draw_marker(roi, at, p.marker, p.size, bgr(p.color), 3);
  }
}

}  // namespace

RgbImage render_heat_map(const HeatMap& m) {
  check_grid(m);
  const ValueRange range = value_range(m);
  const auto xe = cell_edges(m.x_centres), ye = cell_edges(m.y_centres);
  PlotAxis xa = m.x, ya = m.y;
  xa.min = m.x.min.value_or(xe.front());
  xa.max = m.x.max.value_or(xe.back());
  ya.min = m.y.min.value_or(ye.front());
  ya.max = m.y.max.value_or(ye.back());
  double xl = 0, xh = 0, yl = 0, yh = 0;
  resolve_range(xa, xe.front(), xe.back(), "x", xl, xh);
  resolve_range(ya, ye.front(), ye.back(), "y", yl, yh);

  const Fonts fonts = fonts_for(m.figure);
  const Ticks xt = linear_ticks(xl, xh, m.x.tick_step.value_or(0));
  const Ticks yt = linear_ticks(yl, yh, m.y.tick_step.value_or(0));
  const std::vector<LegendEntry> legend = heat_map_legend(m, range.masked);

  const int w = m.figure.width, h = m.figure.height;
  const int bar_w = std::max(14, w / 40);
  const int top = title_height(m.figure.title, fonts, w);
  const int left = left_margin(yt, m.y.title, fonts);
  int bottom = bottom_margin(m.x.title, fonts);
  const bool below = m.legend == LegendPosition::Below && !legend.empty();
  if (below) bottom += legend_size(legend, fonts, legend_row_fits(legend, fonts, w)).height + fonts.pad;
  const int bar_gap = fonts.pad * 3;
  const int right = bar_gap +
                    color_bar_extent(bar_w, range.log, range.min, range.max, m.color_bar_label, fonts) +
                    fonts.pad;
  const cv::Rect area(left, top, w - left - right, h - top - bottom);
  if (area.width < 20 || area.height < 20) throw ConfigError("figure", "too small for its labels");

  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_title(img, m.figure.title, fonts);
  const ScaleMap xs{xl, xh, static_cast<double>(area.x), static_cast<double>(area.x + area.width)};
  const ScaleMap ys{yl, yh, static_cast<double>(area.y + area.height), static_cast<double>(area.y)};
  paint_cells(img, area, m, range, xe, ye, xs, ys);
  draw_contours_and_marks(img, area, m, xs, ys);
  draw_axes(img, area, xs, ys, xt, yt, m.x.title, m.y.title, false, fonts);
  const cv::Rect bar(area.x + area.width + bar_gap, area.y, bar_w, area.height);
  draw_color_bar(img, bar, m.color_map, range.log, range.min, range.max, m.color_bar_label, fonts);
  draw_legend(img, legend, area, m.legend, {w / 2, area.y + area.height + bottom_margin(m.x.title, fonts)},
              fonts);
  return to_rgb_image(img);
}

}  // namespace omniprof
