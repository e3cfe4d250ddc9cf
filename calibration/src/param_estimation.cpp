// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/param_estimation.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "omniprof/calibration/settings_validation.hpp"
#include "omniprof/calibration/triangulation.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

// Parameters are solved in millimetres: F (~5 mm) and b (~700 mm) then have
// comparable relative steps.
constexpr double kMm = 1e-3;

template <typename T>
TriangulationParams<T> params_of(const T* fb_mm, const T* center, double pixel) {
  return {fb_mm[0] * T(kMm), fb_mm[1] * T(kMm), Eigen::Matrix<T, 2, 1>(center[0], center[1]), T(pixel)};
}

template <typename T>
bool segment_length(const TriangulationParams<T>& m, const SegmentObservation& s, T& length) {
  Eigen::Matrix<T, 3, 1> p0, p1;
  if (!triangulate(m, s.ends[0], p0) || !triangulate(m, s.ends[1], p1)) return false;
  length = (p0 - p1).norm();
  return true;
}

struct LengthResidual {
  SegmentObservation segment;
  double pixel;
  double sigma;  // predicted 1-sigma of the measured length, metres

  template <typename T>
  bool operator()(const T* fb_mm, const T* center, T* residual) const {
    T length;
    if (!segment_length(params_of(fb_mm, center, pixel), segment, length)) return false;
    residual[0] = (length - T(segment.length)) / T(sigma);
    return true;
  }
};

// Length uncertainty from the ends' pixel uncertainties, by central differences.
double predicted_sigma(const TriangulationParams<double>& m, const SegmentObservation& s) {
  constexpr double h = 0.01;  // pixels
  double var = 0;
  for (int e = 0; e < 2; ++e) {
    for (int axis = 0; axis < 2; ++axis) {
      SegmentObservation plus = s, minus = s;
      plus.ends[e][axis] += h;
      minus.ends[e][axis] -= h;
      double lp = 0, lm = 0;
      if (!segment_length(m, plus, lp) || !segment_length(m, minus, lm)) return 0.0;
      const double d = (lp - lm) / (2 * h) * s.sigma[e];
      var += d * d;
    }
  }
  return std::sqrt(var);
}

struct Solution {
  double fb_mm[2];
  double center[2];
  ceres::Solver::Summary summary;
  std::vector<double> normalised;  // per segment of the subset, without the loss
  std::vector<double> metres;
  bool covariance_ok = false;
  double cov_fb[4] = {0, 0, 0, 0};
  double cov_c[4] = {0, 0, 0, 0};
};

Solution solve(const std::vector<const SegmentObservation*>& subset, const std::vector<double>& sigmas,
               const double start_fb_mm[2], const double start_center[2], double pixel,
               const ParamEstimationSettings& settings) {
  Solution sol;
  std::copy(start_fb_mm, start_fb_mm + 2, sol.fb_mm);
  std::copy(start_center, start_center + 2, sol.center);
  ceres::Problem problem;
  for (std::size_t i = 0; i < subset.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<LengthResidual, 1, 2, 2>(
        new LengthResidual{*subset[i], pixel, sigmas[i]});
    problem.AddResidualBlock(cost, new ceres::HuberLoss(settings.loss_scale), sol.fb_mm, sol.center);
  }
  if (!settings.estimate_center) problem.SetParameterBlockConstant(sol.center);
  // F and b must stay positive: the model has no meaning otherwise.
  problem.SetParameterLowerBound(sol.fb_mm, 0, 1e-3);
  problem.SetParameterLowerBound(sol.fb_mm, 1, 1e-3);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  ceres::Solve(options, &problem, &sol.summary);

  const auto m = params_of(sol.fb_mm, sol.center, pixel);
  for (std::size_t i = 0; i < subset.size(); ++i) {
    double length = 0;
    const bool ok = segment_length(m, *subset[i], length);
    const double r = ok ? length - subset[i]->length : std::numeric_limits<double>::infinity();
    sol.metres.push_back(r);
    sol.normalised.push_back(r / sigmas[i]);
  }
  if (sol.summary.termination_type == ceres::CONVERGENCE) {
    ceres::Covariance::Options copts;
    ceres::Covariance covariance(copts);
    std::vector<std::pair<const double*, const double*>> blocks{{sol.fb_mm, sol.fb_mm}};
    if (settings.estimate_center) blocks.emplace_back(sol.center, sol.center);
    sol.covariance_ok = covariance.Compute(blocks, &problem) &&
                        covariance.GetCovarianceBlock(sol.fb_mm, sol.fb_mm, sol.cov_fb);
    if (sol.covariance_ok && settings.estimate_center) {
      sol.covariance_ok = covariance.GetCovarianceBlock(sol.center, sol.center, sol.cov_c);
    }
  }
  return sol;
}

double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  return *mid;
}

const char* kCaptureAdvice =
    "capture at least 100 frames of the target at many distances (from about 0.8 m to the far end of the "
    "range) "
    "and in several directions around the sensor";

}  // namespace

double predicted_length_sigma(const SensorConfig& sensor, const SegmentObservation& segment) {
  const TriangulationParams<double> m{sensor.focal_length, sensor.baseline, sensor.center,
                                      sensor.camera.pixel_size / sensor.magnification};
  return predicted_sigma(m, segment);
}

double range_error(const SensorConfig& truth, const SensorConfig& other, double rho) {
  const SensorModel t(truth);
  const SensorModel o(other);
  return o.range_from_pixel_radius(t.pixel_radius_from_range(rho)) - rho;
}

ParamEstimate estimate_parameters(const SensorConfig& initial, std::span<const SegmentObservation> segments,
                                  const ParamEstimationSettings& settings) {
  validate(initial);
  validate(settings);
  const double pixel = initial.camera.pixel_size / initial.magnification;
  const TriangulationParams<double> start{initial.focal_length, initial.baseline, initial.center, pixel};
  ParamEstimate out;

  std::vector<const SegmentObservation*> usable;
  std::vector<double> sigmas;
  std::vector<double> ranges;
  for (const auto& s : segments) {
    const bool finite = s.ends[0].allFinite() && s.ends[1].allFinite() && std::isfinite(s.sigma[0]) &&
                        std::isfinite(s.sigma[1]) && s.sigma[0] > 0 && s.sigma[1] > 0;
    if (!finite || !(s.length > 0) || !std::isfinite(s.length)) {
      out.rejected.push_back({s.frame, "segment with non-finite ends, uncertainty or length"});
      continue;
    }
    Eigen::Vector3d p0, p1;
    if (!triangulate(start, s.ends[0], p0) || !triangulate(start, s.ends[1], p1)) {
      out.rejected.push_back(
          {s.frame, "an end lies outside the model's domain (2ar >= 1) with the starting parameters"});
      continue;
    }
    const double sigma = predicted_sigma(start, s);
    if (!(sigma > 0)) {
      out.rejected.push_back({s.frame, "the segment's length does not depend on its ends"});
      continue;
    }
    usable.push_back(&s);
    sigmas.push_back(sigma);
    ranges.push_back(0.5 * (p0 + p1).head<2>().norm());
  }
  if (usable.size() < settings.min_segments) {
    throw CalibrationError(fmt::format("only {} usable target segments (at least {} needed): {}",
                                       usable.size(), settings.min_segments, kCaptureAdvice));
  }
  const auto [lo, hi] = std::minmax_element(ranges.begin(), ranges.end());
  if (*hi < settings.min_range_ratio * *lo) {
    throw CalibrationError(
        fmt::format("degenerate geometry: every segment lies between {:.2f} and {:.2f} m, so F and b cannot "
                    "be told apart "
                    "(farthest / nearest must be at least {:.1f}); {}",
                    *lo, *hi, settings.min_range_ratio, kCaptureAdvice));
  }

  const double start_fb[2] = {initial.focal_length / kMm, initial.baseline / kMm};
  const double start_c[2] = {initial.center.x(), initial.center.y()};
  Solution sol = solve(usable, sigmas, start_fb, start_c, pixel, settings);
  // Drop what the robust fit marks as outliers and solve again, until stable.
  for (int round = 0; round < 3 && sol.summary.termination_type == ceres::CONVERGENCE; ++round) {
    std::vector<double> abs_r;
    for (double r : sol.normalised) abs_r.push_back(std::abs(r));
    const double scale = std::max(1.4826 * median(abs_r), 1e-12);
    std::vector<const SegmentObservation*> kept;
    std::vector<double> kept_sigmas;
    for (std::size_t i = 0; i < usable.size(); ++i) {
      if (std::abs(sol.normalised[i]) <= settings.outlier_sigma * scale) {
        kept.push_back(usable[i]);
        kept_sigmas.push_back(sigmas[i]);
      } else {
        out.rejected.push_back(
            {usable[i]->frame, fmt::format("length off by {:.1f} mm: an outlier against the "
                                           "other segments (wrong edge, occlusion)",
                                           sol.metres[i] * 1e3)});
      }
    }
    if (kept.size() == usable.size()) break;
    if (kept.size() < settings.min_segments) {
      throw CalibrationError(
          fmt::format("only {} of {} segments agree with the model: check --target-length (the target's true "
                      "width) and that "
                      "the frames show only the target; {}",
                      kept.size(), usable.size(), kCaptureAdvice));
    }
    usable = std::move(kept);
    sigmas = std::move(kept_sigmas);
    sol = solve(usable, sigmas, sol.fb_mm, sol.center, pixel, settings);
  }
  if (sol.summary.termination_type != ceres::CONVERGENCE) {
    throw CalibrationError(
        fmt::format("the solver did not converge ({} after {} iterations): check that the dataset's "
                    "sensor.json belongs to "
                    "this instrument and that the mirror centre was calibrated first; {}",
                    sol.summary.message, sol.summary.iterations.size(), kCaptureAdvice));
  }
  if (!sol.covariance_ok) {
    throw CalibrationError(std::string("the parameters are not determined by these segments (singular "
                                       "covariance): ") +
                           kCaptureAdvice);
  }

  // The covariance assumes the predicted sigmas; scale it by the observed scatter
  // when that is larger.
  double chi2 = 0;
  double ss = 0;
  for (std::size_t i = 0; i < usable.size(); ++i) {
    chi2 += sol.normalised[i] * sol.normalised[i];
    ss += sol.metres[i] * sol.metres[i];
  }
  const int unknowns = settings.estimate_center ? 4 : 2;
  const double dof = std::max(1.0, static_cast<double>(usable.size()) - unknowns);
  const double variance_factor = std::max(1.0, chi2 / dof);

  out.focal_length = sol.fb_mm[0] * kMm;
  out.baseline = sol.fb_mm[1] * kMm;
  out.focal_length_sigma = std::sqrt(sol.cov_fb[0] * variance_factor) * kMm;
  out.baseline_sigma = std::sqrt(sol.cov_fb[3] * variance_factor) * kMm;
  out.correlation = sol.cov_fb[1] / std::sqrt(sol.cov_fb[0] * sol.cov_fb[3]);
  out.center = {sol.center[0], sol.center[1]};
  if (settings.estimate_center) {
    out.center_sigma = {std::sqrt(sol.cov_c[0] * variance_factor), std::sqrt(sol.cov_c[3] * variance_factor)};
  }
  if (!(out.focal_length_sigma <= settings.max_relative_sigma * out.focal_length) ||
      !(out.baseline_sigma <= settings.max_relative_sigma * out.baseline)) {
    throw CalibrationError(fmt::format(
        "the estimate is too uncertain (F = {:.4f} +- {:.4f} mm, b = {:.2f} +- {:.2f} mm; lengths scatter by "
        "{:.1f} mm "
        "RMS): check --target-length and that the frames show only the target; {}",
        out.focal_length * 1e3, out.focal_length_sigma * 1e3, out.baseline * 1e3, out.baseline_sigma * 1e3,
        std::sqrt(ss / static_cast<double>(usable.size())) * 1e3, kCaptureAdvice));
  }
  out.residual = std::sqrt(ss / static_cast<double>(usable.size()));
  out.cost = sol.summary.final_cost;
  out.iterations = static_cast<int>(sol.summary.iterations.size());
  out.segments_used = usable.size();
  std::set<std::uint64_t> frames;
  const auto m = params_of(sol.fb_mm, sol.center, pixel);
  out.range_min = std::numeric_limits<double>::infinity();
  out.range_max = 0;
  for (const auto* s : usable) {
    frames.insert(s->frame);
    Eigen::Vector3d p0, p1;
    triangulate(m, s->ends[0], p0);
    triangulate(m, s->ends[1], p1);
    const double rho = 0.5 * (p0 + p1).head<2>().norm();
    out.range_min = std::min(out.range_min, rho);
    out.range_max = std::max(out.range_max, rho);
  }
  out.frames_used = frames.size();

  out.sensor = initial;
  out.sensor.focal_length = out.focal_length;
  out.sensor.baseline = out.baseline;
  out.sensor.center = out.center;
  validate(out.sensor);
  for (double rho : {1.0, 2.0, 3.0}) {
    try {
      out.old_errors.push_back({rho, range_error(out.sensor, initial, rho)});
    } catch (const DomainError&) {
      out.old_errors.push_back({rho, std::numeric_limits<double>::infinity()});
    }
  }
  return out;
}

}  // namespace omniprof
