// SPDX-License-Identifier: BSD-3-Clause
// Reconstruction: eq. 6 per ray, the accuracy filter, and a curved drive that
// only comes out right with pose interpolation and the mount transform.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/core/reconstruction.hpp"

using namespace omniprof;

namespace {

SensorConfig mounted_sensor() {
  SensorConfig s = default_sensor_config();
  s.mount.translation() = Eigen::Vector3d(0.25, -0.10, 0.40);
  s.mount.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()))
                         .toRotationMatrix();
  return s;
}

// A profile whose peaks image the given sensor-frame points (one per ray).
Profile profile_of(const SensorModel& model,
                   const std::vector<std::pair<int, Eigen::Vector3d>>& rays_points) {
  Profile profile;
  for (const auto& [ray, p] : rays_points) {
    const Eigen::Vector2d uv = model.point_to_pixel(p);
    Peak peak;
    peak.ray = ray;
    peak.radius = (uv - model.config().center).norm();
    peak.intensity = 100;
    peak.sigma = 0.05f;
    profile.peaks.push_back(peak);
  }
  return profile;
}

Eigen::Vector3d laser_point(const SensorModel& model, int ray, double rho) {
  const double phi = model.ray_angle(ray);
  return {rho * std::cos(phi), rho * std::sin(phi), -model.baseline()};
}

TEST(Reconstruction, SensorFramePointsFollowEquationSix) {
  const SensorConfig sensor = default_sensor_config();
  const Reconstructor rec(sensor);
  const auto& model = rec.model();
  std::vector<std::pair<int, Eigen::Vector3d>> truth;
  for (int ray = 0; ray < 2048; ray += 37) truth.emplace_back(ray, laser_point(model, ray, 0.5 + ray * 1e-3));
  Profile profile = profile_of(model, truth);
  profile.frame.index = 42;
  std::vector<CloudPoint> out;
  const auto counts = rec.to_sensor(profile, out);
  ASSERT_EQ(counts.points, truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(out[i].x, truth[i].second.x(), 2e-6);
    EXPECT_NEAR(out[i].y, truth[i].second.y(), 2e-6);
    EXPECT_NEAR(out[i].z, -sensor.baseline, 1e-6);
    EXPECT_EQ(out[i].ray, truth[i].first);
    EXPECT_EQ(out[i].frame, 42u);
    const double r_px = profile.peaks[i].radius;
    EXPECT_NEAR(out[i].range_sigma, model.range_sigma(r_px, 0.05), 1e-9);
  }
}

TEST(Reconstruction, AccuracyFilterDropsUncertainPoints) {
  const SensorConfig sensor = default_sensor_config();
  const SensorModel model(sensor);
  // range_sigma grows steeply with range: a limit between near and far keeps only the near points.
  Profile profile = profile_of(model, {{10, laser_point(model, 10, 0.5)}, {20, laser_point(model, 20, 3.0)}});
  const double near_sigma = model.range_sigma(profile.peaks[0].radius, 0.05);
  const double far_sigma = model.range_sigma(profile.peaks[1].radius, 0.05);
  ASSERT_LT(near_sigma * 2, far_sigma);
  const Reconstructor rec(sensor, {.max_range_sigma = std::sqrt(near_sigma * far_sigma)});
  std::vector<CloudPoint> out;
  const auto counts = rec.to_sensor(profile, out);
  EXPECT_EQ(counts.points, 1u);
  EXPECT_EQ(counts.filtered, 1u);
  EXPECT_EQ(out.at(0).ray, 10);
  EXPECT_THROW(Reconstructor(sensor, {.max_range_sigma = -1}), ConfigError);
}

TEST(Reconstruction, RadiiPastTheSingularityAreCountedNotReturned) {
  const SensorConfig sensor = default_sensor_config();
  const Reconstructor rec(sensor);
  Profile profile;
  profile.peaks.push_back(
      {.ray = 3, .radius = rec.model().singular_radius() / rec.model().effective_pixel() + 1});
  profile.peaks.push_back({.ray = 5000, .radius = 100});
  std::vector<CloudPoint> out;
  EXPECT_EQ(rec.to_sensor(profile, out).invalid, 2u);
  EXPECT_TRUE(out.empty());
}

// The robot drives a quarter circle of 4 m radius, turning and climbing, with
// odometry at only 2 Hz; frames fall between samples.
TEST(Reconstruction, CurvedDriveNeedsInterpolationAndTheMount) {
  const SensorConfig sensor = mounted_sensor();
  const Reconstructor rec(sensor);
  const auto& model = rec.model();

  std::vector<PoseSample> odometry;
  for (int i = 0; i <= 6; ++i) {
    const double heading = 0.25 * i;
    PoseSample s;
    s.timestamp_ns = 500'000'000LL * i;
    s.position = {4.0 * std::sin(heading), 4.0 * (1 - std::cos(heading)), 0.05 * i};
    s.rotation = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) *
                 Eigen::AngleAxisd(0.02 * i, Eigen::Vector3d::UnitX());
    odometry.push_back(s);
  }

  double worst = 0, worst_nearest = 0, worst_no_mount = 0;
  for (std::int64_t t = 130'000'000; t < 3'000'000'000LL; t += 370'000'000) {
    // The true pose, computed here independently of pose_at().
    const std::size_t j = static_cast<std::size_t>(t / 500'000'000);
    const double s = static_cast<double>(t - odometry[j].timestamp_ns) / 5e8;
    Eigen::Isometry3d world_base = Eigen::Isometry3d::Identity();
    world_base.linear() = odometry[j].rotation.slerp(s, odometry[j + 1].rotation).toRotationMatrix();
    world_base.translation() = (1 - s) * odometry[j].position + s * odometry[j + 1].position;
    const Eigen::Isometry3d world_sensor = world_base * sensor.mount;

    std::vector<std::pair<int, Eigen::Vector3d>> rays;
    std::vector<Eigen::Vector3d> world_truth;
    for (int ray = 0; ray < 2048; ray += 64) {
      const Eigen::Vector3d p = laser_point(model, ray, 0.8 + 0.5 * std::sin(ray * 0.01));
      rays.emplace_back(ray, p);
      world_truth.push_back(world_sensor * p);
    }
    const Profile profile = profile_of(model, rays);

    const auto pose = pose_at(odometry, t);
    ASSERT_TRUE(pose.has_value());
    const auto error_with = [&](const Eigen::Isometry3d& base, const Reconstructor& r) {
      std::vector<CloudPoint> out;
      r.to_world(profile, base, out);
      double e = 0;
      for (std::size_t i = 0; i < out.size(); ++i) {
        e = std::max(e, (Eigen::Vector3d(out[i].x, out[i].y, out[i].z) - world_truth[i]).norm());
      }
      return e;
    };
    worst = std::max(worst, error_with(*pose, rec));
    // What a wrong implementation would produce: the nearest sample's pose, or no mount.
    worst_nearest = std::max(worst_nearest, error_with(odometry[s < 0.5 ? j : j + 1].transform(), rec));
    SensorConfig unmounted = sensor;
    unmounted.mount = Eigen::Isometry3d::Identity();
    worst_no_mount = std::max(worst_no_mount, error_with(*pose, Reconstructor(unmounted)));
  }
  EXPECT_LT(worst, 2e-5);  // float storage of coordinates of a few metres
  EXPECT_GT(worst_nearest, 0.05);
  EXPECT_GT(worst_no_mount, 0.05);
}

}  // namespace
