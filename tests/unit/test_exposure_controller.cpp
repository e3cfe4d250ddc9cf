// SPDX-License-Identifier: BSD-3-Clause
// The exposure controller against a simulated line: peaks whose intensity is the ray's
// reflectivity times exposure times gain, clipped at full scale, lost below a threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/exposure_controller.hpp"
#include "omniprof/core/exposure_merge.hpp"

using namespace omniprof;

namespace {

constexpr int kFullScale = 255;
constexpr int kRays = 400;
constexpr double kThreshold = 20;

/// Grey levels per microsecond of each ray (before gain).
struct Line {
  std::vector<double> response = std::vector<double>(kRays, 0.2);  // 0.2 / us: 1000 us -> 200 grey
  double noise = 0;                                                // relative, per peak
};

Profile take(const Line& line, const ExposureSetting& s, std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Profile p;
  p.rays_total = kRays;
  p.rays_in_fan = kRays;
  p.frame.exposure_us = s.exposure_us;
  p.frame.gain_db = s.gain_db;
  for (int r = 0; r < kRays; ++r) {
    double value =
        line.response[static_cast<std::size_t>(r)] * exposure_brightness(s) * (1 + line.noise * gauss(rng));
    if (value < kThreshold) continue;
    Peak peak;
    peak.ray = r;
    peak.saturated = value >= kFullScale;
    peak.intensity = static_cast<float>(std::min<double>(value, kFullScale));
    p.peaks.push_back(peak);
  }
  p.rays_with_peak = static_cast<int>(p.peaks.size());
  return p;
}

struct Loop {
  ExposureControlConfig config;
  ExposureLimits limits{1, 100000, 0, 0};
  Line line;
  std::mt19937 rng{7};
  std::vector<float> scratch;

  /// Runs `frames` frames with the measure arriving `delay` frames late; returns each frame's setting.
  std::vector<ExposureSetting> run(ExposureSetting start, int frames, int delay = 0) {
    ExposureController controller(config, limits, start);
    std::deque<Profile> in_flight;
    std::vector<ExposureSetting> taken;
    ExposureSetting command = controller.current();
    for (int k = 0; k < frames; ++k) {
      taken.push_back(command);
      in_flight.push_back(take(line, command, rng));
      if (static_cast<int>(in_flight.size()) > delay) {
        const Profile p = std::move(in_flight.front());
        in_flight.pop_front();
        command = controller.update(measure_line(p, kFullScale, config, scratch),
                                    {p.frame.exposure_us, p.frame.gain_db});
      }
    }
    return taken;
  }

  double level(const ExposureSetting& s) {
    Line quiet = line;
    quiet.noise = 0;
    return measure_line(take(quiet, s, rng), kFullScale, config, scratch).level;
  }
};

}  // namespace

TEST(ExposureController, ConvergesFromTenTimesTooLongAndTooShort) {
  Loop loop;
  loop.config.mode = ExposureMode::Auto;
  const double ideal = loop.config.target * kFullScale / 0.2;  // 1062.5 us
  for (const double start : {10 * ideal, ideal / 10}) {
    const auto settings = loop.run({start, 0}, 12);
    EXPECT_NEAR(settings.back().exposure_us / ideal, 1.0, 0.06) << "from " << start;
    EXPECT_LE(loop.level(settings.back()), 1.0);
  }
}

TEST(ExposureController, NoOvershootFromBelowEvenWithLatency) {
  Loop loop;
  const double ideal = loop.config.target * kFullScale / 0.2;
  for (const int delay : {0, 1, 3}) {
    const auto settings = loop.run({ideal / 8, 0}, 30, delay);
    for (const auto& s : settings) EXPECT_LE(s.exposure_us, ideal * 1.06) << "delay " << delay;
    EXPECT_NEAR(settings.back().exposure_us / ideal, 1.0, 0.06) << "delay " << delay;
  }
}

TEST(ExposureController, StaysWithinTheRangeAndTheFramePeriod) {
  Loop loop;
  loop.config.min_us = 50;
  loop.config.max_us = 400;
  loop.limits.max_us = 300;                // a frame period of 300 us caps the configured maximum
  loop.line.response.assign(kRays, 0.15);  // needs 1445 us: more than the range allows
  const auto settings = loop.run({100, 0}, 40);
  for (const auto& s : settings) {
    EXPECT_GE(s.exposure_us, 50);
    EXPECT_LE(s.exposure_us, 300);
  }
  EXPECT_DOUBLE_EQ(settings.back().exposure_us, 300);
  loop.line.response.assign(kRays, 500);  // far too bright even at the minimum
  EXPECT_DOUBLE_EQ(loop.run({200, 0}, 40).back().exposure_us, 50);
}

TEST(ExposureController, GainTakesOverOnlyAtMaximumExposure) {
  Loop loop;
  loop.config.max_us = 500;
  loop.config.max_gain_db = 12;
  loop.limits.max_gain_db = 24;
  loop.line.response.assign(kRays, 0.2);  // needs 1062 us: 500 us and +6.6 dB
  const auto settings = loop.run({100, 0}, 20);
  for (const auto& s : settings) {
    if (s.gain_db > 0) EXPECT_DOUBLE_EQ(s.exposure_us, 500);
  }
  EXPECT_NEAR(exposure_brightness(settings.back()), loop.config.target * kFullScale / 0.2, 60);
  loop.line.response.assign(kRays, 1.0);  // brighter: gain back to its minimum first
  const auto down = loop.run(settings.back(), 20);
  EXPECT_DOUBLE_EQ(down.back().gain_db, 0);
  EXPECT_LT(down.back().exposure_us, 500);
}

TEST(ExposureController, NoisyMeasureKeepsASteadySetting) {
  Loop loop;
  loop.line.noise = 0.05;
  const double ideal = loop.config.target * kFullScale / 0.2;
  const auto settings = loop.run({ideal, 0}, 200);
  double worst = 0;
  for (std::size_t k = 20; k < settings.size(); ++k)
    worst = std::max(worst, std::abs(std::log(settings[k].exposure_us / ideal)));
  // Per-peak noise averages over the percentile; the setting wanders by a few percent at most.
  EXPECT_LT(worst, std::log(1.12));
}

TEST(ExposureController, SaturatedLineStepsDownFast) {
  Loop loop;
  const double ideal = loop.config.target * kFullScale / 0.2;
  const auto settings = loop.run({40 * ideal, 0}, 10);
  EXPECT_NEAR(settings.back().exposure_us / ideal, 1.0, 0.06);
  EXPECT_LE(loop.level(settings.back()), loop.config.target * 1.06);
}

TEST(ExposureController, LostLineSearchesTheRangeSlowlyAndRecovers) {
  Loop loop;
  loop.config.min_us = 10;
  loop.config.max_us = 10000;
  loop.line.response.assign(kRays, 0);  // no line at all
  ExposureController controller(loop.config, loop.limits, {1000, 0});
  std::vector<float> scratch;
  const Profile dark = take(loop.line, {1000, 0}, loop.rng);
  double low = 1e9, high = 0, previous = 1000;
  for (int k = 0; k < 60; ++k) {
    const ExposureSetting s =
        controller.update(measure_line(dark, kFullScale, loop.config, scratch), {1000, 0});
    EXPECT_TRUE(controller.searching());
    EXPECT_LE(std::max(s.exposure_us / previous, previous / s.exposure_us),
              loop.config.search_factor * (1 + 1e-9));
    low = std::min(low, s.exposure_us);
    high = std::max(high, s.exposure_us);
    previous = s.exposure_us;
  }
  EXPECT_DOUBLE_EQ(high, 10000);  // swept up to the top, back down to the bottom, never beyond
  EXPECT_DOUBLE_EQ(low, 10);
  // The line comes back: the proportional law takes over from the frame's own exposure.
  loop.line.response.assign(kRays, 0.2);
  const ExposureSetting s = controller.update(
      measure_line(take(loop.line, {2000, 0}, loop.rng), kFullScale, loop.config, scratch), {2000, 0});
  EXPECT_FALSE(controller.searching());
  EXPECT_LT(s.exposure_us, 2000);
}

TEST(ExposureController, MeasureUsesTheReferenceRegion) {
  ExposureControlConfig config;
  Line line;
  for (int r = 0; r < kRays; ++r) line.response[static_cast<std::size_t>(r)] = r < 100 ? 1.0 : 0.1;
  std::mt19937 rng(1);
  std::vector<float> scratch;
  const Profile p = take(line, {300, 0}, rng);  // rays 0-99 saturate, the others 30 grey
  const LineMeasure all = measure_line(p, kFullScale, config, scratch);
  EXPECT_NEAR(all.saturated_share, 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(all.peak_share, 1.0);
  config.ray_begin = 200;
  config.ray_end = 400;
  const LineMeasure region = measure_line(p, kFullScale, config, scratch);
  EXPECT_DOUBLE_EQ(region.saturated_share, 0);
  EXPECT_NEAR(region.level, 30.0 / kFullScale, 1e-6);
  EXPECT_EQ(region.rays, 200);
}

TEST(ExposureController, BadConfigNamesTheKey) {
  ExposureControlConfig config;
  config.target = 1.5;
  try {
    validate(config);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "exposure.target");
  }
  config = {};
  config.min_us = 500;
  config.max_us = 100;
  EXPECT_THROW(validate(config), ConfigError);
  config = {};
  config.loop_gain = 2;
  EXPECT_THROW(validate(config), ConfigError);
  config = {};
  config.min_us = 2e6;
  config.max_us = 3e6;
  EXPECT_THROW(ExposureController(config, ExposureLimits{1, 1000, 0, 0}, {}), ConfigError);
  EXPECT_THROW(parse_exposure_mode("sometimes"), ConfigError);
  EXPECT_EQ(parse_exposure_mode("multiple"), ExposureMode::Multiple);
}

TEST(ExposureCycle, GeometricOverTheRangeOrAsGiven) {
  ExposureControlConfig config;
  config.min_us = 100;
  config.max_us = 10000;
  config.cycle_length = 3;
  const auto cycle = exposure_cycle(config, {1, 5000, 0, 0});
  ASSERT_EQ(cycle.size(), 3u);
  EXPECT_NEAR(cycle[0], 100, 1e-9);
  EXPECT_NEAR(cycle[1], std::sqrt(100.0 * 5000.0), 1e-6);  // the frame period caps the top
  EXPECT_NEAR(cycle[2], 5000, 1e-9);
  config.cycle_us = {300, 200};
  EXPECT_THROW(exposure_cycle(config, {}), ConfigError);
}

TEST(ExposureMerge, LowestUnsaturatedExposureWinsPerRay) {
  Line line;
  for (int r = 0; r < kRays; ++r)
    line.response[static_cast<std::size_t>(r)] = r < 200 ? 2.0 : 0.02;  // white | black
  std::mt19937 rng(3);
  const Profile short_exposure = take(line, {100, 0}, rng);   // white 200 grey, black lost
  const Profile long_exposure = take(line, {10000, 0}, rng);  // white saturated, black 200 grey
  const Profile* cycle[] = {&long_exposure, &short_exposure};
  Profile merged;
  merge_exposures(cycle, merged);
  ASSERT_EQ(merged.rays_with_peak, kRays);
  EXPECT_EQ(merged.saturated, 0);
  EXPECT_EQ(merged.frame.exposure_us, 10000);  // the cycle's first frame
  for (const Peak& p : merged.peaks) EXPECT_NEAR(p.intensity, 200, 1e-3) << p.ray;
  // Saturated at every exposure: the lowest exposure's peak, still flagged.
  line.response.assign(kRays, 100);
  const Profile a = take(line, {100, 0}, rng), b = take(line, {200, 0}, rng);
  const Profile* both[] = {&b, &a};
  merge_exposures(both, merged);
  EXPECT_EQ(merged.saturated, kRays);
  EXPECT_THROW(merge_exposures(std::span<const Profile* const>{}, merged), ConfigError);
}
