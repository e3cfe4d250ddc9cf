// SPDX-License-Identifier: BSD-3-Clause
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

using namespace omniprof;

namespace {
SensorModel paper_model() { return SensorModel(default_sensor_config()); }
}  // namespace

TEST(SensorModel, Eq6MatchesPaperForm) {
  const auto m = paper_model();
  const double F = m.focal_length(), b = m.baseline();
  for (double r : {1e-4, 1e-3, 5e-3, 8e-3}) {
    const double paper = 4 * F * (F + b) / (4 * F * F - r * r) * r;  // eq. 6 with M folded into r
    EXPECT_NEAR(m.range_from_radius(r), paper, 1e-12 * paper);
  }
}

TEST(SensorModel, Eq5MatchesPaperForm) {
  const auto m = paper_model();
  const double F = m.focal_length(), b = m.baseline();
  for (double rho : {0.1, 1.0, 3.0, 10.0}) {
    const double paper = 2 * F / rho * (std::sqrt(rho * rho + (F + b) * (F + b)) - (F + b));
    EXPECT_NEAR(m.radius_from_range(rho), paper, 1e-9 * paper);
  }
  EXPECT_EQ(m.radius_from_range(0.0), 0.0);
}

TEST(SensorModel, RoundTripOverValidDomainProperty) {
  std::mt19937_64 rng(1);
  for (double focal : {0.002, 0.005166, 0.02}) {
    auto c = default_sensor_config();
    c.focal_length = focal;
    const SensorModel m(c);
    std::uniform_real_distribution<double> frac(0.0, 0.999999);
    for (int i = 0; i < 20000; ++i) {
      const double r = frac(rng) * m.singular_radius();
      const double rho = m.range_from_radius(r);
      const double back = m.radius_from_range(rho);
      EXPECT_NEAR(back, r, 1e-12 * std::max(r, 1e-300)) << "r=" << r;
      // and the other way round, over ranges from millimetres to kilometres
      const double range = std::pow(10.0, -3 + 6 * frac(rng));
      EXPECT_NEAR(m.range_from_radius(m.radius_from_range(range)), range, 1e-9 * range);
    }
  }
}

TEST(SensorModel, MonotonicProperty) {
  const auto m = paper_model();
  double previous = -1;
  for (int i = 0; i < 10000; ++i) {
    const double r = m.singular_radius() * i / 10000.0;
    const double rho = m.range_from_radius(r);
    EXPECT_GT(rho, previous);
    previous = rho;
  }
}

TEST(SensorModel, SingularityIsADomainError) {
  const auto m = paper_model();
  EXPECT_THROW(m.range_from_radius(m.singular_radius()), DomainError);
  EXPECT_THROW(m.range_from_radius(2 * m.singular_radius()), DomainError);
  EXPECT_THROW(m.range_from_radius(-1e-3), DomainError);
  EXPECT_THROW(m.range_from_radius(std::nan("")), DomainError);
  EXPECT_THROW(m.radius_from_range(-1.0), DomainError);
  EXPECT_THROW(m.radius_from_range(INFINITY), DomainError);
  EXPECT_LT(m.radius_from_range(1e12), m.singular_radius());
  EXPECT_THROW(m.range_derivative(m.singular_radius()), DomainError);
}

TEST(SensorModel, DomainErrorsPrintFarValuesAsNumbers) {
  const auto m = paper_model();
  const auto message = [](auto&& call) {
    try {
      call();
    } catch (const DomainError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message([&] { m.range_from_radius(1e300); }),
              ::testing::HasSubstr("radius 1e+300 m is outside"));
  EXPECT_THAT(message([&] { m.radius_from_range(-INFINITY); }), ::testing::HasSubstr("range -inf m must be"));
  EXPECT_THAT(message([&] { m.range_derivative(-1e300); }), ::testing::HasSubstr("radius -1e+300 m is at"));
}

TEST(SensorModel, AnalyticDerivativeMatchesNumeric) {
  const auto m = paper_model();
  for (double frac : {0.0, 0.1, 0.4, 0.7, 0.9, 0.97}) {
    const double r = frac * m.singular_radius();
    const double h = 1e-7 * m.singular_radius();
    const double numeric = (m.range_from_radius(r + h) - m.range_from_radius(std::max(0.0, r - h))) /
                           (r + h - std::max(0.0, r - h));
    EXPECT_NEAR(m.range_derivative(r), numeric, 1e-5 * numeric) << frac;
  }
}

TEST(SensorModel, RangeSigmaPropagation) {
  const auto m = paper_model();
  const double r_px = 700;
  const double p = m.effective_pixel();
  const double expected = m.range_derivative(r_px * p) * 0.05 * p;
  EXPECT_NEAR(m.range_sigma(r_px, 0.05), expected, 1e-15);
  // Against a finite difference of the pixel-radius model.
  const double numeric =
      (m.range_from_pixel_radius(r_px + 0.05) - m.range_from_pixel_radius(r_px - 0.05)) / 2;
  EXPECT_NEAR(m.range_sigma(r_px, 0.05), numeric, 1e-4 * numeric);
}

TEST(SensorModel, PixelPointRoundTrip) {
  const auto m = paper_model();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 2319), v(0, 1727);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d px(u(rng), v(rng));
    const double r = ((px - m.config().center) * m.effective_pixel()).norm();
    if (2 * m.curvature() * r >= 0.999) continue;
    const Eigen::Vector3d point = m.pixel_to_point(px);
    EXPECT_DOUBLE_EQ(point.z(), -m.baseline());
    EXPECT_LT((m.point_to_pixel(point) - px).norm(), 1e-8);
  }
  // The angle follows docs/model.md: phi grows from +u towards +v.
  const Eigen::Vector3d along_v = m.pixel_to_point(m.config().center + Eigen::Vector2d(0, 100));
  EXPECT_NEAR(along_v.x(), 0, 1e-12);
  EXPECT_GT(along_v.y(), 0);
}

TEST(SensorModel, BatchMatchesScalarAndMarksInvalid) {
  const auto m = paper_model();
  const double singular_px = m.singular_radius() / m.effective_pixel();
  std::vector<double> radii = {0, 100, 500, 863.9, singular_px, singular_px + 10, -5};
  std::vector<double> ranges(radii.size());
  EXPECT_EQ(m.ranges_from_pixel_radii(radii, ranges), 3u);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(ranges[i], m.range_from_pixel_radius(radii[i]));
  EXPECT_TRUE(std::isnan(ranges[4]) && std::isnan(ranges[5]) && std::isnan(ranges[6]));

  std::vector<Eigen::Vector2d> pixels = {{500, 400}, {1159.5, 863.5}, {1700, 1200}};
  std::vector<Eigen::Vector3d> points(pixels.size());
  EXPECT_EQ(m.pixels_to_points(pixels, points), 0u);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    EXPECT_LT((points[i] - m.pixel_to_point(pixels[i])).norm(), 1e-12);
  }
}

TEST(SensorModel, Eq11EqualsEq10) {
  const auto m = paper_model();
  const double half_diag = m.effective_pixel() * std::numbers::sqrt2 / 2;
  for (double r : {1e-3, 4e-3, 8.064e-3}) {
    const double eq10 = m.range_from_radius(r + half_diag) - m.range_from_radius(r);
    EXPECT_NEAR(m.quantization_range_error(r), eq10, 1e-9 * eq10);
  }
}

TEST(SensorModel, QuantizationAtMaxRangeIsThePaperSpec) {
  // With the paper's design (a = 48.22, b = 756.9 mm) the bound at 3 m is 10 mm.
  const auto m = paper_model();
  EXPECT_NEAR(m.quantization_range_error_at_range(3.0), 0.010, 2e-5);
  // The bound grows with range.
  EXPECT_LT(m.quantization_range_error_at_range(1.0), m.quantization_range_error_at_range(2.0));
}

TEST(SensorModel, AngularBound) {
  const auto m = paper_model();
  const double r = m.radius_from_range(3.0);
  const double worst = m.max_quantization_angle_error(r);
  for (int i = 0; i < 360; ++i) {
    const double theta = i * std::numbers::pi / 180;
    EXPECT_LE(std::abs(m.quantization_angle_error(r, theta)), worst + 1e-15);
  }
  // Small angle: p' sqrt(2) / (2 r).
  EXPECT_NEAR(worst, m.effective_pixel() * std::numbers::sqrt2 / (2 * r), 1e-3 * worst);
}

TEST(SensorModel, FanAndRays) {
  const auto m = paper_model();
  EXPECT_DOUBLE_EQ(m.ray_angle(512), std::numbers::pi / 2);
  EXPECT_TRUE(m.in_fan(0.0));
  EXPECT_TRUE(m.in_fan(-std::numbers::pi / 4));
  EXPECT_TRUE(m.in_fan(std::numbers::pi));
  EXPECT_FALSE(m.in_fan(3 * std::numbers::pi / 2));  // 270 deg: the dead sector
  EXPECT_FALSE(m.in_fan(-std::numbers::pi / 2));
}
