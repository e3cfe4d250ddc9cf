// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include "omniprof/core/design.hpp"
#include "omniprof/core/errors.hpp"

using namespace omniprof;

TEST(Design, ReproducesPaperTable4) {
  DesignSpec spec;  // defaults are the paper's specification
  const Design d = compute_design(spec);
  EXPECT_NEAR(d.curvature, 48.22, 0.01);
  EXPECT_NEAR(d.baseline, 0.7569, 0.0002);
  EXPECT_NEAR(d.focal_length, 1 / (4 * 48.22), 1e-5);
  EXPECT_NEAR(d.mirror_diameter, 1728 * 7e-6 / 0.75, 1e-12);
  EXPECT_NEAR(d.mirror_depth, d.curvature * d.mirror_diameter * d.mirror_diameter / 4, 1e-15);
  EXPECT_NEAR(d.max_range_error, 0.010, 1e-6);  // by construction of eq. 15
  EXPECT_GT(d.max_angle_error_deg, 0.02);
  EXPECT_LT(d.max_angle_error_deg, 0.06);
  EXPECT_EQ(d.samples_per_profile, 1536);
}

TEST(Design, MagnificationOneMatchesPaper) {
  DesignSpec spec;
  spec.magnification = 1.0;
  const Design d = compute_design(spec);
  EXPECT_NEAR(d.curvature, 64.29, 0.01);
  EXPECT_NEAR(d.baseline, 0.7582, 0.0002);
}

TEST(Design, RatesFromFrameRate) {
  DesignSpec spec;
  spec.frame_rate = 25;
  const Design d = compute_design(spec);
  EXPECT_DOUBLE_EQ(*d.profiles_per_second, 25);
  EXPECT_DOUBLE_EQ(*d.samples_per_second, 25 * 1536);
}

TEST(Design, ImpossibleSpecNamesWhatToRelax) {
  DesignSpec spec;
  spec.max_error = 1e-5;
  try {
    compute_design(spec);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "max-error");
  }
  spec = DesignSpec{};
  spec.pixel_size = -1;
  EXPECT_THROW(compute_design(spec), ConfigError);
}

TEST(Design, DeepMirrorWarns) {
  DesignSpec spec;
  spec.depth_of_field = 1e-3;  // the mirror is ~3.1 mm deep
  EXPECT_EQ(compute_design(spec).warnings.size(), 1u);
  spec.depth_of_field = 5e-3;
  EXPECT_TRUE(compute_design(spec).warnings.empty());
}

TEST(Design, SweepErrorMatchesDesignAndMasksInvisible) {
  DesignSpec spec;
  const Design d = compute_design(spec);
  const auto e = max_range_error_for(spec, d.curvature, d.baseline);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(*e, d.max_range_error, 1e-9);
  // A short baseline puts the 3 m laser beyond the rim.
  EXPECT_FALSE(max_range_error_for(spec, d.curvature, 0.3).has_value());
}
