// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Mirror centre in the image (paper Section 3.2, Figure 8): threshold, contours,
// the longest boundary, an ellipse fit; then mean and spread over several frames,
// and what to do with the micrometric stages.
#include <cstdint>
#include <string>
#include <vector>

#include "omniprof/calibration/ellipse.hpp"
#include "omniprof/core/frame.hpp"

namespace omniprof {

struct MirrorFitSettings {
  double threshold = 20;           ///< grey levels (image's own bit depth): the lit mirror is brighter
  std::size_t min_boundary = 200;  ///< a longest boundary shorter than this (pixels) is not the rim
  /// The rim fills most of the frame: a fitted major axis shorter than this fraction of
  /// the frame's shorter side is something else (the lens reflection, a laser line).
  double min_axis_fraction = 0.3;
  double max_rms_residual = 0.5;  ///< pixels: a rim that fits worse is not an ellipse (occluded, dirty)
  int border_margin = 2;          ///< pixels: a rim this close to the image edge is cut off
  bool subpixel = true;           ///< refine boundary points to the 50 % grey-level crossing
  double edge_window = 3.0;       ///< pixels either side of the boundary sampled for the refinement
};

enum class MirrorFitStatus : std::uint8_t {
  Ok,
  NoMirror,
  BoundaryTooShort,
  TouchesBorder,
  PoorFit,
  TooSmall
};

/// One frame's result; `reason` says why a frame was rejected and what to change.
struct MirrorFrameFit {
  MirrorFitStatus status = MirrorFitStatus::NoMirror;
  std::string reason;
  Ellipse ellipse;
  double rms_residual = 0;  ///< pixels
  std::size_t boundary_points = 0;
};

/// Fits the rim of the lit mirror in one frame. Never throws for bad image content
/// (that is a status); throws ConfigError for an invalid view.
MirrorFrameFit fit_mirror(const FrameView& frame, const MirrorFitSettings& settings = {});

struct FrameRejection {
  std::uint64_t frame = 0;
  std::string reason;
};

/// Mean ellipse and its spread (sample standard deviations) over the accepted frames.
struct MirrorCalibration {
  Ellipse ellipse;
  double eccentricity = 0;           ///< mean of the per-frame eccentricities
  Eigen::Vector2d center_std{0, 0};  ///< pixels
  double major_std = 0, minor_std = 0, angle_std_deg = 0, eccentricity_std = 0;
  double rms_residual = 0;  ///< mean per-frame fit residual, pixels
  std::size_t frames_used = 0;
  std::vector<FrameRejection> rejected;
};

/// Accumulates per-frame fits.
class MirrorCalibrator {
 public:
  explicit MirrorCalibrator(MirrorFitSettings settings = {}) : settings_(settings) {}
  /// Fits one frame and keeps or rejects it; returns the frame's fit.
  const MirrorFrameFit& add(const FrameView& frame, std::uint64_t index);
  /// Records a frame that could not be fitted at all (unreadable).
  void reject(std::uint64_t index, std::string reason) { rejected_.push_back({index, std::move(reason)}); }
  /// Throws CalibrationError (naming the rejection reasons) when no frame was usable.
  MirrorCalibration result() const;

 private:
  MirrorFitSettings settings_;
  MirrorFrameFit last_;
  std::vector<MirrorFrameFit> used_;
  std::vector<FrameRejection> rejected_;
};

struct AlignmentTolerance {
  double center_px = 0.5;      ///< centre offset accepted as centred
  double eccentricity = 0.02;  ///< eccentricity accepted as square to the axis
};

/// What the operator should do with the stages, in image terms.
struct AlignmentAdvice {
  Eigen::Vector2d offset{0, 0};  ///< mirror centre minus image centre, pixels
  double eccentricity = 0;
  double tilt_deg = 0;       ///< asin(eccentricity): tilt of the rim against the image plane
  double tilt_axis_deg = 0;  ///< the tilt is a rotation about the major axis (this direction)
  bool centred = false;
  bool square = false;
  std::string text;  ///< one line for the operator
};

/// The image centre is ((width - 1) / 2, (height - 1) / 2) (pixel centres at integers).
AlignmentAdvice alignment_advice(const Ellipse& ellipse, int width, int height,
                                 const AlignmentTolerance& tolerance = {});

}  // namespace omniprof
