// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A picture of a point cloud a person can look at (for example the corridor scan's
// corridor.png): an auto-fitted perspective or orthographic view, z-buffered point
// splats shaded by depth or coloured by a per-point value, a title, a colour bar,
// a scale bar and an axis triad.
#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>

#include "omniprof/io/color_map.hpp"
#include "omniprof/io/rgb_image.hpp"
#include "omniprof/plot/plot.hpp"

namespace omniprof {

enum class CloudProjection { Perspective, Orthographic };

struct CloudViewOptions {
  FigureStyle figure{1200, 800, 1.0, ""};
  CloudProjection projection = CloudProjection::Perspective;
  /// Camera direction seen from the cloud's centre: azimuth around `up` from +X
  /// towards +Y, elevation above the plane normal to `up`, in degrees.
  double azimuth_deg = -60;
  double elevation_deg = 35;
  double fov_deg = 45;  ///< perspective only, the wider image side
  Eigen::Vector3f up{0.0F, 0.0F, 1.0F};
  /// Drops points higher than this along `up` (metres), e.g. a ceiling that hides a corridor's floor.
  std::optional<double> cut_above;
  double point_radius_px = 1.6;
  bool depth_shading = true;       ///< nearer is brighter
  bool surface_shading = true;     ///< lit by normals estimated from the depth buffer
  bool edge_shading = true;        ///< darkens depth edges so that shapes read
  Rgb point_color{120, 160, 230};  ///< without values
  ColorMap color_map = ColorMap::Viridis;
  std::string value_label;          ///< colour bar label (with unit) when values are given
  std::optional<double> value_min;  ///< default: the values' 1st percentile
  std::optional<double> value_max;  ///< default: the values' 99th percentile
  Rgb background{255, 255, 255};
};

/// `values` is empty or one scalar per point (NaN values are drawn grey). Non-finite
/// points are skipped; the camera frames the central 99.8% of the points on each axis
/// so that a few outliers do not shrink the view. Throws ConfigError for a size
/// mismatch, no finite point or bad options.
RgbImage render_cloud_view(std::span<const Eigen::Vector3f> points, std::span<const float> values,
                           const CloudViewOptions& options = {});

}  // namespace omniprof
