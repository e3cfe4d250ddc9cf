// SPDX-License-Identifier: BSD-3-Clause
// Trajectory refinement on virtual drives with known truth (docs/reconstruction.md).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>

#include "drive_profiles.hpp"
#include "omniprof/calibration/trajectory_refiner.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/plot/plot.hpp"

using namespace omniprof;

namespace {

SimulationConfig corridor(int frames) {
  SimulationConfig c = default_simulation_config("corridor");
  c.frames = frames;
  return c;
}

// The corridor: odometry jitter 5 mm / 0.3 deg (1 sigma) and a 1 % scale error.
SimulationConfig jittered_corridor(int frames, std::uint64_t seed) {
  SimulationConfig c = corridor(frames);
  c.odometry_error.jitter_position = 0.005;
  c.odometry_error.jitter_rotation_deg = 0.3;
  c.odometry_error.scale = 0.01;
  c.odometry_error.seed = seed;
  return c;
}

std::vector<Eigen::Isometry3d> odometry_poses(const std::vector<ScanProfile>& profiles) {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& p : profiles) out.push_back(p.world_base);
  return out;
}

struct StraightWallsRun {
  std::vector<Eigen::Isometry3d> refined;
  RefinerReport report;
};

StraightWallsRun refine_with_straight_walls(const VirtualSensor& sensor,
                                            const std::vector<ScanProfile>& profiles) {
  RefinerOptions o;
  o.straight_walls = true;
  StraightWallsRun run;
  run.refined = TrajectoryRefiner(sensor.sensor().mount, o).refine(profiles, &run.report);
  return run;
}

}  // namespace

// The corridor (jitter 5 mm / 0.3 deg, 1 % scale) over five odometry seeds, both
// of its figures on the same refined drives (docs/reconstruction.md):
// - the world error RMS over all of them <= 1 mm (0.87 mm), each drive at least 4 times better;
// - the local wall thickness (RMS about best-fit planes over 1 m patches of walls, floor
//   and ceiling) <= 0.5 mm: 6.2-6.8 mm before, 0.30-0.45 mm after (0.40 mm over all five).
TEST(TrajectoryRefiner, JitteredCorridorGetsWithinAMillimetreOfTheTruthAndItsWallsThin) {
#ifdef OMNIPROF_SANITIZED_BUILD
  constexpr std::uint64_t seeds = 3;  // under ASan each drive takes a minute
#else
  constexpr std::uint64_t seeds = 5;
#endif
  double squares = 0;
  double thickness_squares = 0;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const VirtualSensor sensor(jittered_corridor(240, seed));
    const auto profiles = test::drive_profiles(sensor, 8, 0.0002);
    const Eigen::Isometry3d mount = sensor.sensor().mount;
    RefinerReport report;
    const auto refined = TrajectoryRefiner(mount).refine(profiles, &report);
    const auto odometry = odometry_poses(profiles);
    const double before = test::rms_to_truth(sensor, profiles, odometry, mount);
    const double after = test::rms_to_truth(sensor, profiles, refined, mount);
    const double thick_before = test::corridor_wall_thickness(sensor, profiles, odometry, 1.0);
    const double thick_after = test::corridor_wall_thickness(sensor, profiles, refined, 1.0);
    std::printf(
        "jittered corridor, seed %d: point error to truth RMS %.3f mm -> %.3f mm; wall thickness over 1 m "
        "patches %.3f mm -> %.3f mm RMS; residual %.3f -> %.3f mm, %zu windows (%zu degenerate), %d "
        "iterations, %.2f s\n",
        static_cast<int>(seed), before * 1e3, after * 1e3, thick_before * 1e3, thick_after * 1e3,
        report.rms_before * 1e3, report.rms_after * 1e3, report.windows.size(), report.degenerate_windows,
        report.iterations, report.seconds);
    EXPECT_LT(after, 0.25 * before) << "seed " << seed;
    EXPECT_LT(thick_after, 0.125 * thick_before) << "seed " << seed;
    EXPECT_LT(report.rms_after, report.rms_before);
    // The straight corridor says nothing along its axis: every window leaves x to the odometry.
    EXPECT_EQ(report.degenerate_windows, report.windows.size());
    for (const auto& w : report.windows)
      EXPECT_NE(std::find(w.degenerate.begin(), w.degenerate.end(), "x"), w.degenerate.end());
    squares += after * after;
    thickness_squares += thick_after * thick_after;
  }
  EXPECT_LE(std::sqrt(squares / seeds), 1e-3);
  EXPECT_LE(std::sqrt(thickness_squares / seeds), 0.5e-3);
}

// docs/reconstruction.md's figure: a horizontal cut through the corridor's left wall
// (1.4-1.6 m high) before and after refinement, as the offset of each point from the
// true wall. Written to refine_cross_section.png in the test's folder
// (build/tests); docs/figures/refine_cross_section.png is a copy.
TEST(TrajectoryRefiner, WallCrossSectionFigure) {
#ifdef OMNIPROF_SANITIZED_BUILD
  const SimulationConfig c = jittered_corridor(160, 1);
#else
  const SimulationConfig c = jittered_corridor(400, 1);
#endif
  const VirtualSensor sensor(c);
  const auto profiles = test::drive_profiles(sensor, 8, 0.0002);
  const Eigen::Isometry3d mount = sensor.sensor().mount;
  const auto refined = TrajectoryRefiner(mount).refine(profiles);
  const double wall = c.corridor.width / 2;
  PlotSeries before{
      .label = "odometry", .line = LineStyle::None, .marker = Marker::Circle, .marker_size = 1.5};
  PlotSeries after{.label = "refined", .line = LineStyle::None, .marker = Marker::Circle, .marker_size = 1.5};
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    for (const auto& p : profiles[k].points) {
      const Eigen::Vector3d t = sensor.base_pose(k) * mount * p.cast<double>();
      if (std::abs(t.y() - wall) > 1e-3 || t.z() < 1.4 || t.z() > 1.6) continue;  // on the wall, in the cut
      for (auto [series, pose] :
           {std::pair{&before, profiles[k].world_base}, std::pair{&after, refined[k]}}) {
        const Eigen::Vector3d x = pose * mount * p.cast<double>();
        series->x.push_back(x.x());
        series->y.push_back((x.y() - wall) * 1e3);
      }
    }
  }
  const auto rms = [](const std::vector<double>& v) {
    double sum = 0;
    for (double e : v) sum += e * e;
    return std::sqrt(sum / static_cast<double>(v.size()));
  };
  ASSERT_GT(after.y.size(), 500U);
  std::printf("left wall cut: %zu points, offset from the true wall %.2f mm -> %.2f mm RMS\n", after.y.size(),
              rms(before.y), rms(after.y));
  EXPECT_LT(rms(after.y), 0.2 * rms(before.y));
  LinePlot plot;
  plot.figure.title = "Corridor left wall, 1.4-1.6 m high: jittered odometry and after refinement";
  plot.x.title = "along the corridor x (m)";
  plot.y.title = "offset from the true wall (mm)";
  plot.series = {before, after};
  plot.legend = LegendPosition::TopRight;
  write_png("refine_cross_section.png", render_line_plot(plot));
}

TEST(TrajectoryRefiner, CleanOdometryLeavesTheCloudAlone) {
  const VirtualSensor sensor(corridor(160));
  const auto profiles = test::drive_profiles(sensor, 8, 0.0002);
  const Eigen::Isometry3d mount = sensor.sensor().mount;
  const auto refined = TrajectoryRefiner(mount).refine(profiles);
  const double moved = test::rms_between(profiles, odometry_poses(profiles), refined, mount);
  std::printf("clean corridor: refinement moved the points by %.4f mm RMS\n", moved * 1e3);
  EXPECT_LT(moved, 0.05e-3);
}

// The L corridor with a heading drift of 0.5 deg/m: every leg bends into an arc that
// neighbouring profiles agree with (walls about 15 cm off at the legs' ends, with or
// without registration alone). With straight_walls the bias is estimated from the walls
// of both legs and removed; then each leg's points are within 2 mm of the truth (RMS).
TEST(TrajectoryRefiner, StraightWallsTakeTheHeadingDriftOutOfTheLCorridor) {
  SimulationConfig c = default_simulation_config("lcorridor");
  c.odometry_error.heading_bias_deg_per_m = 0.5;
#ifdef OMNIPROF_SANITIZED_BUILD
  // Under ASan the 12 m drive takes minutes: legs of 3 m, a frame each centimetre.
  c.lcorridor.first_leg = c.lcorridor.second_leg = 3.0;
  c.drive.frame_spacing = 0.01;
#endif
  const VirtualSensor sensor(c);
  const auto profiles = test::drive_profiles(sensor, 8, 0.0002);
  const Eigen::Isometry3d mount = sensor.sensor().mount;
  const auto [refined, report] = refine_with_straight_walls(sensor, profiles);
  ASSERT_TRUE(report.heading_bias.has_value());
  const HeadingBiasReport& b = *report.heading_bias;
  std::printf(
      "L corridor, 0.5 deg/m: bias %.4f +- %.4f deg/m from %d walls (%zu points: %.2f -> %.3f mm RMS), %.2f "
      "s\n",
      b.deg_per_m, b.sigma_deg_per_m, b.walls, b.points, b.rms_before * 1e3, b.rms_after * 1e3,
      report.seconds);
  EXPECT_TRUE(b.applied);
  EXPECT_GE(b.walls, 4);  // both sides of both legs (a leg may be cut where it leaves the turn)
  EXPECT_NEAR(b.deg_per_m, 0.5, 0.01);
  const std::size_t half = profiles.size() / 2;  // the corner is halfway
  for (const auto& [first, last] : {std::pair<std::size_t, std::size_t>{0, half}, {half, profiles.size()}}) {
    const std::vector<ScanProfile> leg(profiles.begin() + first, profiles.begin() + last);
    const auto odometry = odometry_poses(leg);
    const std::vector<Eigen::Isometry3d> after(refined.begin() + first, refined.begin() + last);
    const double e0 = test::rms_to_truth(sensor, leg, odometry, mount);
    const double e1 = test::rms_to_truth(sensor, leg, after, mount);
    std::printf("  frames %zu-%zu: point error to truth RMS %.2f mm -> %.3f mm\n", first, last - 1, e0 * 1e3,
                e1 * 1e3);
    EXPECT_LE(e1, 2e-3);
  }
}

// Clean odometry in a straight corridor (a leg of 2.4 m): straight_walls finds no bias to
// speak of and the cloud stays where it was.
TEST(TrajectoryRefiner, StraightWallsLeaveCleanOdometryAlone) {
  const VirtualSensor sensor(corridor(480));
  const auto profiles = test::drive_profiles(sensor, 8, 0.0002);
  const auto [refined, report] = refine_with_straight_walls(sensor, profiles);
  ASSERT_TRUE(report.heading_bias.has_value());
  const double moved = test::rms_between(profiles, odometry_poses(profiles), refined, sensor.sensor().mount);
  std::printf("clean corridor, straight walls: bias %.5f +- %.5f deg/m (%d walls), cloud moved %.4f mm RMS\n",
              report.heading_bias->deg_per_m, report.heading_bias->sigma_deg_per_m,
              report.heading_bias->walls, moved * 1e3);
  EXPECT_EQ(report.heading_bias->walls, 2);
  EXPECT_LT(std::abs(report.heading_bias->deg_per_m), 0.005);
  EXPECT_LT(moved, 0.05e-3);
}

// process --refine's Ctrl-C (docs/reliability.md): a raised stop flag ends the
// refinement with Interrupted at its next correspondence search.
TEST(TrajectoryRefiner, StopEndsItWithInterrupted) {
  const VirtualSensor sensor(jittered_corridor(40, 1));
  const auto profiles = test::drive_profiles(sensor, 8, 0.0002);
  std::atomic<bool> stop{true};
  RefinerOptions o;
  o.stop = &stop;
  try {
    TrajectoryRefiner(sensor.sensor().mount, o).refine(profiles);
    FAIL() << "not interrupted";
  } catch (const Interrupted& e) {
    EXPECT_NE(std::string(e.what()).find("refining the trajectory"), std::string::npos) << e.what();
  }
  stop = false;
  EXPECT_EQ(TrajectoryRefiner(sensor.sensor().mount, o).refine(profiles).size(), profiles.size());
}

TEST(TrajectoryRefiner, BadOptionsAreNamed) {
  RefinerOptions o;
  o.window_frames = 1;
  EXPECT_THROW(TrajectoryRefiner(Eigen::Isometry3d::Identity(), o), ConfigError);
  o = {};
  o.degeneracy_ratio = 2;
  try {
    TrajectoryRefiner refiner(Eigen::Isometry3d::Identity(), o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "degeneracy_ratio");
  }
}
