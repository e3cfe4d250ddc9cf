// SPDX-License-Identifier: BSD-3-Clause
// The extractor on the virtual sensor's field frames (docs/extraction.md, "Field frames"):
// speckle, lamps, a secondary reflection, glints, dark and white stretches, defocus,
// motion blur, hot and dead pixels, against the exact truth of every ray.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/extractor.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

using namespace omniprof;

namespace {

struct FieldErrors {
  double mean = 0;
  double mean_abs = 0;
  double found = 0;           // visible rays with a peak
  double ghost = 0;           // peaks on the secondary reflection, of all visible rays
  double beyond_3_sigma = 0;  // of the peaks
  int visible = 0;
};

// A ray where the true line is visible: hit, away from the line's ends (3 rays) and from
// its breaks, where motion blur overlays both sides of a jump (2 rays).
bool visible(const std::vector<RayTruth>& truth, int ray) {
  const auto n = static_cast<int>(truth.size());
  const auto at = [&](int i) { return truth[static_cast<std::size_t>((i + n) % n)]; };
  for (int d = -3; d <= 3; ++d) {
    if (!at(ray + d).hit) return false;
  }
  for (int d = -2; d < 2; ++d) {
    if (std::abs(at(ray + d + 1).radius - at(ray + d).radius) > 2.0) return false;
  }
  return true;
}

FieldErrors field_errors(const std::string& scene, const std::string& conditions, PeakSelection selection,
                         std::initializer_list<std::size_t> frames) {
  SimulationConfig c = default_simulation_config(scene);
  apply_conditions_preset(c, conditions);
  VirtualSensor sensor(c);
  ExtractorOptions options;
  options.selection = selection;
  const Extractor extractor(sensor.sensor(), options);
  std::vector<std::uint8_t> buffer(sensor.frame_bytes());
  FieldErrors e;
  int peaks = 0;
  int found = 0;
  int ghost = 0;
  int beyond = 0;
  Profile profile;
  for (const std::size_t k : frames) {
    const FrameView view = sensor.render(k, buffer.data(), sensor.sensor().camera.width);
    extractor.extract(view, sensor.frame_info(k), profile);
    const auto truth = sensor.ray_truth(k);
    std::vector<const Peak*> by_ray(truth.size(), nullptr);
    for (const Peak& p : profile.peaks) by_ray[static_cast<std::size_t>(p.ray)] = &p;
    for (const int ray : extractor.fan_rays()) {
      if (!visible(truth, ray)) continue;
      ++e.visible;
      const Peak* p = by_ray[static_cast<std::size_t>(ray)];
      if (p == nullptr) continue;
      ++found;
      const RayTruth& t = truth[static_cast<std::size_t>(ray)];
      if (t.ghost_radius > 0 && std::abs(p->radius - t.ghost_radius) < std::abs(p->radius - t.radius)) {
        ++ghost;
        continue;
      }
      const double d = p->radius - t.radius;
      e.mean += d;
      e.mean_abs += std::abs(d);
      beyond += std::abs(d) > 3 * p->sigma ? 1 : 0;
      ++peaks;
    }
  }
  e.mean /= peaks;
  e.mean_abs /= peaks;
  e.found = static_cast<double>(found) / e.visible;
  e.ghost = static_cast<double>(ghost) / e.visible;
  e.beyond_3_sigma = static_cast<double>(beyond) / peaks;
  return e;
}

void print(const FieldErrors& e) {
  std::printf("visible %d, found %.4f, MAE %.4f px, mean %.4f px, ghost %.4f, beyond 3 sigma %.4f\n",
              e.visible, e.found, e.mean_abs, e.mean, e.ghost, e.beyond_3_sigma);
}

}  // namespace

// Frames spread over the drive: lamps passing, dark and white stretches, the reflection.
TEST(FieldExtraction, CorridorFieldFramesMeetTheTargets) {
  const FieldErrors e = field_errors("corridor", "field", PeakSelection::Continuity,
                                     {0, 21, 47, 90, 133, 180, 222, 260, 305, 350, 399});
  print(e);
  EXPECT_GT(e.visible, 10000);
  EXPECT_GE(e.found, 0.99);
  EXPECT_LE(e.mean_abs, 0.05);
  EXPECT_LE(std::abs(e.mean), 0.01);
  EXPECT_LE(e.ghost, 0.001);
  EXPECT_LE(e.beyond_3_sigma, 0.01);
}

TEST(FieldExtraction, StrongestPicksTheReflectionWhereItOutshinesTheLine) {
  // The reason for continuity: on a dark stretch the reflection is the brighter peak.
  const FieldErrors e =
      field_errors("corridor", "field", PeakSelection::Strongest, {0, 21, 47, 90, 133, 180});
  print(e);
  EXPECT_GT(e.ghost, 0.001);
}

TEST(FieldExtraction, CleanCorridorStaysAccurateUnderContinuity) {
  const FieldErrors e = field_errors("corridor", "clean", PeakSelection::Continuity, {0, 199});
  print(e);
  EXPECT_GE(e.found, 0.999);
  EXPECT_LE(e.mean_abs, 0.02);
  EXPECT_EQ(e.ghost, 0.0);
}

TEST(FieldConditions, OffByDefaultPresetAndErrors) {
  SimulationConfig clean = default_simulation_config("corridor");
  EXPECT_EQ(clean.render.conditions.reflections.ghost_level, 0.0);
  EXPECT_EQ(clean.render.conditions.speckle.contrast, 0.0);
  SimulationConfig same = clean;
  apply_conditions_preset(same, "clean");
  EXPECT_EQ(same.render.read_noise, clean.render.read_noise);
  EXPECT_THROW(apply_conditions_preset(same, "rough"), ConfigError);
  try {
    apply_simulation_json(same, R"({"render": {"speckle": {"contrst": 0.3}}})", "scene.json");
    FAIL() << "an unknown key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "render.speckle.contrst");
  }
  EXPECT_THROW(apply_simulation_json(same, R"({"render": {"defects": {"hot_fraction": 0.5}}})", "s"),
               ConfigError);

  const SimulationConfig uri =
      simulation_config_from_options("corridor", {{"conditions", "field"}, {"frames", "3"}});
  EXPECT_EQ(uri.render.conditions.reflections.ghost_level, 0.45);
  EXPECT_EQ(uri.frames, 3);
  SimulationConfig field = uri;
  apply_simulation_json(field, R"({"render": {"reflections": {"ghost_offset": 30}}})", "s");
  EXPECT_EQ(field.render.conditions.reflections.ghost_offset, 30.0);  // the file overrides the preset
  EXPECT_EQ(field.render.conditions.speckle.contrast, 0.3);
}

TEST(FieldConditions, SeededAndLabelled) {
  SimulationConfig c = default_simulation_config("corridor");
  apply_conditions_preset(c, "field");
  c.frames = 2;
  VirtualSensor a(c);
  VirtualSensor b(c);
  std::vector<std::uint8_t> fa(a.frame_bytes());
  std::vector<std::uint8_t> fb(b.frame_bytes());
  a.render(1, fa.data(), a.sensor().camera.width);
  b.render(1, fb.data(), b.sensor().camera.width);
  EXPECT_EQ(fa, fb);
  int ghosts = 0;
  for (const RayTruth& t : a.ray_truth(1)) {
    if (t.ghost_radius > 0) {
      ++ghosts;
      EXPECT_NEAR(t.ghost_radius - t.radius, 24.0, 1e-9);
    }
  }
  EXPECT_GT(ghosts, 300);  // 40 to 120 degrees of the fan
  // Hot pixels sit at 90 % of full scale in every frame.
  a.render(0, fb.data(), a.sensor().camera.width);
  int hot_in_both = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) hot_in_both += fa[i] == 229 && fb[i] == 229 ? 1 : 0;
  EXPECT_GT(hot_in_both, 300);
}
