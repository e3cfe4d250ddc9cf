// SPDX-License-Identifier: BSD-3-Clause
// The centring's window sums (core/src/peak_centre.hpp) against the sums taken sample by
// sample: the inner samples' sums come with the background fit, and a step adds the edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "peak_centre.hpp"

namespace omniprof::extraction {
namespace {

// The sums as one loop over every sample of [c - h, c + h] computes them, each with the
// fraction of its cell inside the window, minus the straight background through the
// means of the nb samples either side.
struct Reference {
  double m0 = 0;
  double centroid = 0;
  double spread = 0;
  double moment = 0;
  double noise = 0;
  double slope_sigma = 0;
};

Reference by_sample(const std::vector<float>& x, int begin, int end, double c, double h, int nb) {
  const double a = c - h;
  const double b = c + h;
  const int ka = static_cast<int>(std::ceil(a - 0.5));
  const int kb = static_cast<int>(std::floor(b + 0.5));
  double sl = 0, sr = 0, pl = 0, pr = 0;
  int nl = 0, nr = 0;
  const auto side = [&](int k, double& sum, double& positions, int& count) {
    if (k < begin || k >= end) return;
    sum += x[k];
    positions += k;
    ++count;
  };
  for (int j = 1; j <= nb; ++j) {
    side(ka - j, sl, pl, nl);
    side(kb + j, sr, pr, nr);
  }
  double offset = (sl + sr) / (nl + nr);
  double slope = 0;
  if (nl > 0 && nr > 0) {
    slope = (sr / nr - sl / nl) / (pr / nr - pl / nl);
    offset = sl / nl - slope * (pl / nl);
  }
  Reference out;
  // The background samples' scatter about their side's mean, in a second pass.
  double ss = 0;
  for (int j = 1; j <= nb; ++j) {
    if (ka - j >= begin && ka - j < end) ss += std::pow(x[ka - j] - sl / nl, 2);
    if (kb + j >= begin && kb + j < end) ss += std::pow(x[kb + j] - sr / nr, 2);
  }
  const int dof = nl + nr - (nl > 0) - (nr > 0);
  out.noise = dof > 0 ? std::sqrt(ss / dof) : 0.0;
  if (nl > 0 && nr > 0) out.slope_sigma = std::sqrt(1.0 / nl + 1.0 / nr) / (pr / nr - pl / nl);
  double m1 = 0;
  for (int k = std::max(ka, begin); k <= std::min(kb, end - 1); ++k) {
    const double w = std::min(b, k + 0.5) - std::max(a, k - 0.5);
    if (w <= 0) continue;
    const double value = w * (x[k] - (offset + slope * k));
    out.m0 += value;
    m1 += value * k;
    out.spread += w * w * (k - c) * (k - c);
    out.moment += w * (k - c) * (k - c);
  }
  out.centroid = m1 / out.m0;
  return out;
}

// A ray along row 1 of an image whose samples are its pixels exactly (no interpolation).
struct Row {
  static constexpr int kWidth = 200;
  std::vector<std::uint8_t> image = std::vector<std::uint8_t>(3 * kWidth);
  std::vector<float> values = std::vector<float>(kWidth);
  std::vector<float> buffer = std::vector<float>(kWidth);
  Pixels<std::uint8_t> px{image.data(), kWidth, kWidth, 3};

  explicit Row(std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> noise(0, 12);
    for (int k = 0; k < kWidth; ++k) {
      // A background ramp and a line of sigma 2.5 px at 97.3, the pixels whole numbers.
      const double line = 180 * std::exp(-0.5 * std::pow((k - 97.3) / 2.5, 2));
      const int v = std::min(255, static_cast<int>(10 + 0.2 * k + line) + noise(rng));
      image[kWidth + k] = static_cast<std::uint8_t>(v);
      values[k] = static_cast<float>(v);
    }
  }
  RaySamples<std::uint8_t> ray(int begin, int end) {
    return RaySamples<std::uint8_t>(px, buffer.data(), 0.0F, 1.0F, 0.0F, 1.0F, 0.0F, begin, end);
  }
};

void expect_same(const WindowSums& got, const Reference& want) {
  const double scale = std::abs(want.m0) + 1;
  EXPECT_NEAR(got.m0, want.m0, 1e-9 * scale);
  EXPECT_NEAR(got.centroid, want.centroid, 1e-9);
  EXPECT_NEAR(got.spread, want.spread, 1e-9 * (want.spread + 1));
  EXPECT_NEAR(got.moment, want.moment, 1e-9 * (want.moment + 1));
  EXPECT_NEAR(got.noise, want.noise, 1e-9 * (want.noise + 1));
  EXPECT_NEAR(got.slope_sigma, want.slope_sigma, 1e-12);
}

TEST(PeakCentre, WindowSumsEqualTheSumsTakenSampleBySample) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> centre(92, 103);
  std::uniform_real_distribution<double> half(1.5, 16);
  std::uniform_real_distribution<double> nudge(-0.45, 0.45);
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    Row row(seed);
    RaySamples<std::uint8_t> ray = row.ray(0, Row::kWidth);
    for (int trial = 0; trial < 50; ++trial) {
      const double h = half(rng);
      double c = centre(rng);
      BackgroundFit fit;
      WindowSums sums;
      // A step from a fresh fit, then steps that may keep the window's samples (and reuse
      // the fit's inner sums) or move it by one.
      for (int step = 0; step < 4; ++step, c += nudge(rng)) {
        const Reference want = by_sample(row.values, 0, Row::kWidth, c, h, 6);
        // A window off the line can hold less than its background: no centre, the same sums.
        EXPECT_EQ(window_sums(ray, c, h, 6, fit, sums), want.m0 > 0) << "c " << c << " h " << h;
        expect_same(sums, want);
      }
    }
  }
}

TEST(PeakCentre, WindowSumsAtTheEndsOfTheRayCountOnlyItsSamples) {
  Row row(3);
  // The ray holds samples [90, 110): windows reaching past either end, and background
  // sides with fewer than nb samples or none.
  RaySamples<std::uint8_t> ray = row.ray(90, 110);
  for (const double c : {92.2, 93.9, 97.3, 104.6, 107.5}) {
    for (const double h : {1.5, 3.7, 6.0, 9.2}) {
      BackgroundFit fit;
      WindowSums sums;
      const Reference want = by_sample(row.values, 90, 110, c, h, 6);
      if (!window_sums(ray, c, h, 6, fit, sums)) {
        EXPECT_LE(want.m0, 0) << "c " << c << " h " << h;
        continue;
      }
      expect_same(sums, want);
    }
  }
}

TEST(PeakCentre, SumsOfIntegersAndTheirSquares) {
  for (int a = 0; a <= 40; ++a) {
    for (int b = a - 1; b <= 60; ++b) {
      double s = 0, q = 0;
      for (int k = a; k <= b; ++k) {
        s += k;
        q += static_cast<double>(k) * k;
      }
      EXPECT_EQ(sum_of(a, b), s) << a << ".." << b;
      EXPECT_EQ(sum_of_squares(a, b), q) << a << ".." << b;
    }
  }
}

TEST(PeakCentre, FloorAndCeilToInt) {
  for (const double x : {-3.5, -3.0, -2.999, -0.5, -0.0, 0.0, 0.25, 1.0, 1.5, 7.999999, 1e6 + 0.5}) {
    EXPECT_EQ(floor_to_int(x), static_cast<int>(std::floor(x))) << x;
    EXPECT_EQ(ceil_to_int(x), static_cast<int>(std::ceil(x))) << x;
  }
}

}  // namespace
}  // namespace omniprof::extraction
