// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "omniprof/core/design_sweep.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "omniprof/plot/design_figures.hpp"

using namespace omniprof;
namespace fs = std::filesystem;

namespace {

SweepOptions small_grid() {
  SweepOptions o;
  o.curvature_steps = 46;
  o.baseline_steps = 45;
  o.theta_steps = 361;
  return o;
}

// Where the laser at d_MAX lands on the mirror, from the model directly.
bool visible(const DesignSpec& s, double a, double b) {
  SensorConfig c = default_sensor_config(s.width, s.height);
  c.camera.pixel_size = s.pixel_size;
  c.magnification = s.magnification;
  c.focal_length = 1 / (4 * a);
  c.baseline = b;
  const SensorModel m(c);
  return m.pixel_radius_from_range(s.max_range) <= std::min(s.width, s.height) / 2.0;
}

}  // namespace

TEST(DesignSweep, PaperWindowAroundTheDesign) {
  const DesignSweep s = sweep_design(DesignSpec{}, small_grid());
  ASSERT_EQ(s.curvature.size(), 46u);
  ASSERT_EQ(s.baseline.size(), 45u);
  ASSERT_EQ(s.max_range_error.size(), 46u * 45u);
  EXPECT_DOUBLE_EQ(s.curvature.front(), 10.0);
  EXPECT_DOUBLE_EQ(s.curvature.back(), 100.0);
  EXPECT_DOUBLE_EQ(s.baseline.front(), 0.2);
  EXPECT_DOUBLE_EQ(s.baseline.back(), 1.3);
  EXPECT_NEAR(s.design.curvature, 48.22, 0.01);
}

TEST(DesignSweep, GridValueAtTheDesignPointIsTheDesignError) {
  const DesignSpec spec;
  const Design d = compute_design(spec);
  SweepOptions o = small_grid();
  o.curvature_min = d.curvature;
  o.curvature_max = 2 * d.curvature;
  o.baseline_min = d.baseline;
  o.baseline_max = 2 * d.baseline;
  const DesignSweep s = sweep_design(spec, o);
  EXPECT_NEAR(s.error_at(0, 0), d.max_range_error, 1e-9);
  EXPECT_NEAR(s.error_at(0, 0), spec.max_error, 1e-9);
}

TEST(DesignSweep, MaskedExactlyWhereTheLaserLeavesTheMirror) {
  for (const double magnification : {0.75, 1.0}) {
    DesignSpec spec;
    spec.magnification = magnification;
    const DesignSweep s = sweep_design(spec, small_grid());
    int masked = 0, shown = 0;
    for (std::size_t ib = 0; ib < s.baseline.size(); ++ib) {
      for (std::size_t ia = 0; ia < s.curvature.size(); ++ia) {
        const double e = s.error_at(ib, ia);
        const bool seen = visible(spec, s.curvature[ia], s.baseline[ib]);
        EXPECT_EQ(std::isnan(e), !seen) << "a " << s.curvature[ia] << " b " << s.baseline[ib];
        (seen ? shown : masked)++;
        if (seen) EXPECT_GT(e, 0);
      }
    }
    EXPECT_GT(masked, 100);  // the flat-mirror side of the paper's Figure 5
    EXPECT_GT(shown, 100);
  }
}

TEST(DesignSweep, ErrorFallsWithBaselineAndRisesWithCurvature) {
  const DesignSweep s = sweep_design(DesignSpec{}, small_grid());
  const std::size_t ia = s.curvature.size() - 1;  // a = 100: visible at every b
  for (std::size_t ib = 1; ib < s.baseline.size(); ++ib)
    EXPECT_LT(s.error_at(ib, ia), s.error_at(ib - 1, ia));
  const std::size_t ib = s.baseline.size() - 1;
  for (std::size_t a = 1; a < s.curvature.size(); ++a) {
    if (std::isnan(s.error_at(ib, a - 1))) continue;
    EXPECT_GT(s.error_at(ib, a), s.error_at(ib, a - 1));
  }
}

TEST(DesignSweep, AngleCurvePeaksAtTheDesignBound) {
  const DesignSweep s = sweep_design(DesignSpec{}, small_grid());
  ASSERT_EQ(s.theta_deg.size(), 361u);
  EXPECT_DOUBLE_EQ(s.theta_deg.front(), 0);
  EXPECT_DOUBLE_EQ(s.theta_deg.back(), 360);
  std::size_t peak = 0;
  for (std::size_t i = 0; i < s.angle_error_deg.size(); ++i) {
    if (s.angle_error_deg[i] > s.angle_error_deg[peak]) peak = i;
  }
  EXPECT_NEAR(s.theta_deg[peak], 45.0, 1.0);
  EXPECT_NEAR(s.angle_error_deg[peak], s.design.max_angle_error_deg, 1e-9);
  EXPECT_NEAR(s.design.max_angle_error_deg, 0.0469, 0.0001);
}

TEST(DesignSweep, WindowWidensToHoldFarDesigns) {
  DesignSpec spec;
  spec.max_range = 1.0;  // a short range wants a large baseline-free curvature
  spec.max_error = 0.01;
  const DesignSweep s = sweep_design(spec, small_grid());
  EXPECT_LT(s.curvature.front(), s.design.curvature);
  EXPECT_GT(s.curvature.back(), s.design.curvature);
  EXPECT_LT(s.baseline.front(), s.design.baseline);
  EXPECT_GT(s.baseline.back(), s.design.baseline);
}

TEST(DesignSweep, RejectsBadOptions) {
  SweepOptions o = small_grid();
  o.curvature_steps = 1;
  EXPECT_THROW(sweep_design(DesignSpec{}, o), ConfigError);
  o = small_grid();
  o.baseline_min = 1.0;
  o.baseline_max = 0.5;
  EXPECT_THROW(sweep_design(DesignSpec{}, o), ConfigError);
  DesignSpec bad;
  bad.max_error = 1e-5;
  EXPECT_THROW(sweep_design(bad, small_grid()), ConfigError);
}

TEST(DesignFigures, WritesBothPngs) {
  const fs::path dir = fs::temp_directory_path() / ("omniprof_figs_" + std::to_string(::getpid())) / "sub";
  const DesignSweep s = sweep_design(DesignSpec{}, small_grid());
  const RgbImage map = render_error_map(s);
  EXPECT_EQ(map.width, 1100);
  int mask = 0;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) mask += map.at(x, y) == Rgb{225, 225, 225};
  }
  EXPECT_GT(mask, 20000);  // the not-visible region
  const auto files = write_design_figures(s, dir);
  EXPECT_EQ(files.error_map, dir / "error_map.png");
  EXPECT_GT(fs::file_size(files.error_map), 10000u);
  EXPECT_GT(fs::file_size(files.angle_error), 10000u);
  fs::remove_all(dir.parent_path());
  // A regular file in the way of the folder.
  const fs::path blocker = fs::temp_directory_path() / ("omniprof_block_" + std::to_string(::getpid()));
  { std::ofstream(blocker) << "x"; }
  EXPECT_THROW(write_design_figures(s, blocker / "figs"), IoError);
  fs::remove(blocker);
}
