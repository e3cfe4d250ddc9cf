// SPDX-License-Identifier: BSD-3-Clause
// F and b from synthetic board ends: the paper's calibrated instrument (Table 5)
// imaged exactly, plus pixel noise, starting from the design (Table 4).
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "omniprof/calibration/param_estimation.hpp"
#include "omniprof/calibration/triangulation.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

constexpr double kSide = 0.310;

SensorConfig true_sensor() {
  SensorConfig c = default_sensor_config();
  c.focal_length = 0.005166;
  c.baseline = 0.70212;
  return c;
}

SensorConfig design_sensor() {
  SensorConfig c = default_sensor_config();
  c.focal_length = 1.0 / (4.0 * 48.22);
  c.baseline = 0.7569;
  return c;
}

struct Board {
  double distance;   // metres, to the board's centre
  double direction;  // degrees of phi
  double yaw = 0;    // degrees: the board turned about the vertical
};

SegmentObservation observe(const SensorModel& truth, const Board& b, std::uint64_t frame, std::mt19937& rng,
                           double noise_px, double length = kSide) {
  const double th = b.direction * M_PI / 180.0, psi = (b.direction + b.yaw) * M_PI / 180.0;
  const Eigen::Vector2d c = b.distance * Eigen::Vector2d(std::cos(th), std::sin(th));
  const Eigen::Vector2d t(-std::sin(psi), std::cos(psi));
  std::normal_distribution<double> n(0.0, noise_px);
  SegmentObservation s;
  s.frame = frame;
  for (int e = 0; e < 2; ++e) {
    const Eigen::Vector2d p = c + (e == 0 ? -0.5 : 0.5) * length * t;
    s.ends[e] = truth.point_to_pixel({p.x(), p.y(), -truth.baseline()}) + Eigen::Vector2d(n(rng), n(rng));
    s.sigma[e] = std::max(noise_px, 0.01);
  }
  s.length = kSide;
  return s;
}

// The Table 6 directions and more, 0.8 to 2.8 m, the board slightly turned now and then.
std::vector<SegmentObservation> board_dataset(const SensorConfig& truth_config, double noise_px,
                                              unsigned seed = 7,
                                              std::vector<double> directions = {25.96, 15.92, 6.98, -5.44, 90,
                                                                                160}) {
  const SensorModel truth(truth_config);
  std::mt19937 rng(seed);
  std::vector<SegmentObservation> out;
  std::uint64_t frame = 0;
  for (double dir : directions) {
    for (double d = 0.8; d <= 2.81; d += 0.1) {
      out.push_back(observe(truth, {d, dir, (frame % 5) * 4.0 - 8.0}, frame, rng, noise_px));
      ++frame;
    }
  }
  return out;
}

TEST(Triangulation, TemplatedEq6EqualsSensorModel) {
  const SensorConfig config = true_sensor();
  const SensorModel model(config);
  const TriangulationParams<double> m{config.focal_length, config.baseline, config.center,
                                      config.camera.pixel_size / config.magnification};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 2320), v(0, 1728);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d uv(u(rng), v(rng));
    Eigen::Vector3d p;
    const bool ok = triangulate(m, uv, p);
    const double r = (uv - config.center).norm() * model.effective_pixel();
    ASSERT_EQ(ok, 2 * model.curvature() * r < 1.0);
    if (!ok) continue;
    const Eigen::Vector3d q = model.pixel_to_point(uv);
    EXPECT_LT((p - q).norm(), 1e-12 * (1 + q.norm()));
    ++checked;
  }
  EXPECT_GT(checked, 300);
  // The Jet instantiation (what Ceres differentiates) carries the same value.
  using J = ceres::Jet<double, 2>;
  const TriangulationParams<J> mj{J(config.focal_length, 0), J(config.baseline, 1),
                                  Eigen::Matrix<J, 2, 1>(J(config.center.x()), J(config.center.y())),
                                  J(model.effective_pixel())};
  Eigen::Matrix<J, 3, 1> pj;
  ASSERT_TRUE(triangulate(mj, Eigen::Vector2d(1700.0, 900.0), pj));
  const Eigen::Vector3d q = model.pixel_to_point({1700.0, 900.0});
  EXPECT_NEAR(pj.x().a, q.x(), 1e-12);
  EXPECT_DOUBLE_EQ(pj.z().v[1], -1.0);
  // d x / d b against a central difference.
  SensorConfig plus = config, minus = config;
  plus.baseline += 1e-6;
  minus.baseline -= 1e-6;
  const double fd = (SensorModel(plus).pixel_to_point({1700.0, 900.0}).x() -
                     SensorModel(minus).pixel_to_point({1700.0, 900.0}).x()) /
                    2e-6;
  EXPECT_NEAR(pj.x().v[1], fd, 1e-6 * std::abs(fd));
}

TEST(ParamEstimation, RecoversTable5FromTheDesignValues) {
  const SensorConfig truth = true_sensor();
  const SensorConfig start = design_sensor();
  const auto segments = board_dataset(truth, 0.05);
  ASSERT_GE(segments.size(), 100u);
  const ParamEstimate est = estimate_parameters(start, segments);
  EXPECT_NEAR(est.focal_length, truth.focal_length, 0.0005 * truth.focal_length);
  EXPECT_NEAR(est.baseline, truth.baseline, 0.001 * truth.baseline);
  EXPECT_GT(est.focal_length_sigma, 0.0);
  EXPECT_GT(est.baseline_sigma, 0.0);
  // The reported sigmas are honest: the truth lies within 4 of them.
  EXPECT_LT(std::abs(est.focal_length - truth.focal_length), 4 * est.focal_length_sigma);
  EXPECT_LT(std::abs(est.baseline - truth.baseline), 4 * est.baseline_sigma);
  EXPECT_EQ(est.segments_used, segments.size());
  EXPECT_EQ(est.frames_used, segments.size());
  EXPECT_TRUE(est.rejected.empty());
  EXPECT_LT(est.residual, 0.002);
  for (double rho = 0.5; rho <= 2.8001; rho += 0.1) {
    EXPECT_LE(std::abs(range_error(truth, est.sensor, rho)), 0.5e-3) << "at " << rho << " m";
  }
  // The design values would have been 70-170 mm wrong.
  ASSERT_EQ(est.old_errors.size(), 3u);
  EXPECT_NEAR(est.old_errors[2].range, 3.0, 1e-12);
  EXPECT_GT(std::abs(est.old_errors[2].error), 0.07);
  EXPECT_GT(std::abs(est.old_errors[2].error), std::abs(est.old_errors[0].error));
  EXPECT_DOUBLE_EQ(est.sensor.focal_length, est.focal_length);
  EXPECT_EQ(est.sensor.center, start.center);
}

TEST(ParamEstimation, RobustLossAndOutlierRejection) {
  const SensorConfig truth = true_sensor();
  auto segments = board_dataset(truth, 0.05);
  // Every eleventh frame found a wrong end (a reflection 25 px further along).
  std::size_t spoiled = 0;
  for (std::size_t i = 0; i < segments.size(); i += 11, ++spoiled) {
    const Eigen::Vector2d dir = (segments[i].ends[1] - segments[i].ends[0]).normalized();
    segments[i].ends[1] += 25.0 * dir;
  }
  const ParamEstimate est = estimate_parameters(design_sensor(), segments);
  EXPECT_NEAR(est.focal_length, truth.focal_length, 0.0005 * truth.focal_length);
  EXPECT_NEAR(est.baseline, truth.baseline, 0.001 * truth.baseline);
  EXPECT_EQ(est.rejected.size(), spoiled);
  EXPECT_EQ(est.segments_used, segments.size() - spoiled);
  for (const auto& r : est.rejected) {
    EXPECT_EQ(r.frame % 11, 0u);
    EXPECT_NE(r.reason.find("outlier"), std::string::npos);
  }
}

TEST(ParamEstimation, EstimatesTheCentreWhenAsked) {
  SensorConfig truth = true_sensor();
  truth.center += Eigen::Vector2d(1.3, -0.8);
  const auto segments = board_dataset(truth, 0.05, 11, {-40, 0, 45, 90, 135, 180, 220});
  ParamEstimationSettings s;
  s.estimate_center = true;
  const ParamEstimate est = estimate_parameters(design_sensor(), segments, s);
  EXPECT_LT((est.center - truth.center).norm(), 0.15);
  EXPECT_GT(est.center_sigma.x(), 0.0);
  EXPECT_NEAR(est.focal_length, truth.focal_length, 0.0005 * truth.focal_length);
  EXPECT_NEAR(est.baseline, truth.baseline, 0.001 * truth.baseline);
  EXPECT_EQ(est.sensor.center, est.center);
}

void expect_error(const std::vector<SegmentObservation>& segments, const ParamEstimationSettings& s,
                  const std::string& says) {
  try {
    (void)estimate_parameters(design_sensor(), segments, s);
    FAIL() << "expected CalibrationError saying " << says;
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("capture"), std::string::npos) << e.what();
  }
}

TEST(ParamEstimation, BadInputSaysWhatToCapture) {
  const SensorConfig truth = true_sensor();
  auto segments = board_dataset(truth, 0.05);
  expect_error({segments.begin(), segments.begin() + 5}, {}, "only 5 usable");

  const SensorModel model(truth);
  std::mt19937 rng(5);
  std::vector<SegmentObservation> one_distance;
  for (int i = 0; i < 60; ++i) one_distance.push_back(observe(model, {1.5, i * 3.0, 0}, i, rng, 0.05));
  expect_error(one_distance, {}, "degenerate geometry");

  ParamEstimationSettings one_step;
  one_step.max_iterations = 1;
  expect_error(segments, one_step, "did not converge");

  // Lengths that no F and b can reconcile (a wrong target, a wrong --target-length
  // for part of the data): the estimate is refused as too uncertain.
  std::uniform_real_distribution<double> garbage(0.1, 0.6);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (i % 10 < 7) segments[i].length = garbage(rng);
  }
  expect_error(segments, {}, "too uncertain");

  std::vector<SegmentObservation> nan_ends = board_dataset(truth, 0.05);
  for (auto& s : nan_ends) s.ends[0].x() = std::numeric_limits<double>::quiet_NaN();
  expect_error(nan_ends, {}, "only 0 usable");
}

TEST(ParamEstimation, RangeErrorOfIdenticalSensorsIsZero) {
  const SensorConfig truth = true_sensor();
  EXPECT_NEAR(range_error(truth, truth, 2.0), 0.0, 1e-12);
  EXPECT_GT(std::abs(range_error(truth, design_sensor(), 3.0)), 0.07);
}

}  // namespace
}  // namespace omniprof
