// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/plot/design_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

std::string spec_text(const DesignSpec& s) {
  return fmt::format("M = {:g}, {} x {} px, {:g} µm pixels", s.magnification, s.width, s.height,
                     s.pixel_size * 1e6);
}

}  // namespace

RgbImage render_error_map(const DesignSweep& sweep, FigureStyle style) {
  const DesignSpec& s = sweep.spec;
  const Design& d = sweep.design;
  HeatMap m;
  if (style.title.empty()) {
    style.title = fmt::format("Max range error at d_MAX = {:g} m\n{}", s.max_range, spec_text(s));
  }
  m.figure = style;
  m.x.title = "mirror curvature a (1/m)";
  m.y.title = "baseline b (mm)";
  m.x_centres = sweep.curvature;
  m.y_centres.reserve(sweep.baseline.size());
  for (double b : sweep.baseline) m.y_centres.push_back(b * 1e3);
  m.values.reserve(sweep.max_range_error.size());
  for (double e : sweep.max_range_error) m.values.push_back(e * 1e3);
  // Errors span an order of magnitude; a log scale keeps the specification's
  // neighbourhood readable instead of spending the colours on the worst corner.
  m.scale = ColorScale::Log;
  m.color_bar_label = fmt::format("max range error at {:g} m (mm)", s.max_range);
  m.mask_color = {225, 225, 225};
  m.mask_label = "not visible: laser at d_MAX misses the mirror";
  ContourLine spec_line;
  spec_line.level = s.max_error * 1e3;
  spec_line.label = fmt::format("specification: {:g} mm", s.max_error * 1e3);
  m.contours.push_back(spec_line);
  PointMark design;
  design.x = d.curvature;
  design.y = d.baseline * 1e3;
  design.label = fmt::format("design: a = {:.2f} 1/m, b = {:.1f} mm", d.curvature, d.baseline * 1e3);
  m.marks.push_back(design);
  const bool any = std::any_of(m.values.begin(), m.values.end(), [](double v) { return std::isfinite(v); });
  if (!any) throw ConfigError("sweep", "the laser at d_MAX misses the mirror everywhere on the grid");
  return render_heat_map(m);
}

RgbImage render_angle_error(const DesignSweep& sweep, FigureStyle style) {
  const DesignSpec& s = sweep.spec;
  const Design& d = sweep.design;
  LinePlot p;
  if (style.title.empty()) {
    style.title = fmt::format("Angular error at d_MAX = {:g} m for a = {:.2f} 1/m, b = {:.1f} mm\n{}",
                              s.max_range, d.curvature, d.baseline * 1e3, spec_text(s));
  }
  p.figure = style;
  p.x.title = "ray angle theta (deg)";
  p.x.min = 0;
  p.x.max = 360;
  p.x.tick_step = 45;
  p.y.title = "angular error d_theta (deg)";
  PlotSeries curve;
  curve.x = sweep.theta_deg;
  curve.y = sweep.angle_error_deg;
  curve.label = "eq. 13, laser at the pixel's north-west corner";
  p.series.push_back(curve);
  double peak = 0;
  for (double v : sweep.angle_error_deg) peak = std::max(peak, std::abs(v));
  for (const double sign : {1.0, -1.0}) {
    PlotSeries bound;
    bound.x = {0.0, 360.0};
    bound.y = {sign * peak, sign * peak};
    bound.line = LineStyle::Dashed;
    bound.color = Rgb{213, 94, 0};
    bound.line_width = 1.5;
    if (sign > 0) bound.label = fmt::format("bound +/-{:.4f} deg", peak);
    p.series.push_back(bound);
  }
  p.legend = LegendPosition::Below;
  return render_line_plot(p);
}

DesignFigureFiles write_design_figures(const DesignSweep& sweep, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir.string() + ": " + ec.message());
  DesignFigureFiles files{dir / "error_map.png", dir / "angle_error.png"};
  write_png(files.error_map, render_error_map(sweep));
  write_png(files.angle_error, render_angle_error(sweep));
  return files;
}

}  // namespace omniprof
