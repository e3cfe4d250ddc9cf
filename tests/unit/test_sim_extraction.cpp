// SPDX-License-Identifier: BSD-3-Clause
// The virtual sensor and the peak extractor together: extraction errors against the
// exact truth are measurable at the hundredth of a pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "omniprof/core/extractor.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

using namespace omniprof;

namespace {

struct Errors {
  double mean = 0;
  double rms = 0;
  int count = 0;
  int spurious = 0;  // peaks on rays without a visible laser point
};

Errors extraction_errors(const std::string& scene, int bit_depth, std::initializer_list<std::size_t> frames) {
  SimulationConfig c = default_simulation_config(scene);
  c.render.bit_depth = bit_depth;
  VirtualSensor sensor(c);
  const Extractor extractor(sensor.sensor());
  std::vector<std::uint8_t> buffer(sensor.frame_bytes());
  const std::ptrdiff_t stride = sensor.sensor().camera.width * (bit_depth == 8 ? 1 : 2);
  Errors e;
  double sum = 0;
  double sum2 = 0;
  for (const std::size_t k : frames) {
    const FrameView view = sensor.render(k, buffer.data(), stride);
    const Profile profile = extractor.extract(view, sensor.frame_info(k));
    const auto truth = sensor.ray_truth(k);
    const auto n = static_cast<int>(truth.size());
    for (const Peak& peak : profile.peaks) {
      const auto at = [&](int ray) { return truth[static_cast<std::size_t>((ray + n) % n)]; };
      if (!at(peak.ray).hit) {
        ++e.spurious;
        continue;
      }
      // Away from the line's ends, where the fading line is not a full profile.
      if (!at(peak.ray - 3).hit || !at(peak.ray + 3).hit) continue;
      const double d = peak.radius - at(peak.ray).radius;
      sum += d;
      sum2 += d * d;
      ++e.count;
    }
  }
  e.mean = sum / e.count;
  e.rms = std::sqrt(sum2 / e.count);
  return e;
}

}  // namespace

TEST(SimExtraction, BoardRadiiMatchTheTruth) {
  const Errors e = extraction_errors("board", 8, {0, 10, 21, 32, 43});
  EXPECT_GT(e.count, 100);
  EXPECT_LT(std::abs(e.mean), 0.01);
  EXPECT_LT(e.rms, 0.03);
  EXPECT_LE(e.spurious, 5 * 2 * 3);  // at most a few rays past each fading end
}

TEST(SimExtraction, PipeRadiiMatchTheTruthAt12Bits) {
  const Errors e = extraction_errors("pipe", 12, {0, 99});
  EXPECT_GT(e.count, 3000);
  EXPECT_LT(std::abs(e.mean), 0.01);
  EXPECT_LT(e.rms, 0.03);
  EXPECT_EQ(e.spurious, 0);
}
