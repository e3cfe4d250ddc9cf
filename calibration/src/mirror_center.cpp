// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/mirror_center.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "image.hpp"
#include "omniprof/calibration/settings_validation.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

constexpr double kStep = 0.25;  // pixels between samples of an edge profile

// Moves a boundary pixel along the rim's normal to where the grey level crosses
// halfway between the local inside and outside levels: for a symmetric blur that
// is the geometric edge whatever the brightness of the mirror there.
bool refine_point(const cv::Mat& image, const Eigen::Vector2d& p, const Eigen::Vector2d& n, double window,
                  double min_contrast, Eigen::Vector2d& out) {
  const int count = static_cast<int>(std::lround(2.0 * window / kStep)) + 1;
  const int plateau = std::max(2, static_cast<int>(std::lround(1.0 / kStep)));
  double profile[64];
  if (count > 64) return false;
  for (int i = 0; i < count; ++i) {
    const double s = -window + i * kStep;
    profile[i] = detail::sample_bilinear(image, p.x() + s * n.x(), p.y() + s * n.y());
  }
  double inside = 0;
  double outside = 0;
  for (int i = 0; i < plateau; ++i) {
    inside += profile[i];
    outside += profile[count - 1 - i];
  }
  inside /= plateau;
  outside /= plateau;
  if (!(inside - outside >= min_contrast)) return false;
  const double level = 0.5 * (inside + outside);
  // The crossing nearest the binary boundary (s = 0) wins over noise further out.
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < count; ++i) {
    if ((profile[i] - level) * (profile[i + 1] - level) <= 0.0 && profile[i] != profile[i + 1]) {
      const double s = -window + (i + (profile[i] - level) / (profile[i] - profile[i + 1])) * kStep;
      if (std::abs(s) < std::abs(best)) best = s;
    }
  }
  if (!std::isfinite(best)) return false;
  out = p + best * n;
  return true;
}

double mean_angle_deg(const std::vector<double>& angles_deg) {
  // Axis directions are periodic over 180 degrees: average the doubled angles.
  double c = 0;
  double s = 0;
  for (double a : angles_deg) {
    c += std::cos(a * std::numbers::pi / 90.0);
    s += std::sin(a * std::numbers::pi / 90.0);
  }
  const double m = std::atan2(s, c) * 90.0 / std::numbers::pi;
  return m < 0 ? m + 180.0 : m;
}

double sample_std(const std::vector<double>& x) {
  if (x.size() < 2) return 0.0;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

// `fit`, refused for `status` with a reason that tells the user what to change.
MirrorFrameFit rejected(MirrorFrameFit fit, MirrorFitStatus status, std::string reason) {
  fit.status = status;
  fit.reason = std::move(reason);
  return fit;
}

}  // namespace

MirrorFrameFit fit_mirror(const FrameView& frame, const MirrorFitSettings& settings) {
  validate(settings);
  const cv::Mat image = detail::as_mat(frame);
  MirrorFrameFit fit;
  cv::Mat binary;
  cv::compare(image, settings.threshold, binary, cv::CMP_GT);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(binary, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  const auto longest = std::max_element(contours.begin(), contours.end(),
                                        [](const auto& x, const auto& y) { return x.size() < y.size(); });
  if (longest == contours.end()) {
    return rejected(std::move(fit), MirrorFitStatus::NoMirror,
                    fmt::format("no pixel above the threshold {}: light the mirror (ambient light, lens ring "
                                "light) or lower the threshold",
                                settings.threshold));
  }
  fit.boundary_points = longest->size();
  if (longest->size() < settings.min_boundary) {
    return rejected(std::move(fit), MirrorFitStatus::BoundaryTooShort,
                    fmt::format("the longest bright boundary has {} points (< {}): the mirror rim is not "
                                "visible; light the whole mirror evenly and check the threshold {}",
                                longest->size(), settings.min_boundary, settings.threshold));
  }
  const int m = settings.border_margin;
  for (const auto& p : *longest) {
    if (p.x <= m || p.y <= m || p.x >= frame.width - 1 - m || p.y >= frame.height - 1 - m) {
      return rejected(std::move(fit), MirrorFitStatus::TouchesBorder,
                      fmt::format("the mirror boundary touches the image edge at ({}, {}): move the mirror "
                                  "towards the image centre or darken what lies outside it",
                                  p.x, p.y));
    }
  }
  std::vector<Eigen::Vector2d> points;
  points.reserve(longest->size());
  for (const auto& p : *longest) points.emplace_back(p.x, p.y);
  EllipseFit ef = fit_ellipse(points);
  if (settings.subpixel) {
    // Two rounds: the second uses the normals of the refined fit.
    const double min_contrast = 0.5 * settings.threshold;
    std::vector<Eigen::Vector2d> refined;
    refined.reserve(points.size());
    for (int round = 0; round < 2; ++round) {
      refined.clear();
      for (const auto& p : points) {
        Eigen::Vector2d q;
        if (refine_point(image, p, ef.ellipse.normal(p), settings.edge_window, min_contrast, q))
          refined.push_back(q);
      }
      if (refined.size() < settings.min_boundary) break;
      ef = fit_ellipse(refined);
    }
  }
  fit.ellipse = ef.ellipse;
  fit.rms_residual = ef.rms_residual;
  if (!(ef.rms_residual <= settings.max_rms_residual)) {
    return rejected(std::move(fit), MirrorFitStatus::PoorFit,
                    fmt::format("the boundary is not an ellipse (RMS residual {:.2f} px > {:.2f} px): "
                                "something occludes or reflects on the rim; clean the mirror and remove "
                                "bright objects near it",
                                ef.rms_residual, settings.max_rms_residual));
  }
  const double min_axis = settings.min_axis_fraction * std::min(frame.width, frame.height);
  if (ef.ellipse.major < min_axis) {
    return rejected(std::move(fit), MirrorFitStatus::TooSmall,
                    fmt::format("the largest bright outline is only {:.0f} px across (< {:.0f} px), not the "
                                "mirror rim (the lens reflection?): light the whole mirror",
                                ef.ellipse.major, min_axis));
  }
  fit.status = MirrorFitStatus::Ok;
  return fit;
}

const MirrorFrameFit& MirrorCalibrator::add(const FrameView& frame, std::uint64_t index) {
  last_ = fit_mirror(frame, settings_);
  if (last_.status == MirrorFitStatus::Ok) {
    used_.push_back(last_);
  } else {
    rejected_.push_back({index, last_.reason});
  }
  return last_;
}

MirrorCalibration MirrorCalibrator::result() const {
  if (used_.empty()) {
    std::string why = rejected_.empty() ? "no frames were given"
                                        : "every frame was rejected; first: " + rejected_.front().reason;
    throw CalibrationError("no usable mirror frame: " + why);
  }
  MirrorCalibration out;
  std::vector<double> cu, cv_, major, minor, angle, ecc;
  double residual = 0;
  for (const auto& f : used_) {
    cu.push_back(f.ellipse.center.x());
    cv_.push_back(f.ellipse.center.y());
    major.push_back(f.ellipse.major);
    minor.push_back(f.ellipse.minor);
    angle.push_back(f.ellipse.angle_deg);
    ecc.push_back(f.ellipse.eccentricity());
    residual += f.rms_residual;
  }
  const auto mean = [](const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += v;
    return s / static_cast<double>(x.size());
  };
  out.ellipse.center = {mean(cu), mean(cv_)};
  out.ellipse.major = mean(major);
  out.ellipse.minor = mean(minor);
  out.ellipse.angle_deg = mean_angle_deg(angle);
  out.eccentricity = mean(ecc);
  out.center_std = {sample_std(cu), sample_std(cv_)};
  out.major_std = sample_std(major);
  out.minor_std = sample_std(minor);
  std::vector<double> dev;
  for (double a : angle) dev.push_back(std::remainder(a - out.ellipse.angle_deg, 180.0));
  out.angle_std_deg = sample_std(dev);
  out.eccentricity_std = sample_std(ecc);
  out.rms_residual = residual / static_cast<double>(used_.size());
  out.frames_used = used_.size();
  out.rejected = rejected_;
  return out;
}

AlignmentAdvice alignment_advice(const Ellipse& ellipse, int width, int height,
                                 const AlignmentTolerance& tolerance) {
  AlignmentAdvice a;
  a.offset = ellipse.center - Eigen::Vector2d((width - 1) / 2.0, (height - 1) / 2.0);
  a.eccentricity = ellipse.eccentricity();
  a.tilt_deg = std::asin(std::min(1.0, a.eccentricity)) * 180.0 / std::numbers::pi;
  a.tilt_axis_deg = ellipse.angle_deg;
  a.centred = a.offset.norm() <= tolerance.center_px;
  a.square = a.eccentricity <= tolerance.eccentricity;
  std::string move;
  if (a.centred) {
    move = "centred";
  } else {
    // The stages move the mirror: its image must travel against the offset.
    const auto axis = [](double d, const char* neg, const char* pos) {
      return fmt::format("{} {:.2f} px", d > 0 ? neg : pos, std::abs(d));
    };
    move = "move the mirror image " + axis(a.offset.x(), "left (-u)", "right (+u)") + ", " +
           axis(a.offset.y(), "up (-v)", "down (+v)");
  }
  std::string tilt = a.square ? "square to the axis"
                              : fmt::format(
                                    "tilt {:.2f} deg about the axis at {:.1f} deg: turn the tilt stage "
                                    "that rotates about it until the eccentricity falls",
                                    a.tilt_deg, a.tilt_axis_deg);
  a.text = fmt::format(
      "centre ({:.2f}, {:.2f}) px, offset ({:+.2f}, {:+.2f}) px, eccentricity {:.4f}: {}; {}",
      ellipse.center.x(), ellipse.center.y(), a.offset.x(), a.offset.y(), a.eccentricity, move, tilt);
  return a;
}

}  // namespace omniprof
