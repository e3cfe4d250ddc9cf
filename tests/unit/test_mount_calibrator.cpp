// SPDX-License-Identifier: BSD-3-Clause
// Mount calibration on virtual drives with known truth (docs/reconstruction.md): the
// L-corridor's turn determines the bore-sight and the horizontal lever arm; a straight
// corridor determines nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "drive_profiles.hpp"
#include "omniprof/calibration/mount_calibrator.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/thread_pool.hpp"
#include "surface_grid.hpp"

using namespace omniprof;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The perturbation: 2 degrees of bore-sight about `axis`, 20 mm of lever arm along `shift`.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& mount, const Eigen::Vector3d& axis,
                            const Eigen::Vector3d& shift) {
  Eigen::Isometry3d m = mount;
  m.linear() = Eigen::AngleAxisd(2 * kDeg, axis.normalized()).toRotationMatrix() * mount.linear();
  m.translation() += 0.020 * shift.normalized();
  return m;
}

// The estimate's error against the truth as (omega, v) in the base frame (rad, m).
Eigen::Matrix<double, 6, 1> mount_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::AngleAxisd turn(estimate.linear() * truth.linear().transpose());
  Eigen::Matrix<double, 6, 1> e;
  e << turn.angle() * turn.axis(), estimate.translation() - truth.translation();
  return e;
}

struct Case {
  Eigen::Vector3d axis, shift;
  std::uint64_t seed;
};

}  // namespace

// The numbers on the L corridor (clean odometry, 0.2 mm range noise): a mount
// 2 degrees and 20 mm off is recovered within 0.05 degrees and 2 mm in every parameter
// the drive determines; the vertical lever arm is held (the base only turns about z, so
// it shifts the whole cloud) and reported; over the cases, the errors over the predicted
// sigmas have an RMS within [0.5, 2].
TEST(MountCalibrator, LCorridorRecoversAPerturbedMount) {
  const VirtualSensor sensor(default_simulation_config("lcorridor"));
  const Eigen::Isometry3d truth = sensor.sensor().mount;
  std::vector<Case> cases = {{{1, 1, 1}, {1, 1, 1}, 1},
                             {{-1, 2, 0.5}, {1, -1, 0.3}, 2},
                             {{0.3, -1, 1}, {-1, 0.2, -1}, 3},
                             {{1, 0, -1}, {0, 1, 1}, 4}};
#ifdef OMNIPROF_SANITIZED_BUILD
  // Under ASan the four drives take 16 minutes: one finds the memory errors, the other
  // builds check the statistics over all four.
  cases.resize(1);
#endif
  double ratios = 0;
  int count = 0;
  for (const auto& c : cases) {
    const auto profiles = test::drive_profiles(sensor, 8, 0.0002, c.seed);
    const Eigen::Isometry3d start = perturbed(truth, c.axis, c.shift);
    const MountCalibration cal = MountCalibrator().calibrate(profiles, start);
    const auto e = mount_error(cal.base_sensor, truth);
    std::printf("seed %d: %d rounds, %zu residuals, RMS %.3f -> %.3f mm (sigma %.3f mm), %.2f s; held:",
                static_cast<int>(c.seed), cal.rounds, cal.residuals, cal.rms_before * 1e3,
                cal.rms_after * 1e3, cal.residual_sigma * 1e3, cal.seconds);
    for (const auto& h : cal.held) std::printf(" %s", h.c_str());
    std::printf("\n");
    for (int k = 0; k < 6; ++k) {
      const double unit = k < 3 ? 1 / kDeg : 1e3;  // degrees, millimetres
      std::printf("  %-5s error %+8.4f  sigma %7.4f %s\n", kMountParameters[k], e(k) * unit,
                  cal.sigma(k) * unit, cal.determined[k] ? "" : "(held)");
      if (!cal.determined[k]) continue;
      EXPECT_LE(std::abs(e(k)), k < 3 ? 0.05 * kDeg : 0.002) << kMountParameters[k] << " seed " << c.seed;
      ratios += std::pow(e(k) / cal.sigma(k), 2);
      ++count;
    }
    EXPECT_EQ(cal.held, std::vector<std::string>{"z"});
    EXPECT_NEAR(cal.base_sensor.translation().z(), start.translation().z(), 1e-9);
    EXPECT_LT(cal.rms_after, 0.25 * cal.rms_before);
  }
  const double rms_ratio = std::sqrt(ratios / count);
  std::printf("error / predicted sigma: RMS %.2f over %d parameters\n", rms_ratio, count);
  if (cases.size() > 1) {
    EXPECT_GE(rms_ratio, 0.5);
    EXPECT_LE(rms_ratio, 2.0);
  }
}

// A straight corridor: every profile is a cross-section at another place, no surface is
// seen again from elsewhere, and a wrong mount only shears the cloud into another that
// is just as flat. Refused by name, not answered.
TEST(MountCalibrator, StraightCorridorDeterminesNothing) {
  SimulationConfig c = default_simulation_config("corridor");
  c.frames = 400;
  const VirtualSensor sensor(c);
  const auto profiles = test::drive_profiles(sensor, 8, 0.0002);
  try {
    MountCalibrator().calibrate(profiles, perturbed(sensor.sensor().mount, {1, 1, 1}, {1, 1, 1}));
    FAIL() << "a straight drive calibrated the mount";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("determines none"), std::string::npos) << e.what();
  }
}

// A raised stop ends the solve with Interrupted before its next round (here the first: a
// straight drive would otherwise end in CalibrationError after it).
TEST(MountCalibrator, RaisedStopEndsTheSolve) {
  SimulationConfig c = default_simulation_config("corridor");
  c.frames = 20;
  const VirtualSensor sensor(c);
  const auto profiles = test::drive_profiles(sensor, 8, 0.0002);
  const std::atomic<bool> stop{true};
  MountCalibrationOptions o;
  o.stop = &stop;
  try {
    MountCalibrator(o).calibrate(profiles, sensor.sensor().mount);
    FAIL() << "a raised stop did not end the solve";
  } catch (const Interrupted& e) {
    EXPECT_NE(std::string(e.what()).find("calibrating the mount (round 1)"), std::string::npos) << e.what();
  }
}

TEST(MountCalibrator, BadOptionsAreNamed) {
  const auto key = [](MountCalibrationOptions o) {
    try {
      MountCalibrator{o};
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("accepted");
  };
  MountCalibrationOptions o;
  o.min_gap = 0;
  EXPECT_EQ(key(o), "min_gap");
  o = {};
  o.degeneracy_ratio = 1;
  EXPECT_EQ(key(o), "degeneracy_ratio");
  o = {};
  o.search_radius = std::nan("");
  EXPECT_EQ(key(o), "search_radius");
  o = {};
  o.point_sigma = -1;
  EXPECT_EQ(key(o), "point_sigma");
}

// The patch points the calibration's Jacobians read: exactly those patch() fits (within
// the radius, of frames at least `gap` and at most `reach` from the query's).
TEST(MountCalibrator, PatchMembersAreTheFittedPoints) {
  calib::SurfaceGrid grid(0.1);
  // A floor seen by two passes: frames 0-9 and 200-209, a 1 cm grid of points each.
  for (std::uint32_t f : {0U, 5U, 9U, 200U, 205U, 209U}) {
    for (int i = -20; i <= 20; ++i) {
      for (int j = -20; j <= 20; ++j) grid.add({0.01 * i + 1e-4 * f, 0.01 * j, 0.0}, f);
    }
  }
  grid.build();
  ThreadPool pool(1);
  const calib::PatchPoint query{{0.0, 0.0, 0.0}, 5};
  const auto check = [&](calib::PatchQuery q, std::uint32_t lo, std::uint32_t hi) {
    std::vector<std::optional<calib::PlanePatch>> patches;
    grid.patches({query}, q, pool, patches);
    std::vector<calib::PatchMember> members;
    grid.members(query, q, members);
    ASSERT_TRUE(patches[0].has_value());
    ASSERT_FALSE(members.empty());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& m : members) {
      EXPECT_GE(m.frame, lo);
      EXPECT_LE(m.frame, hi);
      EXPECT_LE((m.point - query.point).norm(), 0.1 + 1e-6);
      mean += m.point;
    }
    EXPECT_LT((mean / static_cast<double>(members.size()) - patches[0]->centroid).norm(), 1e-6);
  };
  calib::PatchQuery far;
  far.gap = 100;
  check(far, 200, 209);
  calib::PatchQuery own;
  own.gap = 0;
  own.reach = 99;
  check(own, 0, 9);
}
