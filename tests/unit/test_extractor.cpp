// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/extract_batch.hpp"
#include "omniprof/core/extractor.hpp"
#include "synthetic_frame.hpp"

namespace omniprof {
namespace {

using test::RingLine;
using test::SyntheticFrameSpec;

SensorConfig sensor_for(const SyntheticFrameSpec& spec, double r_min, double r_max, double threshold = 20) {
  SensorConfig c = default_sensor_config(spec.width, spec.height);
  c.center = {spec.cx, spec.cy};
  c.extraction.r_min = r_min;
  c.extraction.r_max = r_max;
  c.extraction.threshold = threshold;
  return c;
}

double ray_phi(const Profile& p, const Peak& peak) {
  return 2.0 * std::numbers::pi * peak.ray / p.rays_total;
}

struct ErrorStats {
  double mean_abs = 0;
  double mean = 0;
  std::array<double, 4> phase_bias{};  // mean error by the fractional part of the true radius
  int count = 0;
};

ErrorStats errors(const Profile& p, const RingLine& line) {
  ErrorStats s;
  std::array<int, 4> n{};
  for (const Peak& peak : p.peaks) {
    const double truth = line.radius(ray_phi(p, peak));
    const double e = peak.radius - truth;
    s.mean_abs += std::abs(e);
    s.mean += e;
    const int bin = std::min(3, static_cast<int>(4 * (truth - std::floor(truth))));
    s.phase_bias[bin] += e;
    ++n[bin];
    ++s.count;
  }
  if (s.count > 0) {
    s.mean_abs /= s.count;
    s.mean /= s.count;
  }
  for (int b = 0; b < 4; ++b) s.phase_bias[b] = n[b] > 0 ? s.phase_bias[b] / n[b] : 0.0;
  return s;
}

void expect_accurate(const Profile& p, const RingLine& line, double max_mean_abs, double max_bias) {
  const ErrorStats s = errors(p, line);
  EXPECT_GT(s.count, p.rays_in_fan * 95 / 100) << "peaks found";
  EXPECT_LE(s.mean_abs, max_mean_abs);
  for (double b : s.phase_bias) EXPECT_LE(std::abs(b), max_bias) << "bias in a subpixel phase bin";
}

// Issue 14's bound for clean frames, on the frame docs/performance.md times: the default
// sensor (2320 x 1728, 2048 rays, threshold 20), a line of sigma 2 px and 150 grey levels
// over 5, noise sigma 2, the lens' saturated self-reflection inside r_min; four noise seeds.
TEST(Extractor, TheBenchmarkRingStaysWithinTwoHundredthsOfAPixel) {
  const SensorConfig sensor = default_sensor_config(2320, 1728);
  double sum = 0;
  int count = 0;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const SyntheticFrameSpec spec = test::benchmark_ring(sensor.camera.width, sensor.camera.height,
                                                         sensor.center.x(), sensor.center.y(), seed);
    const Frame frame = test::render_synthetic(spec);
    const Profile p = Extractor(sensor).extract(frame.view());
    EXPECT_EQ(p.rays_with_peak, p.rays_in_fan) << "seed " << seed;
    const ErrorStats e = errors(p, spec.lines[0]);
    sum += e.mean_abs * e.count;
    count += e.count;
  }
  std::printf("benchmark ring: mean absolute radius error %.4f px over %d rays\n", sum / count, count);
  EXPECT_LE(sum / count, 0.02);
}

class GaussianLine : public ::testing::TestWithParam<double> {};

TEST_P(GaussianLine, Mono8MeetsTheAccuracyTarget) {
  SyntheticFrameSpec spec;
  spec.lines = {test::wavy_ring(180.0, GetParam())};
  const Frame frame = render_synthetic(spec);
  const Extractor ex(sensor_for(spec, 40, 235));
  const Profile p = ex.extract(frame.view());
  EXPECT_EQ(p.rays_total, 2048);
  EXPECT_EQ(p.rays_in_fan, 1537);  // [-45, 225] degrees, both ends included
  expect_accurate(p, spec.lines[0], 0.03, 0.01);
  EXPECT_EQ(p.ambiguous, 0);
  EXPECT_EQ(p.saturated, 0);
  EXPECT_EQ(p.rays_with_peak + p.rays_without_peak, p.rays_in_fan);
}

TEST_P(GaussianLine, Mono16At12BitsScaledAlike) {
  SyntheticFrameSpec spec;
  spec.bit_depth = 12;
  spec.scale = 16.0;
  spec.row_padding = 6;
  spec.seed = 7;
  spec.lines = {test::wavy_ring(180.0, GetParam())};
  const Frame frame = render_synthetic(spec);
  ExtractorOptions opt;
  opt.noise_sigma = 32.0;
  const Extractor ex(sensor_for(spec, 40, 235, 20.0 * 16.0), opt);
  const Profile p = ex.extract(frame.view());
  expect_accurate(p, spec.lines[0], 0.03, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Sigmas, GaussianLine, ::testing::Values(1.0, 1.5, 2.0, 3.0));

TEST(Extractor, SigmaPredictsTheScatter) {
  SyntheticFrameSpec spec;
  spec.lines = {test::wavy_ring(180.0, 2.0)};
  const Frame frame = render_synthetic(spec);
  const Profile p = Extractor(sensor_for(spec, 40, 235)).extract(frame.view());
  double sq = 0;
  double predicted = 0;
  for (const Peak& peak : p.peaks) {
    const double e = peak.radius - spec.lines[0].radius(ray_phi(p, peak));
    sq += e * e;
    predicted += peak.sigma;
    EXPECT_GT(peak.width, 4.0F);
    EXPECT_NEAR(peak.intensity, 145.0F, 25.0F);
    EXPECT_GT(peak.sum, 300.0F);
  }
  const double rms = std::sqrt(sq / p.peaks.size());
  predicted /= p.peaks.size();
  // Bilinear sampling averages neighbouring pixels' noise, so sigma is an upper bound.
  EXPECT_GT(predicted, 0.8 * rms);
  EXPECT_LT(predicted, 4.0 * rms);
}

TEST(Extractor, SaturatedFlatTopIsFlaggedAndCentred) {
  SyntheticFrameSpec spec;
  spec.lines = {test::wavy_ring(180.0, 2.0, 900.0)};  // clips to a flat top several pixels wide
  const Frame frame = render_synthetic(spec);
  const Profile p = Extractor(sensor_for(spec, 40, 235)).extract(frame.view());
  expect_accurate(p, spec.lines[0], 0.1, 0.1);
  EXPECT_GT(p.saturated, p.rays_with_peak * 9 / 10);
  EXPECT_EQ(p.saturated, static_cast<int>(std::count_if(p.peaks.begin(), p.peaks.end(),
                                                        [](const Peak& k) { return k.saturated; })));
}

TEST(Extractor, AmbientGradientDoesNotShiftTheLine) {
  SyntheticFrameSpec spec;
  spec.gradient_u = 0.05;  // 5 to 37 grey levels across the frame, above the threshold on the right
  spec.gradient_v = -0.01;
  spec.background = 10.0;
  spec.lines = {test::wavy_ring(180.0, 2.0)};
  const Frame frame = render_synthetic(spec);
  const Profile p = Extractor(sensor_for(spec, 40, 235, 45)).extract(frame.view());
  expect_accurate(p, spec.lines[0], 0.035, 0.015);
}

// The line of a dark frame, with `texture(u, v)` (0: keep the dark frame's pixel) everywhere
// but an annulus around the line: the peaks must come out exactly as on the dark frame.
template <typename Texture>
void expect_the_dark_frames_peaks(const Texture& texture) {
  SyntheticFrameSpec spec;
  spec.width = 2320;
  spec.height = 1728;
  spec.cx = 1159.5;
  spec.cy = 863.5;
  spec.lines = {test::wavy_ring(600.0, 2.0)};
  const Frame dark = render_synthetic(spec);
  const FrameView& d = dark.view();
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(d.width) * d.height);
  for (int v = 0; v < d.height; ++v) {
    for (int u = 0; u < d.width; ++u) {
      const double r = std::hypot(u - spec.cx, v - spec.cy);
      const auto i = static_cast<std::size_t>(v) * d.width + u;
      const std::uint8_t t = texture(u, v);
      pixels[i] = (r > 540 && r < 660) || t == 0 ? d.row8(v)[u] : t;
    }
  }
  FrameView layout = d;
  layout.stride = d.width;
  const Frame bright(std::move(pixels), layout, {});
  const Extractor extractor(sensor_for(spec, 60, 860));
  const Profile a = extractor.extract(dark.view());
  const Profile b = extractor.extract(bright.view());
  ASSERT_GT(a.peaks.size(), static_cast<std::size_t>(a.rays_in_fan * 95 / 100));
  ASSERT_EQ(a.peaks.size(), b.peaks.size());
  for (std::size_t i = 0; i < a.peaks.size(); ++i) {
    EXPECT_EQ(a.peaks[i].ray, b.peaks[i].ray);
    EXPECT_EQ(a.peaks[i].radius, b.peaks[i].radius);
    EXPECT_EQ(a.peaks[i].intensity, b.peaks[i].intensity);
  }
}

TEST(Extractor, FrameBrightAlmostEverywhereGivesTheSamePeaksAsADarkOne) {
  // Lit far and wide (a lamp, a test pattern): every ray is sampled whole from the start.
  expect_the_dark_frames_peaks(
      [](int u, int v) { return static_cast<std::uint8_t>(100 + (7 * u + 3 * v) % 50); });
}

TEST(Extractor, FrameDottedEverywhereGivesTheSamePeaksAsADarkOne) {
  // Few bright pixels (1 in 7 columns) but in every scan block: not lit widely enough to be
  // sampled whole at once, the block map runs into its budget part-way and then is.
  expect_the_dark_frames_peaks([](int u, int) { return static_cast<std::uint8_t>(u % 7 == 0 ? 120 : 0); });
}

TEST(Extractor, CentralSelfReflectionIsIgnored) {
  SyntheticFrameSpec spec;
  spec.spot_radius = 55.0;  // ends 5 px inside r_min, its blur reaches past it
  spec.spot_level = 250.0;
  spec.lines = {test::wavy_ring(180.0, 1.5)};
  const Frame frame = render_synthetic(spec);
  const Profile p = Extractor(sensor_for(spec, 58, 235)).extract(frame.view());
  expect_accurate(p, spec.lines[0], 0.03, 0.01);
  EXPECT_EQ(p.ambiguous, 0);
}

TEST(Extractor, SecondWeakerReflectionSelection) {
  SyntheticFrameSpec spec;
  const RingLine main = test::wavy_ring(150.0, 2.0);
  RingLine ghost = test::wavy_ring(200.0, 2.0, 60.0);
  spec.lines = {main, ghost};
  const Frame frame = render_synthetic(spec);
  const SensorConfig sensor = sensor_for(spec, 40, 235);

  const Profile strongest = Extractor(sensor).extract(frame.view());
  expect_accurate(strongest, main, 0.03, 0.01);
  EXPECT_GT(strongest.ambiguous, strongest.rays_with_peak * 9 / 10);

  ExtractorOptions far;
  far.selection = PeakSelection::Farthest;
  expect_accurate(Extractor(sensor, far).extract(frame.view()), ghost, 0.05, 0.02);

  ExtractorOptions near;
  near.selection = PeakSelection::Nearest;
  expect_accurate(Extractor(sensor, near).extract(frame.view()), main, 0.03, 0.01);
}

// Eight rings on every ray, each farther from the next than a peak's samples and their
// background reach: more separate stretches of samples than a ray's buffer holds at once,
// so some are computed again. Whichever ring a selection picks is measured exactly as in
// a frame that holds that ring alone.
TEST(Extractor, EachOfManyRingsOnARayIsMeasuredAsWhenAlone) {
  SyntheticFrameSpec spec;
  spec.width = 1280;
  spec.height = 960;
  spec.cx = 639.5;
  spec.cy = 479.5;
  constexpr int kRings = 8;
  constexpr int kBrightest = 5;
  for (int i = 0; i < kRings; ++i) {
    spec.lines.push_back(test::wavy_ring(70.0 + 50.0 * i, 2.0, i == kBrightest ? 200.0 : 60.0 + 12.0 * i));
  }
  const SensorConfig sensor = sensor_for(spec, 40, 470);
  const Frame all = render_synthetic(spec);
  std::vector<Frame> alone;
  for (const RingLine& ring : spec.lines) {
    SyntheticFrameSpec one = spec;
    one.lines = {ring};
    alone.push_back(render_synthetic(one));
  }
  for (const PeakSelection selection : {PeakSelection::Nearest, PeakSelection::Farthest,
                                        PeakSelection::Strongest, PeakSelection::Continuity}) {
    ExtractorOptions options;
    options.selection = selection;
    const Extractor ex(sensor, options);
    const Profile p = ex.extract(all.view());
    EXPECT_EQ(p.rays_with_peak, p.rays_in_fan) << peak_selection_name(selection);
    std::vector<Profile> single;
    for (const Frame& f : alone) single.push_back(ex.extract(f.view()));
    int chosen[kRings] = {};
    for (const Peak& peak : p.peaks) {
      const int ring = std::clamp(static_cast<int>(std::lround((peak.radius - 70.0) / 50.0)), 0, kRings - 1);
      ++chosen[ring];
      const auto& q = single[static_cast<std::size_t>(ring)].peaks;
      const auto same = std::find_if(q.begin(), q.end(), [&](const Peak& o) { return o.ray == peak.ray; });
      ASSERT_NE(same, q.end()) << "ray " << peak.ray;
      EXPECT_EQ(peak.radius, same->radius) << "ray " << peak.ray << " ring " << ring;
      EXPECT_EQ(peak.sigma, same->sigma);
      EXPECT_EQ(peak.width, same->width);
      EXPECT_TRUE(peak.ambiguous);
    }
    // A ray keeps its four highest candidates (rings 4 to 7) and selects among them.
    const int expected = selection == PeakSelection::Nearest     ? 4
                         : selection == PeakSelection::Farthest  ? kRings - 1
                         : selection == PeakSelection::Strongest ? kBrightest
                                                                 : -1;
    if (expected >= 0) EXPECT_EQ(chosen[expected], p.rays_with_peak) << peak_selection_name(selection);
  }
}

TEST(Extractor, WeakerReflectionNearerThanTheLine) {
  SyntheticFrameSpec spec;
  const RingLine main = test::wavy_ring(190.0, 2.0);
  RingLine ghost = test::wavy_ring(120.0, 2.0, 80.0);
  spec.lines = {ghost, main};
  const Frame frame = render_synthetic(spec);
  const Profile p = Extractor(sensor_for(spec, 40, 235)).extract(frame.view());
  expect_accurate(p, main, 0.03, 0.01);
}

TEST(Extractor, AllBlackAndAllWhiteFramesYieldNoPeaks) {
  for (double level : {0.0, 255.0}) {
    SyntheticFrameSpec spec;
    spec.fill = level;
    const Frame frame = render_synthetic(spec);
    const Profile p = Extractor(sensor_for(spec, 40, 235)).extract(frame.view());
    EXPECT_EQ(p.rays_with_peak, 0) << level;
    EXPECT_EQ(p.rays_without_peak, p.rays_in_fan);
    EXPECT_TRUE(p.peaks.empty());
  }
}

// Hot pixels at full scale scattered over a noisy frame, on and off the line: a crest that
// was a hot pixel's is mended, and when nothing stands above the background after that,
// it is no peak (it once went on with a window of NaN width). Every peak reported is finite
// and inside the annulus, under each selection.
TEST(Extractor, HotPixelsGiveNoPeakOfTheirOwnAndNothingNonFinite) {
  SyntheticFrameSpec spec;
  spec.lines = {test::wavy_ring(140, 1.5)};
  const Frame frame = render_synthetic(spec);
  const FrameView& v = frame.view();
  std::vector<std::uint8_t> pixels(v.data, v.data + v.stride * v.height);
  std::uint32_t state = 12345;
  for (int i = 0; i < 4000; ++i) {
    state = state * 1664525U + 1013904223U;
    pixels[(state >> 8) % pixels.size()] = 255;
  }
  FrameView hot = v;
  hot.data = pixels.data();
  for (PeakSelection selection : {PeakSelection::Strongest, PeakSelection::Continuity}) {
    ExtractorOptions o;
    o.selection = selection;
    const Profile p = Extractor(sensor_for(spec, 40, 235), o).extract(hot);
    EXPECT_GT(p.rays_with_peak, p.rays_in_fan * 9 / 10);
    for (const Peak& peak : p.peaks) {
      ASSERT_TRUE(std::isfinite(peak.radius) && std::isfinite(peak.sigma) && std::isfinite(peak.width))
          << "ray " << peak.ray;
      EXPECT_GE(peak.radius, 40);
      EXPECT_LE(peak.radius, 235);
    }
  }
}

// Rays that begin inside a saturated patch (a lamp, a self-reflection at full scale): a run
// whose background is as high as its top is no peak, and nothing reported is non-finite
// (such a run's half-height crossing once came out as 0 / 0).
TEST(Extractor, RaysStartingInSaturationGiveNothingNonFinite) {
  for (double spot : {60.0, 90.0, 130.0}) {
    SyntheticFrameSpec spec;
    spec.lines = {test::wavy_ring(160, 2.0)};
    spec.spot_radius = spot;
    spec.spot_level = 255;
    const Frame frame = render_synthetic(spec);
    for (PeakSelection selection : {PeakSelection::Strongest, PeakSelection::Continuity}) {
      ExtractorOptions o;
      o.selection = selection;
      const Profile p = Extractor(sensor_for(spec, 40, 235), o).extract(frame.view());
      for (const Peak& peak : p.peaks) {
        ASSERT_TRUE(std::isfinite(peak.radius) && std::isfinite(peak.sigma) && std::isfinite(peak.width))
            << "spot " << spot << ", ray " << peak.ray;
      }
    }
  }
}

TEST(Extractor, PeakCutByTheImageEdgeIsNotReported) {
  SyntheticFrameSpec spec;
  spec.lines = {RingLine{[](double) { return 239.0; }, 2.0, 150.0}};  // crosses the top and bottom rows
  const Frame frame = render_synthetic(spec);
  const Profile p = Extractor(sensor_for(spec, 40, 300)).extract(frame.view());
  for (const Peak& peak : p.peaks) {
    EXPECT_NEAR(peak.radius, 239.0, 0.1) << "ray " << peak.ray;
  }
}

TEST(Extractor, TinyRoi) {
  for (int size : {1, 2, 3, 9}) {
    SyntheticFrameSpec spec;
    spec.width = size;
    spec.height = size;
    spec.cx = spec.cy = (size - 1) / 2.0;
    spec.lines = {RingLine{[](double) { return 3.0; }, 1.0, 150.0}};
    const Frame frame = render_synthetic(spec);
    SensorConfig s = sensor_for(spec, 0, 6);
    const Profile p = Extractor(s).extract(frame.view());
    EXPECT_EQ(p.rays_with_peak + p.rays_without_peak, p.rays_in_fan);
    for (const Peak& peak : p.peaks) {
      EXPECT_GE(peak.radius, 0.0);
      EXPECT_LE(peak.radius, 6.0);
    }
  }
}

TEST(Extractor, CentreAtTheEdgeAndOutside) {
  for (const std::array<double, 2> c :
       {std::array{0.0, 239.5}, std::array{639.0, 479.0}, std::array{320.0, 0.0}}) {
    SyntheticFrameSpec spec;
    spec.cx = c[0];
    spec.cy = c[1];
    spec.lines = {test::wavy_ring(180.0, 2.0)};
    const Frame frame = render_synthetic(spec);
    SensorConfig s = sensor_for(spec, 20, 400);
    s.fan_start_deg = 0;
    s.fan_end_deg = 360;
    const Profile p = Extractor(s).extract(frame.view());
    EXPECT_GT(p.rays_with_peak, 100) << c[0] << ", " << c[1];
    const ErrorStats e = errors(p, spec.lines[0]);
    EXPECT_LE(e.mean_abs, 0.05) << c[0] << ", " << c[1];
  }
}

TEST(Extractor, ZeroWidthFanProcessesOneRay) {
  SyntheticFrameSpec spec;
  spec.lines = {test::wavy_ring(180.0, 2.0)};
  const Frame frame = render_synthetic(spec);
  SensorConfig s = sensor_for(spec, 40, 235);
  s.fan_start_deg = s.fan_end_deg = 90.0;
  const Profile p = Extractor(s).extract(frame.view());
  EXPECT_EQ(p.rays_in_fan, 1);
  ASSERT_EQ(p.peaks.size(), 1U);
  EXPECT_EQ(p.peaks[0].ray, 512);
  EXPECT_NEAR(p.peaks[0].radius, spec.lines[0].radius(std::numbers::pi / 2), 0.1);
}

TEST(Extractor, FanLimitsTheRays) {
  SyntheticFrameSpec spec;
  spec.lines = {test::wavy_ring(180.0, 2.0)};
  const Frame frame = render_synthetic(spec);
  const Profile p = Extractor(sensor_for(spec, 40, 235)).extract(frame.view());
  for (const Peak& peak : p.peaks) {
    const double deg = peak.ray * 360.0 / 2048;
    EXPECT_TRUE(deg <= 225.0 || deg >= 315.0) << peak.ray;
  }
  EXPECT_TRUE(std::is_sorted(p.peaks.begin(), p.peaks.end(),
                             [](const Peak& a, const Peak& b) { return a.ray < b.ray; }));
}

TEST(Extractor, RejectsMismatchedFramesAndBadOptions) {
  SyntheticFrameSpec spec;
  const Frame frame = render_synthetic(spec);
  SensorConfig s = sensor_for(spec, 40, 235);
  s.camera.width = 641;
  const Extractor ex(s);
  try {
    ex.extract(frame.view());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "camera");
  }
  FrameView broken = frame.view();
  broken.stride = 10;
  EXPECT_THROW(Extractor(sensor_for(spec, 40, 235)).extract(broken), ConfigError);
  ExtractorOptions bad;
  bad.max_width = 1;
  EXPECT_THROW(Extractor(sensor_for(spec, 40, 235), bad), ConfigError);
  EXPECT_THROW(parse_peak_selection("loudest"), ConfigError);
  EXPECT_EQ(parse_peak_selection("farthest"), PeakSelection::Farthest);
}

TEST(Extractor, ReusesProfileCapacityAndIsDeterministic) {
  SyntheticFrameSpec spec;
  spec.lines = {test::wavy_ring(180.0, 2.0)};
  const Frame frame = render_synthetic(spec);
  const Extractor ex(sensor_for(spec, 40, 235));
  Profile p;
  FrameInfo info;
  info.index = 42;
  ex.extract(frame.view(), info, p);
  const Peak* data = p.peaks.data();
  const auto first = p.peaks;
  ex.extract(frame.view(), info, p);
  EXPECT_EQ(p.peaks.data(), data);
  EXPECT_EQ(p.frame.index, 42U);
  ASSERT_EQ(p.peaks.size(), first.size());
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(p.peaks[k].radius, first[k].radius);
}

TEST(Extractor, ConcurrentCallsAndBatchAgreeWithSequential) {
  std::vector<Frame> frames;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    SyntheticFrameSpec spec;
    spec.seed = seed;
    spec.lines = {test::wavy_ring(140.0 + 15.0 * seed, 2.0)};
    frames.push_back(render_synthetic(spec));
  }
  const Extractor ex(sensor_for(SyntheticFrameSpec{}, 40, 235));
  std::vector<Profile> expected;
  std::vector<FrameView> views;
  for (const Frame& f : frames) {
    expected.push_back(ex.extract(f.view()));
    views.push_back(f.view());
  }
  std::vector<Profile> threaded(frames.size());
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    threads.emplace_back([&, k] { ex.extract(frames[k].view(), {}, threaded[k]); });
  }
  for (auto& t : threads) t.join();

  ThreadPool pool(3);
  EXPECT_EQ(pool.size(), 3);
  std::vector<Profile> batch(frames.size());
  extract_batch(ex, views, {}, batch, pool);
  extract_batch(ex, views, {}, batch, pool);  // the pool is reusable
  for (std::size_t k = 0; k < frames.size(); ++k) {
    ASSERT_EQ(threaded[k].peaks.size(), expected[k].peaks.size());
    ASSERT_EQ(batch[k].peaks.size(), expected[k].peaks.size());
    for (std::size_t j = 0; j < expected[k].peaks.size(); ++j) {
      EXPECT_EQ(threaded[k].peaks[j].radius, expected[k].peaks[j].radius);
      EXPECT_EQ(batch[k].peaks[j].radius, expected[k].peaks[j].radius);
    }
  }
  std::vector<Profile> too_few(1);
  EXPECT_THROW(extract_batch(ex, views, {}, too_few, pool), ConfigError);
}

TEST(ThreadPool, RethrowsTheFirstError) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.parallel_for(100,
                                 [](std::size_t i) {
                                   if (i == 17) throw FormatError("item 17");
                                 }),
               FormatError);
  std::atomic<int> sum{0};
  pool.parallel_for(10, [&](std::size_t i) { sum += static_cast<int>(i); });
  EXPECT_EQ(sum.load(), 45);
}

}  // namespace
}  // namespace omniprof
