// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The two ends of each laser segment on a flat target of known width (the board,
// the laths), located with subpixel precision (paper Section 3.2, Figures 9-11).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "omniprof/core/frame.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

enum class EdgeMethod : std::uint8_t {
  /// Along the line's own curve in the polar image: per-direction centre-of-mass
  /// radii fitted by a cubic r(phi), and each end where the intensity integrated
  /// across the line falls to half its plateau (docs/calibration.md).
  PolarProfile,
  /// The paper's: the ellipse with the region's second moments; the ends of its major axis.
  RegionEllipse,
};

/// Region of interest in pixels, [u0, u1) x [v0, v1); an empty one means the whole image.
struct PixelRect {
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  bool empty() const { return u1 <= u0 || v1 <= v0; }
};

struct EdgeSettings {
  EdgeMethod method = EdgeMethod::PolarProfile;
  double threshold = 20;        ///< grey levels above which a pixel is laser light
  PixelRect roi;                ///< crop away secondary reflections; default: whole image
  int dilation = 2;             ///< pixels: joins a line broken by speckle before region growing
  double min_length = 25;       ///< pixels along the line: shorter regions are not target segments
  double max_width = 20;        ///< pixels across (area / length): wider regions are not a laser line
  double step = 0.25;           ///< pixels along the line between profile samples
  double half_width = 5;        ///< pixels either side of the line summed across it
  double fan_margin_deg = 0.3;  ///< an end this close to the fan's limit may be cut by the fan
  int border_margin = 4;        ///< pixels: an end this close to the ROI, image or r_min/r_max may be cut off
};

struct SegmentEnds {
  Eigen::Vector2d ends[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  ///< (u, v), pixels
  double sigma[2] = {0, 0};  ///< 1-sigma position uncertainty of each end, pixels
  double phi[2] = {0, 0};    ///< ray angle of each end, radians
  double plateau = 0;        ///< intensity integrated across the line, mid-segment
  double length_px = 0;      ///< along the line, pixels
};

struct TargetFrameResult {
  std::vector<SegmentEnds> segments;  ///< complete segments, in order of angle
  std::vector<std::string> rejected;  ///< why other lit regions were not used
  /// Empty when `segments` is not; otherwise what is wrong with the frame.
  std::string reason;
};

/// Finds target segments frame after frame, keeping its masks and scratch images
/// between frames. The sensor supplies the mirror centre, the fan and the
/// r_min/r_max annulus.
class TargetEdgeFinder {
 public:
  TargetEdgeFinder(const SensorConfig& sensor, const EdgeSettings& settings = {});  ///< throws ConfigError
  ~TargetEdgeFinder();
  TargetEdgeFinder(const TargetEdgeFinder&) = delete;
  TargetEdgeFinder& operator=(const TargetEdgeFinder&) = delete;

  /// Throws ConfigError for an invalid view or one of another size than the sensor's camera.
  TargetFrameResult find(const FrameView& frame);

  const SensorConfig& sensor() const;
  const EdgeSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One frame, without keeping anything.
TargetFrameResult find_target_segments(const FrameView& frame, const SensorConfig& sensor,
                                       const EdgeSettings& settings = {});

}  // namespace omniprof
