// SPDX-License-Identifier: BSD-3-Clause
// The virtual sensor's odometry error model and the L corridor.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

using namespace omniprof;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double yaw_of(const PoseSample& s) {
  const Eigen::Vector3d x = s.rotation.toRotationMatrix().col(0);
  return std::atan2(x.y(), x.x());
}

SimulationConfig short_corridor() {
  SimulationConfig c = default_simulation_config("corridor");
  c.frames = 200;
  return c;
}

}  // namespace

TEST(OdometryError, OffByDefaultTheOdometryIsTheTrueDrive) {
  const VirtualSensor sensor(short_corridor());
  const auto odometry = sensor.odometry();
  const auto truth = sensor.true_trajectory();
  ASSERT_EQ(truth.size(), sensor.frame_count());
  for (std::size_t k = 0; k < truth.size(); k += 17) {
    const auto pose = pose_at(odometry, truth[k].timestamp_ns);
    ASSERT_TRUE(pose);
    EXPECT_LT((pose->translation() - truth[k].position).norm(), 1e-4);  // chords of the 100 Hz samples
    EXPECT_EQ(truth[k].position, sensor.base_pose(k).translation());
  }
}

TEST(OdometryError, ScaleAndHeadingBiasAccumulateAlongTheDrive) {
  SimulationConfig c = short_corridor();
  c.odometry_error.scale = 0.01;
  c.odometry_error.heading_bias_deg_per_m = 0.5;
  const VirtualSensor sensor(c);
  const auto odometry = sensor.odometry();
  const auto clean = VirtualSensor(short_corridor()).odometry();
  ASSERT_EQ(odometry.size(), clean.size());
  double travelled = 0, reported = 0;
  for (std::size_t i = 1; i < clean.size(); ++i) {
    travelled += (clean[i].position - clean[i - 1].position).norm();
    reported += (odometry[i].position - odometry[i - 1].position).norm();
  }
  EXPECT_NEAR(reported / travelled, 1.01, 1e-4);
  const double yaw_error = yaw_of(odometry.back()) - yaw_of(clean.back());
  EXPECT_NEAR(yaw_error, 0.5 * kDeg * travelled, 1e-3 * kDeg);
}

TEST(OdometryError, JitterHasTheStatedSpreadAndIsSeeded) {
  SimulationConfig c = short_corridor();
  c.odometry_error.jitter_position = 0.005;
  c.odometry_error.jitter_rotation_deg = 0.3;
  const auto jittered = VirtualSensor(c).odometry();
  const auto clean = VirtualSensor(short_corridor()).odometry();
  double sum_p = 0, sum_r = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    sum_p += (jittered[i].position - clean[i].position).squaredNorm();
    sum_r += std::pow(jittered[i].rotation.angularDistance(clean[i].rotation), 2);
  }
  const double n = static_cast<double>(clean.size());
  EXPECT_NEAR(std::sqrt(sum_p / (3 * n)), 0.005, 0.0008);  // per axis; the first sample is exact
  EXPECT_NEAR(std::sqrt(sum_r / (3 * n)) / kDeg, 0.3, 0.05);
  const auto again = VirtualSensor(c).odometry();
  EXPECT_EQ(again[50].position, jittered[50].position);
  c.odometry_error.seed = 2;
  EXPECT_NE(VirtualSensor(c).odometry()[50].position, jittered[50].position);
}

TEST(OdometryError, SlipsAddDistance) {
  SimulationConfig c = short_corridor();
  c.odometry_error.slip_rate = 5;  // per metre: about 5 slips in this metre
  c.odometry_error.slip_length = 0.01;
  const auto slipped = VirtualSensor(c).odometry();
  const auto clean = VirtualSensor(short_corridor()).odometry();
  double extra = 0;
  for (std::size_t i = 1; i < clean.size(); ++i) {
    extra += (slipped[i].position - slipped[i - 1].position).norm() -
             (clean[i].position - clean[i - 1].position).norm();
  }
  EXPECT_GT(extra, 0.009);
  EXPECT_NEAR(std::remainder(extra, 0.01), 0.0, 1e-6);  // whole slips
}

TEST(OdometryError, BadSettingsAreNamed) {
  SimulationConfig c = short_corridor();
  apply_simulation_json(c, R"({"odometry_error": {"scale": 0.01, "jitter_position": 0.005}})", "scene.json");
  EXPECT_DOUBLE_EQ(c.odometry_error.scale, 0.01);
  try {
    apply_simulation_json(c, R"({"odometry_error": {"jiter": 1}})", "scene.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "odometry_error.jiter");
  }
  EXPECT_THROW(apply_simulation_json(c, R"({"odometry_error": {"slip_rate": -1}})", "s"), ConfigError);
}

TEST(LCorridor, TheDriveTurnsALeftQuarterAndEveryRayHits) {
  SimulationConfig c = default_simulation_config("lcorridor");
  c.drive.frame_spacing = 0.05;
  const VirtualSensor sensor(c);
  ASSERT_TRUE(sensor.moving());
  const auto truth = sensor.true_trajectory();
  EXPECT_NEAR(yaw_of(truth.front()), 0.0, 1e-9);
  EXPECT_NEAR(yaw_of(truth.back()), std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(truth.back().position.x(), c.lcorridor.first_leg, 1e-9);
  EXPECT_NEAR(truth.back().position.y(), c.lcorridor.second_leg, 0.06);
  const SensorModel model(sensor.true_sensor());
  int in_fan = 0;
  for (int i = 0; i < model.config().extraction.rays; ++i) in_fan += model.in_fan(model.ray_angle(i)) ? 1 : 0;
  int pillar_hits = 0;
  for (std::size_t k = 0; k < sensor.frame_count(); k += 7) {
    const auto& surfaces = sensor.scene(k).surfaces();
    int hits = 0;
    for (const auto& r : sensor.ray_truth(k)) {
      hits += r.hit ? 1 : 0;
      if (r.hit && surfaces[r.surface].name.starts_with("pillar")) ++pillar_hits;
    }
    EXPECT_EQ(hits, in_fan) << "frame " << k;
  }
  EXPECT_GT(pillar_hits, 0);
}
