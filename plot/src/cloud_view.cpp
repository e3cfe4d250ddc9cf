// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/plot/cloud_view.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "plot_canvas.hpp"

namespace omniprof {
namespace {

using namespace plot_detail;

void check(std::span<const Eigen::Vector3f> points, std::span<const float> values,
           const CloudViewOptions& o) {
  if (!values.empty() && values.size() != points.size()) {
    throw ConfigError("values", "holds " + std::to_string(values.size()) + " values for " +
                                    std::to_string(points.size()) + " points");
  }
  if (o.projection == CloudProjection::Perspective && !(o.fov_deg > 1 && o.fov_deg < 170)) {
    throw ConfigError("fov_deg", "must be between 1 and 170 degrees");
  }
  if (!std::isfinite(o.azimuth_deg) || !(std::abs(o.elevation_deg) <= 90)) {
    throw ConfigError("elevation_deg", "the view direction needs a finite azimuth and |elevation| <= 90");
  }
  if (!(o.up.norm() > 0) || !o.up.allFinite()) throw ConfigError("up", "must be a non-zero vector");
  if (!(o.point_radius_px > 0) || o.point_radius_px > 50)
    throw ConfigError("point_radius_px", "must be in (0, 50]");
}

// The value at fraction q of the sorted data (q in [0, 1]); reorders `v`.
float quantile(std::vector<float>& v, double q) {
  const auto k = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

struct Camera {
  Eigen::Vector3f eye, right, up, forward;
  bool perspective = true;
  // Image mapping after the fit: u = cu + s * x, v = cv - s * y.
  double s = 1, cu = 0, cv = 0;
  Eigen::Vector3f to_camera(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f q = p - eye;
    return {q.dot(right), q.dot(up), q.dot(forward)};
  }
  // Normalised image-plane coordinates before the fit.
  Eigen::Vector2d plane(const Eigen::Vector3f& c) const {
    return perspective ? Eigen::Vector2d(c.x() / c.z(), c.y() / c.z()) : Eigen::Vector2d(c.x(), c.y());
  }
};

double nice_length(double max_length) {
  const double mag = std::pow(10.0, std::floor(std::log10(max_length)));
  for (const double m : {5.0, 2.0, 1.0}) {
    if (m * mag <= max_length) return m * mag;
  }
  return mag;
}

std::string length_text(double metres) {
  if (metres >= 1) return fmt::format("{:g} m", metres);
  if (metres >= 0.01) return fmt::format("{:g} cm", metres * 100);
  return fmt::format("{:g} mm", metres * 1000);
}

}  // namespace

RgbImage render_cloud_view(std::span<const Eigen::Vector3f> points, std::span<const float> values,
                           const CloudViewOptions& o) {
  check(points, values, o);
  const Eigen::Vector3f up = o.up.normalized();
  const auto kept = [&](const Eigen::Vector3f& p) {
    return p.allFinite() && (!o.cut_above || p.dot(up) <= *o.cut_above);
  };

  // Robust bounds: the central 99.8% on each axis.
  Eigen::Vector3f lo, hi;
  std::size_t count = 0;
  {
    std::array<std::vector<float>, 3> axis;
    for (const auto& p : points) {
      if (!kept(p)) continue;
      for (int k = 0; k < 3; ++k) axis[k].push_back(p[k]);
    }
    count = axis[0].size();
    if (count == 0) throw ConfigError("points", "no finite point to show");
    for (int k = 0; k < 3; ++k) {
      lo[k] = quantile(axis[k], 0.001);
      hi[k] = quantile(axis[k], 0.999);
    }
  }
  const Eigen::Vector3f centre = (lo + hi) / 2;
  const float radius = std::max(0.5F * (hi - lo).norm(), 1e-3F);

  // View basis: azimuth from the horizontal axis closest to +X, around `up`.
  Eigen::Vector3f e1 = Eigen::Vector3f::UnitX() - up * up.x();
  if (e1.norm() < 1e-3F) e1 = Eigen::Vector3f::UnitY() - up * up.y();
  e1.normalize();
  const Eigen::Vector3f e2 = up.cross(e1);
  const double az = o.azimuth_deg * std::numbers::pi / 180, el = o.elevation_deg * std::numbers::pi / 180;
  const Eigen::Vector3f dir =
      (std::cos(el) * std::cos(az) * e1 + std::cos(el) * std::sin(az) * e2 + std::sin(el) * up)
          .cast<float>()
          .normalized();
  Camera cam;
  cam.perspective = o.projection == CloudProjection::Perspective;
  const double half_fov = o.fov_deg * std::numbers::pi / 360;
  const float distance = cam.perspective ? radius / static_cast<float>(std::sin(half_fov)) : 3 * radius;
  cam.eye = centre + dir * distance;
  cam.forward = -dir;
  // Horizontal, so that the picture stays level and a view straight down still turns with the azimuth.
  cam.right = (-std::sin(az) * e1 + std::cos(az) * e2).cast<float>().normalized();
  cam.up = cam.right.cross(cam.forward);

  const bool coloured = !values.empty();
  const int w = o.figure.width, h = o.figure.height;
  const Fonts fonts = fonts_for(o.figure);
  double vmin = 0, vmax = 1;
  if (coloured) {
    std::vector<float> finite;
    finite.reserve(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (std::isfinite(values[i]) && kept(points[i])) finite.push_back(values[i]);
    }
    if (!finite.empty()) {
      vmin = o.value_min.value_or(quantile(finite, 0.01));
      vmax = o.value_max.value_or(quantile(finite, 0.99));
    }
    if (!(vmax > vmin)) vmax = vmin + 1;
  }
  const int bar_w = std::max(14, w / 45);
  const int top = title_height(o.figure.title, fonts, w);
  const int right_margin =
      coloured ? fonts.pad * 3 + color_bar_extent(bar_w, false, vmin, vmax, o.value_label, fonts)
               : fonts.pad * 2;
  const int bottom = static_cast<int>(fonts.tick.px * 2.5) + fonts.pad * 3;
  const cv::Rect view(fonts.pad * 2, top, w - fonts.pad * 2 - right_margin, h - top - bottom);
  if (view.width < 40 || view.height < 40)
    throw ConfigError("figure", "too small for the view and its labels");

  // Fit the robust box's projection into the view.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, z0 = 1e300, z1 = -1e300;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                                 (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3f k = cam.to_camera(corner);
    const Eigen::Vector2d q = cam.plane(k);
    x0 = std::min(x0, q.x()), x1 = std::max(x1, q.x());
    y0 = std::min(y0, q.y()), y1 = std::max(y1, q.y());
    z0 = std::min(z0, static_cast<double>(k.z())), z1 = std::max(z1, static_cast<double>(k.z()));
  }
  cam.s = 0.95 * std::min(view.width / std::max(x1 - x0, 1e-9), view.height / std::max(y1 - y0, 1e-9));
  cam.cu = view.x + view.width / 2.0 - cam.s * (x0 + x1) / 2;
  cam.cv = view.y + view.height / 2.0 + cam.s * (y0 + y1) / 2;

  // Splat into a z-buffer.
  const Eigen::Vector3f bg(o.background.r, o.background.g, o.background.b);
  std::vector<float> depth(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  std::vector<Eigen::Vector3f> colour(depth.size(), bg);
  const int reach = static_cast<int>(std::ceil(o.point_radius_px));
  const double r2 = o.point_radius_px * o.point_radius_px;
  const double near = cam.perspective ? std::max(1e-3 * radius, 1e-6) : -1e300;
  const Eigen::Vector3f base(o.point_color.r, o.point_color.g, o.point_color.b);
  const double z_span = std::max(z1 - z0, 1e-9);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!kept(p)) continue;
    const Eigen::Vector3f k = cam.to_camera(p);
    if (k.z() <= near) continue;
    const Eigen::Vector2d q = cam.plane(k);
    const double u = cam.cu + cam.s * q.x(), v = cam.cv - cam.s * q.y();
    if (!(u > view.x - reach && u < view.x + view.width + reach && v > view.y - reach &&
          v < view.y + view.height + reach)) {
      continue;
    }
    Eigen::Vector3f c = base;
    if (coloured) {
      const float value = values[i];
      if (std::isfinite(value)) {
        const Rgb m = color_at(o.color_map, (value - vmin) / (vmax - vmin));
        c = {static_cast<float>(m.r), static_cast<float>(m.g), static_cast<float>(m.b)};
      } else {
        c = {150.0F, 150.0F, 150.0F};
      }
    }
    if (o.depth_shading) {
      // Colour-mapped values keep most of their colour; plain points get the full cue.
      const double t = std::clamp((k.z() - z0) / z_span, 0.0, 1.0);
      c *= static_cast<float>(1.0 - (coloured ? 0.25 : 0.4) * t);
    }
    const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
    for (int dy = -reach; dy <= reach; ++dy) {
      const int y = iv + dy;
      if (y < view.y || y >= view.y + view.height) continue;
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = iu + dx;
        if (x < view.x || x >= view.x + view.width) continue;
        const double ex = x - u, ey = y - v;
        if (ex * ex + ey * ey > r2 + 0.25) continue;
        const std::size_t at = static_cast<std::size_t>(y) * w + x;
        if (k.z() < depth[at]) {
          depth[at] = k.z();
          colour[at] = c;
        }
      }
    }
  }

  cv::Mat img(h, w, CV_8UC3, cv::Scalar(o.background.b, o.background.g, o.background.r));
  // Towards the light, over the viewer's left shoulder, in camera coordinates (x right, y up, z away).
  const Eigen::Vector3f light = Eigen::Vector3f(-0.45F, 0.6F, -0.65F).normalized();
  const auto depth_at = [&](int x, int y) {
    if (x < view.x || y < view.y || x >= view.x + view.width || y >= view.y + view.height) {
      return std::numeric_limits<float>::infinity();
    }
    return depth[static_cast<std::size_t>(y) * w + x];
  };
  const int g = std::max(2, reach + 1);  // gradient baseline: wider than a splat
  for (int y = view.y; y < view.y + view.height; ++y) {
    auto* row = img.ptr<cv::Vec3b>(y);
    for (int x = view.x; x < view.x + view.width; ++x) {
      const float z = depth[static_cast<std::size_t>(y) * w + x];
      if (!std::isfinite(z)) continue;
      float f = 1.0F;
      if (o.surface_shading) {
        // Surface normal from the depth buffer's slope (metres of depth per metre across).
        const float zl = depth_at(x - g, y), zr = depth_at(x + g, y), zu = depth_at(x, y - g),
                    zd = depth_at(x, y + g);
        const float m_per_px = static_cast<float>(cam.perspective ? z / cam.s : 1.0 / cam.s);
        const float across = 2.0F * static_cast<float>(g) * m_per_px;
        const auto slope = [&](float a, float b) {  // a depth jump is an edge, not a slope
          return std::isfinite(a) && std::isfinite(b) && std::abs(a - b) < 4.0F * across ? (b - a) / across
                                                                                         : 0.0F;
        };
        // Normal towards the viewer of the surface z(x, y): (dz/dx, dz/dy, -1).
        const Eigen::Vector3f n = Eigen::Vector3f(slope(zl, zr), slope(zd, zu), -1.0F).normalized();
        const float lambert = std::max(0.0F, n.dot(light));
        f *= coloured ? 0.7F + 0.3F * lambert : 0.35F + 0.65F * lambert;
      }
      if (o.edge_shading) {
        // Eye-dome style: a pixel behind its neighbours sits on a depth edge.
        const float lz = std::log(z);
        float e = 0;
        for (const auto& [ox, oy] : {std::pair{2, 0}, std::pair{-2, 0}, std::pair{0, 2}, std::pair{0, -2}}) {
          const float nz = depth_at(x + ox, y + oy);
          if (std::isfinite(nz)) e += std::max(0.0F, lz - std::log(nz));
        }
        f *= std::exp(-60.0F * e);
      }
      const Eigen::Vector3f c = colour[static_cast<std::size_t>(y) * w + x] * f;
      row[x] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(c.z()), cv::saturate_cast<std::uint8_t>(c.y()),
                         cv::saturate_cast<std::uint8_t>(c.x()));
    }
  }

  // Decoration: title, colour bar, scale bar, axis triad, point count.
  const cv::Scalar ink = (o.background.r + o.background.g + o.background.b) > 382 ? cv::Scalar(0, 0, 0)
                                                                                  : cv::Scalar(255, 255, 255);
  draw_title(img, o.figure.title, fonts);
  if (coloured) {
    const cv::Rect bar(view.x + view.width + fonts.pad * 3, view.y + view.height / 8, bar_w,
                       view.height * 3 / 4);
    draw_color_bar(img, bar, o.color_map, false, vmin, vmax, o.value_label, fonts);
  }
  const double px_per_m = cam.perspective ? cam.s / distance : cam.s;
  const double bar_m = nice_length(view.width * 0.25 / px_per_m);
  const int bar_px = static_cast<int>(std::lround(bar_m * px_per_m));
  const int base_y = h - fonts.pad * 2 - static_cast<int>(fonts.tick.px * 0.4);
  const int x_left = view.x + fonts.pad;
  cv::rectangle(img, cv::Rect(x_left, base_y - 4, bar_px, 5), ink, cv::FILLED);
  cv::line(img, {x_left, base_y - 10}, {x_left, base_y}, ink, 2);
  cv::line(img, {x_left + bar_px, base_y - 10}, {x_left + bar_px, base_y}, ink, 2);
  // The scale text and the point count share the bottom line; drop detail when it is narrow.
  const int text_x = x_left + bar_px + fonts.pad * 2;
  const int count_right = view.x + view.width - 90;
  const std::string count_text = fmt::format("{} points", count);
  std::string scale_text = length_text(bar_m) + (cam.perspective ? " (at the centre of the view)" : "");
  const auto fits = [&](const std::string& a, const std::string& b) {
    return text_x + text_size(a, fonts.tick).width + fonts.pad * 2 <=
           count_right - text_size(b, fonts.tick).width;
  };
  if (!fits(scale_text, count_text)) scale_text = length_text(bar_m);
  put_text(img, scale_text, {text_x, base_y - 2}, fonts.tick, ink, HAlign::Left, VAlign::Middle);
  if (fits(scale_text, count_text)) {
    put_text(img, count_text, {count_right, base_y - 2}, fonts.tick, ink, HAlign::Right, VAlign::Middle);
  }
  const cv::Point2d origin(view.x + view.width - 45, base_y - 25);
  const double arm = std::min(35.0, fonts.tick.px * 2.2);
  const std::array<cv::Scalar, 3> axis_colour{cv::Scalar(40, 40, 220), cv::Scalar(40, 160, 40),
                                              cv::Scalar(220, 90, 30)};
  const std::array<const char*, 3> axis_name{"X", "Y", "Z"};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3f a = Eigen::Vector3f::Unit(k);
    const cv::Point2d tip = origin + cv::Point2d(a.dot(cam.right), -a.dot(cam.up)) * arm;
    cv::arrowedLine(img, origin, tip, axis_colour[k], 2, cv::LINE_AA, 0, 0.25);
    const cv::Point2d label = origin + (tip - origin) * 1.35;
    put_text(img, axis_name[k], {static_cast<int>(label.x), static_cast<int>(label.y)}, fonts.tick,
             axis_colour[k], HAlign::Center, VAlign::Middle);
  }
  return to_rgb_image(img);
}

}  // namespace omniprof
